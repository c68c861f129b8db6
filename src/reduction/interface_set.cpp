#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/reduction/interface_set.hpp>
#include <set>
#include <sstream>

namespace carbody {

namespace {

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t");
  return text.substr(begin, end - begin + 1);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(trim(part));
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::vector<PointReference> parse_point_list(const std::string& spec, const std::string& where) {
  std::vector<PointReference> references;
  for (const std::string& item : split(spec, ',')) {
    CARBODY_REQUIRE(!item.empty(),
                    where << ": empty item in '" << spec << "' (items are separated by commas)");
    PointReference ref;
    ref.where = where + " item '" + item + "'";
    const std::vector<std::string> fields = split(item, ':');
    if (fields.size() == 1) {
      CARBODY_REQUIRE(item != "ground", ref.where << ": ground cannot be an interface point");
      ref.kind =
          PointReference::Kind::PointMass;  // point mass first, then group (point_reference.hpp)
      ref.name = item;
    } else if (fields.size() == 2 &&
               (fields[0] == "node" || fields[0] == "group" || fields[0] == "mass")) {
      CARBODY_REQUIRE(!fields[1].empty(), ref.where << ": '" << fields[0] << ":' needs a value");
      if (fields[0] == "node") {
        double id = 0.0;
        CARBODY_REQUIRE(
            parse_number(fields[1], id) && id == static_cast<double>(static_cast<long>(id)),
            ref.where << ": node:ID needs an integer node id");
        ref.kind = PointReference::Kind::NodeId;
        ref.node_id = static_cast<long>(id);
      } else {
        ref.kind =
            fields[0] == "group" ? PointReference::Kind::Group : PointReference::Kind::PointMass;
        ref.name = fields[1];
      }
    } else if (fields.size() == 3) {
      ref.kind = PointReference::Kind::Coordinates;
      for (int i = 0; i < 3; ++i) {
        CARBODY_REQUIRE(parse_number(fields[i], ref.position(i)),
                        ref.where << ": coordinates are written X:Y:Z in metres, e.g. 10.5:0:-0.2");
      }
    } else {
      CARBODY_REQUIRE(
          false,
          ref.where
              << ": not a point reference (use NAME, node:ID, group:NAME, mass:NAME or X:Y:Z)");
    }
    references.push_back(ref);
  }
  return references;
}

std::vector<InterfacePoint> resolve_interface_points(const std::vector<PointReference>& references,
                                                     const Model& model, bool output_only) {
  std::vector<InterfacePoint> points;
  for (const PointReference& ref : references) {
    InterfacePoint point;
    point.description = describe(ref);
    point.where = ref.where;
    point.nodes = resolve_nodes(ref, model);
    point.output_only = output_only;
    points.push_back(point);
  }
  return points;
}

InterfaceSet::InterfaceSet(const std::vector<InterfacePoint>& points, const Model& model,
                           const DofMap& dofs) {
  std::vector<int> position(model.mesh.n_nodes(), -1);
  // Interface points first so that a node given both ways is an interface node.
  for (bool output_pass : {false, true}) {
    for (const InterfacePoint& point : points) {
      if (point.output_only != output_pass) continue;
      for (int node : point.nodes) {
        CARBODY_ASSERT(node >= 0 && node < model.mesh.n_nodes());
        if (position[node] >= 0) continue;
        position[node] = static_cast<int>(m_nodes.size());
        m_nodes.push_back({node, model.mesh.node_id(node),
                           output_pass ? NodeRole::Output : NodeRole::Interface,
                           point.description});
      }
    }
  }
  for (const ExportedNode& exported : m_nodes) {
    if (exported.role != NodeRole::Interface) continue;
    for (int d = 0; d < kDofsPerNode; ++d) {
      const auto [begin, end] = dofs.terms(exported.node, d);
      if (begin == end) {
        ++m_n_skipped;  // fixed or inactive: no motion, no load
        continue;
      }
      InterfaceDof dof;
      dof.node = exported.node;
      dof.dof = d;
      dof.load_terms.assign(begin, end);
      if (dofs.status(exported.node, d) == DofStatus::Free) dof.equation = begin->equation;
      m_dofs.push_back(dof);
    }
  }
}

int InterfaceSet::n_interface_nodes() const {
  return static_cast<int>(std::count_if(m_nodes.begin(), m_nodes.end(), [](const ExportedNode& n) {
    return n.role == NodeRole::Interface;
  }));
}

Eigen::MatrixXd InterfaceSet::load_vectors(int n_equations) const {
  Eigen::MatrixXd loads =
      Eigen::MatrixXd::Zero(n_equations, static_cast<Eigen::Index>(m_dofs.size()));
  for (std::size_t j = 0; j < m_dofs.size(); ++j) {
    for (const DofTerm& term : m_dofs[j].load_terms)
      loads(term.equation, static_cast<Eigen::Index>(j)) += term.coefficient;
  }
  return loads;
}

std::vector<int> InterfaceSet::boundary_equations(const Model& model) const {
  std::set<int> equations;
  for (const InterfaceDof& dof : m_dofs) {
    CARBODY_REQUIRE(
        dof.equation >= 0,
        model.source << ": interface node " << model.mesh.node_id(dof.node) << " DOF "
                     << kDofNames[dof.dof]
                     << " is dependent (a rigid-link slave or RBE3 reference node, or a DOF "
                     << "expressed in a skew support's frame); Craig-Bampton constraint modes need "
                     << "independent global DOFs: use the link's independent node as the "
                     << "interface, or the free-interface method");
    equations.insert(dof.equation);
  }
  return {equations.begin(), equations.end()};
}

}  // namespace carbody
