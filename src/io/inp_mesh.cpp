/// The Abaqus/CalculiX reader's mesh (InpBuilder, inp_builder.hpp): *NODE, *ELEMENT, *NSET and
/// *ELSET (with GENERATE and nested sets), and the nodal frames of *TRANSFORM.
#include <algorithm>
#include <array>
#include <carbody/core/error.hpp>
#include <cmath>

#include "inp_builder.hpp"

namespace carbody::inp_detail {

using namespace deck;

// --- nodes, elements, sets ---
/// CalculiX reads every *NODE before any *ELEMENT, whatever their order in the deck (keystart.f
/// groups the keywords: *NODE, *ELEMENT, *NSET, *ELSET, ...), so an element may use a node that a
/// later *NODE defines.
void InpBuilder::read_nodes_and_elements() {
  for (const Block& block : m_blocks) {
    if (block.keyword == "NODE") {
      const std::string nset = to_upper(block.param("NSET"));
      for (const DataLine& line : block.data) {
        const long id = this->id(block, line, 0, "node number");
        const Vec3 x(number(block, line, 1, "x", 0.0), number(block, line, 2, "y", 0.0),
                     number(block, line, 3, "z", 0.0));
        CARBODY_REQUIRE(m_model.mesh.find_node(id) < 0,
                        block.where(line.line) << ": node " << id << " is defined twice");
        const int index = m_model.mesh.add_node(id, m_units.length * x);
        if (!nset.empty()) m_nsets[nset].push_back(index);
      }
    }
  }
  for (const Block& block : m_blocks) {
    if (block.keyword == "ELEMENT") read_elements(block);
  }
}

void InpBuilder::read_elements(const Block& block) {
  const std::string type = to_upper(block.required("TYPE"));
  static const std::map<std::string, int> node_counts = {
      {"S3", 3},      {"S4", 4},      {"S4R", 4},     {"S6", 6},     {"STRI65", 6},
      {"S8", 8},      {"S8R", 8},     {"M3D3", 3},    {"M3D4", 4},   {"M3D4R", 4},
      {"B31", 2},     {"B31R", 2},    {"T3D2", 2},    {"MASS", 1},   {"ROTARYI", 1},
      {"SPRINGA", 2}, {"SPRING1", 1}, {"SPRING2", 2}, {"DCOUP3D", 1}};
  const auto count = node_counts.find(type);
  CARBODY_REQUIRE(
      count != node_counts.end(),
      block.where() << ": element type " << type
                    << " is not supported (S3, S4, S4R, S6, STRI65, S8, S8R, M3D3, M3D4, M3D4R, "
                       "B31, B31R, T3D2, MASS, ROTARYI, SPRINGA, SPRING1, SPRING2, DCOUP3D)");
  const bool quadratic_quad = type == "S8" || type == "S8R";
  const bool quadratic_triangle = type == "S6" || type == "STRI65";
  if (quadratic_quad || quadratic_triangle)
    m_notes.push_back(block.where() + ": " + type +
                      " is not a quadratic shell in carbody: each element is split at its "
                      "mid-side nodes into four of carbody's " +
                      (quadratic_quad ? "quads (with an added centre node, ids above the "
                                        "deck's)"
                                      : "triangles") +
                      ", the facet mesh twice as fine (deck_common.hpp)");
  if (type == "S4R")
    m_notes.push_back(block.where() + ": S4R is modelled with carbody's full-integration MITC4");
  if (type == "M3D4R")
    m_notes.push_back(block.where() +
                      ": M3D4R is modelled with carbody's membrane quad (shear at the centre, "
                      "elements/shell_membrane.hpp)");
  if (type == "B31R")
    m_notes.push_back(block.where() + ": B31R is modelled as carbody's (exactly integrated) beam");
  const std::string elset = to_upper(block.param("ELSET"));
  for (const DataLine& line : block.data) {
    const std::vector<std::string>& values = line.values;
    const int at = line.line;
    const long id = this->id(block, line, 0, "element number");
    CARBODY_REQUIRE(!m_elements.count(id), block.where(at)
                                               << ": element " << id << " is defined twice");
    CARBODY_REQUIRE(static_cast<int>(values.size()) - 1 == count->second,
                    block.where(at) << ": element " << id << " of type " << type << " needs "
                                    << count->second << " nodes, got " << values.size() - 1);
    ElementData element;
    element.type = type;
    element.where = location(block.file, at);
    for (int k = 0; k < count->second; ++k) {
      element.nodes.push_back(node(integer(block, line, k + 1, "node"), block.where(at)));
    }
    const bool triangle = type == "S3" || type == "M3D3";
    const bool quad = type == "S4" || type == "S4R" || type == "M3D4" || type == "M3D4R";
    if (triangle || quad || type == "B31" || type == "B31R" || type == "T3D2") {
      const CellType cell_type =
          triangle ? CellType::Tri3 : (quad ? CellType::Quad4 : CellType::Line2);
      element.cells.push_back(m_model.mesh.add_cell(cell_type, element.nodes, id));
    } else if (quadratic_quad || quadratic_triangle) {
      // The centre node joins the element's nodes, so that element sets reach it.
      element.cells = add_quadratic_shell_cells(m_model.mesh, element.nodes, id);
    }
    m_elements[id] = element;
    m_element_order.push_back(id);
    if (!elset.empty()) m_elsets[elset].push_back(id);
  }
}

void InpBuilder::read_sets() {
  for (const Block& block : m_blocks) {
    const bool nodes = block.keyword == "NSET";
    if (!nodes && block.keyword != "ELSET") continue;
    const std::string name = to_upper(block.required(nodes ? "NSET" : "ELSET"));
    const bool generate = block.has("GENERATE");
    std::vector<long> ids;
    if (nodes && block.has("ELSET")) {
      // *NSET, NSET=n, ELSET=e: the nodes of the elements of e.
      for (long e : element_set(to_upper(block.param("ELSET")), block.where())) {
        for (int n : m_elements.at(e).nodes) ids.push_back(m_model.mesh.node_id(n));
      }
    }
    for (const DataLine& line : block.data) {
      if (generate) {
        const long first = id(block, line, 0, "first"), last = id(block, line, 1, "last");
        const long step = line.values.size() > 2 && !line.values[2].empty()
                              ? integer(block, line, 2, "increment")
                              : 1;
        CARBODY_REQUIRE(step > 0 && last >= first,
                        block.where(line.line)
                            << ": GENERATE needs first <= last and increment > 0");
        // Every generated id must exist, so a range longer than the deck's nodes or elements
        // is an error, found before anything is allocated.
        const long defined = nodes ? m_model.mesh.n_nodes() : static_cast<long>(m_elements.size());
        CARBODY_REQUIRE((last - first) / step < defined,
                        block.where(line.line)
                            << ": GENERATE " << first << ", " << last << ", " << step << " lists "
                            << (last - first) / step + 1 << " ids, but the deck defines only "
                            << defined << (nodes ? " nodes" : " elements"));
        for (long id = first; id <= last; id += step) ids.push_back(id);
        continue;
      }
      for (std::size_t k = 0; k < line.values.size(); ++k) {
        const std::string& token = line.values[k];
        if (token.empty()) continue;
        if (const auto id = parse_integer(token)) {
          ids.push_back(*id);
        } else if (nodes) {
          const auto& members = node_set(to_upper(token), block.where(line.line));
          for (int n : members) ids.push_back(m_model.mesh.node_id(n));
        } else {
          for (long e : element_set(to_upper(token), block.where(line.line))) ids.push_back(e);
        }
      }
    }
    for (long id : ids) {
      if (nodes) {
        m_nsets[name].push_back(node(id, block.where()));
      } else {
        CARBODY_REQUIRE(m_elements.count(id),
                        block.where() << ": element " << id << " is not defined by *ELEMENT");
        m_elsets[name].push_back(id);
      }
    }
  }
}

const std::vector<int>& InpBuilder::node_set(const std::string& name,
                                             const std::string& where) const {
  const auto it = m_nsets.find(name);
  CARBODY_REQUIRE(it != m_nsets.end(),
                  where << ": node set " << name << " is not defined (*NSET or *NODE, NSET=)");
  return it->second;
}
const std::vector<long>& InpBuilder::element_set(const std::string& name,
                                                 const std::string& where) const {
  const auto it = m_elsets.find(name);
  CARBODY_REQUIRE(it != m_elsets.end(), where << ": element set " << name
                                              << " is not defined (*ELSET or *ELEMENT, ELSET=)");
  return it->second;
}
/// A node number or a node-set name.
std::vector<int> InpBuilder::nodes_of(const std::string& token, const std::string& where) const {
  if (const auto id = parse_integer(token)) return {node(*id, where)};
  return node_set(to_upper(token), where);
}

// --- transforms ---
void InpBuilder::read_transforms() {
  for (const Block* block : blocks("TRANSFORM")) {
    const std::string type = to_upper(block->param("TYPE").empty() ? "R" : block->param("TYPE"));
    CARBODY_REQUIRE(type == "R" || type == "C", block->where()
                                                    << ": TYPE=" << type << " (expected R or C)");
    CARBODY_REQUIRE(!block->data.empty(), block->where() << ": the points a and b are missing");
    const DataLine& line = block->data.front();
    Vec3 a, b;
    for (int k = 0; k < 3; ++k) {
      a(k) = number(*block, line, k, "a") * m_units.length;
      b(k) = number(*block, line, 3 + k, "b") * m_units.length;
    }
    for (int n : node_set(to_upper(block->required("NSET")), block->where())) {
      Mat3 axes;
      if (type == "R") {
        CARBODY_REQUIRE(a.norm() > 0.0 && a.cross(b).norm() > 1e-12 * a.norm() * b.norm(),
                        block->where() << ": point b must not lie on the X' axis through a");
        const Vec3 ex = a.normalized();
        const Vec3 ey = (b - b.dot(ex) * ex).normalized();
        axes.row(0) = ex;
        axes.row(1) = ey;
        axes.row(2) = ex.cross(ey);
      } else {
        CARBODY_REQUIRE((b - a).norm() > 0.0, block->where()
                                                  << ": the axis points a and b coincide");
        const Vec3 ez = (b - a).normalized();
        const Vec3 r = m_model.mesh.coordinates(n) - a;
        Vec3 radial = r - r.dot(ez) * ez;
        if (radial.norm() < 1e-12 * std::max(1.0, r.norm())) {
          // On the axis: any radial direction (the cylindrical frame is undefined there).
          radial =
              std::abs(ez.x()) < 0.9 ? Vec3::UnitX() - ez.x() * ez : Vec3::UnitY() - ez.y() * ez;
        }
        axes.row(0) = radial.normalized();
        axes.row(1) = ez.cross(radial.normalized());
        axes.row(2) = ez;
      }
      m_frames[n] = axes;  // the last transformation of a node takes effect
    }
  }
}

Mat3 InpBuilder::frame(int node) const {
  const auto it = m_frames.find(node);
  return it == m_frames.end() ? Mat3::Identity() : it->second;
}

}  // namespace carbody::inp_detail
