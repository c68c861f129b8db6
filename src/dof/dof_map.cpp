#include <Eigen/Eigenvalues>
#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/core/rigid_offset.hpp>
#include <carbody/dof/dof_map.hpp>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <unordered_map>

namespace carbody {

namespace {

using RawTerms = std::vector<std::pair<int, double>>;  // (6·node + dof, coefficient)

std::string dof_label(const Mesh& mesh, int index) {
  std::ostringstream out;
  out << "node " << mesh.node_id(index / kDofsPerNode) << " " << kDofNames[index % kDofsPerNode];
  return out.str();
}

/// Skew matrix [a]× with [a]× b = a × b.
Mat3 cross_matrix(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// RBE3 interpolation (see dof_map.hpp): the 6×3 blocks C_i with [u_ref; θ_ref] = Σ C_i u_i.
std::vector<Eigen::Matrix<double, 6, 3>> rbe3_coefficients(const Mesh& mesh, const RigidLink& link,
                                                           std::vector<std::string>& warnings) {
  const std::size_t n = link.nodes.size();
  std::vector<double> w(n, 1.0);
  if (!link.weights.empty()) w = link.weights;
  double total = 0.0;
  Vec3 centroid = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    total += w[i];
    centroid += w[i] * mesh.coordinates(link.nodes[i]);
  }
  CARBODY_REQUIRE(total > 0.0, "rigid link '" << link.name << "': RBE3 weights must sum to > 0");
  centroid /= total;
  Mat3 A = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 rho = mesh.coordinates(link.nodes[i]) - centroid;
    A += w[i] * (rho.squaredNorm() * Mat3::Identity() - rho * rho.transpose());
  }
  // Pseudo-inverse of A: rotation about an axis the nodes cannot resolve (collinear) is set to 0.
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(A);
  const double scale = std::max(eig.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  Mat3 A_plus = Mat3::Zero();
  int rank = 0;
  for (int k = 0; k < 3; ++k) {
    if (eig.eigenvalues()(k) > 1e-10 * scale) {
      A_plus +=
          eig.eigenvectors().col(k) * eig.eigenvectors().col(k).transpose() / eig.eigenvalues()(k);
      ++rank;
    }
  }
  if (rank < 3) {
    warnings.push_back("rigid link '" + link.name +
                       "': RBE3 independent nodes are collinear or coincident; " +
                       "the reference rotation they cannot determine is held at zero");
  }
  const Vec3 arm = mesh.coordinates(link.master) - centroid;
  std::vector<Eigen::Matrix<double, 6, 3>> blocks(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 rho = mesh.coordinates(link.nodes[i]) - centroid;
    // θ = A⁺ Σ w_i [ρ_i]× u_i ;  u_ref = u_c + θ × arm = u_c − [arm]× θ.
    const Mat3 theta_block = A_plus * (w[i] * cross_matrix(rho));
    blocks[i].topRows<3>() = (w[i] / total) * Mat3::Identity() - cross_matrix(arm) * theta_block;
    blocks[i].bottomRows<3>() = theta_block;
  }
  return blocks;
}

/// The raw multipoint constraints of the rigid links, in node-DOF indices: the terms of each
/// dependent DOF (`raw`) and the link that defines it (`defined_by`); the DOFs become Dependent in
/// `status`. InputError for a DOF that is fixed, or dependent in two links.
void collect_link_terms(const Model& model, std::vector<DofStatus>& status,
                        std::vector<std::string>& warnings, std::unordered_map<int, RawTerms>& raw,
                        std::unordered_map<int, std::string>& defined_by) {
  const Mesh& mesh = model.mesh;
  auto add_dependent = [&](int index, RawTerms terms, const std::string& link_name) {
    CARBODY_REQUIRE(status[index] != DofStatus::Skew,
                    "rigid link '" << link_name << "': " << dof_label(mesh, index)
                                   << " has a skew support (" << defined_by[index]
                                   << ") and is dependent in the link; put the support on the "
                                      "independent node instead");
    CARBODY_REQUIRE(status[index] != DofStatus::Fixed,
                    "rigid link '" << link_name << "': " << dof_label(mesh, index)
                                   << " is both fixed by a support and dependent in the link; "
                                      "fix the independent node instead");
    const auto previous = defined_by.find(index);
    CARBODY_REQUIRE(previous == defined_by.end(),
                    "rigid link '" << link_name << "': " << dof_label(mesh, index)
                                   << " is already dependent in link '"
                                   << (previous == defined_by.end() ? "" : previous->second)
                                   << "'; a DOF can be dependent in one link only");
    status[index] = DofStatus::Dependent;
    raw[index] = std::move(terms);
    defined_by[index] = link_name;
  };
  for (const auto& link : model.rigid_links) {
    if (link.type == RigidLinkType::Rbe2) {
      for (int slave : link.nodes) {
        const Mat6 T =
            rigid_offset_transform(mesh.coordinates(slave) - mesh.coordinates(link.master));
        for (int d = 0; d < kDofsPerNode; ++d) {
          if (!link.dofs[d]) continue;
          RawTerms terms;
          for (int j = 0; j < kDofsPerNode; ++j) {
            if (T(d, j) != 0.0) terms.emplace_back(kDofsPerNode * link.master + j, T(d, j));
          }
          add_dependent(kDofsPerNode * slave + d, std::move(terms), link.name);
        }
      }
    } else {
      const auto blocks = rbe3_coefficients(mesh, link, warnings);
      for (int d = 0; d < kDofsPerNode; ++d) {
        RawTerms terms;
        for (std::size_t i = 0; i < link.nodes.size(); ++i) {
          for (int j = 0; j < 3; ++j) {
            if (blocks[i](d, j) != 0.0)
              terms.emplace_back(kDofsPerNode * link.nodes[i] + j, blocks[i](d, j));
          }
        }
        add_dependent(kDofsPerNode * link.master + d, std::move(terms), link.name);
      }
    }
  }
}

/// A free local component of a skew support: its node, component (0–5) and axis (global).
struct LocalSlot {
  int node;
  int component;
  Vec3 axis;
};

/// The global support that fixes node DOF `index` (for messages).
std::string fixing_support(const Model& model, int index) {
  for (const auto& support : model.supports) {
    for (int node : support.nodes) {
      if (kDofsPerNode * node + index % kDofsPerNode == index &&
          support.fixed[index % kDofsPerNode])
        return support.name;
    }
  }
  return "";
}

/// The skew supports (dof_map.hpp): per node and part (translations, rotations) with a fixed
/// local component, a slot (index n_dofs + slot in `status`, Free) for each free local component
/// and the three global DOFs Skew with raw terms u_i = Σ_k a_k(i) q_k; all three fixed: Fixed.
/// InputError for two frames at one node or a global support fixing a direction a free local
/// axis has a component along.
void collect_skew_terms(const Model& model, std::vector<DofStatus>& status,
                        std::vector<LocalSlot>& slots, std::unordered_map<int, RawTerms>& raw,
                        std::unordered_map<int, std::string>& defined_by, int& n_local_fixed) {
  const Mesh& mesh = model.mesh;
  const int n_dofs = kDofsPerNode * mesh.n_nodes();
  std::map<int, std::pair<const SkewSupport*, std::array<bool, 6>>> at_node;
  for (const auto& support : model.skew_supports) {
    for (int node : support.nodes) {
      CARBODY_REQUIRE(node >= 0 && node < mesh.n_nodes(), "skew support '"
                                                              << support.name << "': node index "
                                                              << node << " is not in the mesh");
      auto [it, inserted] = at_node.try_emplace(node, &support, support.fixed);
      if (inserted) continue;
      CARBODY_REQUIRE((it->second.first->axes - support.axes).isZero(1e-12),
                      "skew support '" << support.name << "': node " << mesh.node_id(node)
                                       << " is also in skew support '" << it->second.first->name
                                       << "' with other axes; a node has one nodal frame");
      for (int d = 0; d < kDofsPerNode; ++d)
        it->second.second[d] = it->second.second[d] || support.fixed[d];
    }
  }
  for (const auto& [node, entry] : at_node) {
    const SkewSupport& support = *entry.first;
    std::array<bool, 6> fixed = entry.second;
    const std::string name = "skew support '" + support.name + "'";
    for (int part = 0; part < 2; ++part) {
      const int first = kDofsPerNode * node + 3 * part;
      int n_fixed = 0;
      for (int k = 0; k < 3; ++k) n_fixed += fixed[3 * part + k] ? 1 : 0;
      if (n_fixed == 0) continue;
      // Global supports here: a free local axis in their span is fixed too, one orthogonal to it
      // stays free, any other is a conflict.
      std::array<bool, 3> globally_fixed{{false, false, false}};
      for (int i = 0; i < 3; ++i) globally_fixed[i] = status[first + i] == DofStatus::Fixed;
      for (int k = 0; k < 3; ++k) {
        if (fixed[3 * part + k]) continue;
        double in_span = 0.0;
        int along = -1;
        for (int i = 0; i < 3; ++i) {
          if (!globally_fixed[i]) continue;
          in_span += support.axes(k, i) * support.axes(k, i);
          if (std::abs(support.axes(k, i)) > 1e-12) along = i;
        }
        if (in_span > 1.0 - 1e-12) {
          fixed[3 * part + k] = true;
          ++n_fixed;
        } else {
          CARBODY_REQUIRE(along < 0, "support '"
                                         << fixing_support(model, first + along) << "' fixes "
                                         << dof_label(mesh, first + std::max(along, 0)) << " but "
                                         << name << " leaves free its local component "
                                         << kLocalDofNames[3 * part + k] << ", which has a "
                                         << kDofNames[3 * part + std::max(along, 0)]
                                         << " part; give the constraints of a node in one frame");
        }
      }
      n_local_fixed += n_fixed;
      if (n_fixed == 3) {
        for (int i = 0; i < 3; ++i) status[first + i] = DofStatus::Fixed;
        n_local_fixed -= 3;  // counted as global Fixed DOFs
        continue;
      }
      std::array<int, 3> slot_index{{-1, -1, -1}};
      for (int k = 0; k < 3; ++k) {
        if (fixed[3 * part + k]) continue;
        slot_index[k] = n_dofs + static_cast<int>(slots.size());
        slots.push_back({node, 3 * part + k, support.axes.row(k).transpose()});
        status.push_back(DofStatus::Free);
      }
      for (int i = 0; i < 3; ++i) {
        RawTerms terms;
        for (int k = 0; k < 3; ++k) {
          if (slot_index[k] >= 0 && !globally_fixed[i] && support.axes(k, i) != 0.0)
            terms.emplace_back(slot_index[k], support.axes(k, i));
        }
        status[first + i] = DofStatus::Skew;
        raw[first + i] = std::move(terms);
        defined_by[first + i] = name;
      }
    }
  }
}

}  // namespace

DofMap::DofMap(const Model& model, const std::vector<char>& active) {
  const Mesh& mesh = model.mesh;
  m_n_nodes = mesh.n_nodes();
  const int n_dofs = kDofsPerNode * m_n_nodes;
  CARBODY_REQUIRE(static_cast<int>(active.size()) == n_dofs,
                  "DofMap: active-DOF flags have the wrong size");
  m_status.assign(n_dofs, DofStatus::Free);

  for (const auto& support : model.supports) {
    for (int node : support.nodes) {
      for (int d = 0; d < kDofsPerNode; ++d) {
        if (support.fixed[d]) m_status[kDofsPerNode * node + d] = DofStatus::Fixed;
      }
    }
  }

  // Raw multipoint constraints, in node-DOF indices (local components after the node DOFs).
  std::unordered_map<int, RawTerms> raw;
  std::unordered_map<int, std::string> defined_by;
  std::vector<LocalSlot> slots;
  collect_skew_terms(model, m_status, slots, raw, defined_by, m_n_local_fixed);
  const int n_total = static_cast<int>(m_status.size());
  collect_link_terms(model, m_status, m_warnings, raw, defined_by);

  // Resolve chains of dependencies down to independent (free or fixed) DOFs.
  std::unordered_map<int, RawTerms> resolved;
  std::unordered_map<int, char> visiting;
  std::function<const RawTerms&(int)> resolve = [&](int index) -> const RawTerms& {
    const auto done = resolved.find(index);
    if (done != resolved.end()) return done->second;
    CARBODY_REQUIRE(!visiting[index], "rigid links form a cycle through "
                                          << dof_label(mesh, index) << " (link '"
                                          << defined_by[index] << "')");
    visiting[index] = 1;
    std::map<int, double> sum;
    for (const auto& [dependency, coefficient] : raw.at(index)) {
      if (m_status[dependency] == DofStatus::Dependent || m_status[dependency] == DofStatus::Skew) {
        for (const auto& [leaf, leaf_coefficient] : resolve(dependency))
          sum[leaf] += coefficient * leaf_coefficient;
      } else if (m_status[dependency] == DofStatus::Free) {
        sum[dependency] += coefficient;
      }
    }
    visiting[index] = 0;
    RawTerms terms(sum.begin(), sum.end());
    return resolved.emplace(index, std::move(terms)).first->second;
  };

  // A free DOF is kept if an element acts on it directly or through an active dependent DOF.
  std::vector<char> keep(n_total, 0);
  for (int index = 0; index < n_dofs; ++index) {
    if (m_status[index] == DofStatus::Free && active[index]) keep[index] = 1;
  }
  for (const auto& entry : raw) {
    const RawTerms& terms = resolve(entry.first);
    if (!active[entry.first]) continue;
    for (const auto& [leaf, coefficient] : terms) {
      if (coefficient != 0.0) keep[leaf] = 1;
    }
  }

  // Node by node: the free node DOFs, then the node's local components (dof_map.hpp).
  std::vector<int> equation(n_total, -1);
  auto number = [&](int index, int owner, int axis) {
    if (m_status[index] != DofStatus::Free) return;
    if (!keep[index]) {
      m_status[index] = DofStatus::Inactive;
      return;
    }
    equation[index] = m_n_equations++;
    m_equation_owner.push_back(owner);
    if (!slots.empty()) m_equation_axis.push_back(axis);
  };
  for (const LocalSlot& slot : slots) m_local_axes.push_back(slot.axis);
  std::size_t next_slot = 0;
  for (int node = 0; node < m_n_nodes; ++node) {
    for (int d = 0; d < kDofsPerNode; ++d)
      number(kDofsPerNode * node + d, kDofsPerNode * node + d, -1);
    for (; next_slot < slots.size() && slots[next_slot].node == node; ++next_slot) {
      const int slot = static_cast<int>(next_slot);
      number(n_dofs + slot, kDofsPerNode * node + slots[next_slot].component, slot);
    }
  }

  m_term_offsets.resize(n_dofs + 1);
  m_terms.reserve(m_n_equations + raw.size() * 3);
  for (int index = 0; index < n_dofs; ++index) {
    m_term_offsets[index] = static_cast<int>(m_terms.size());
    if (m_status[index] == DofStatus::Free) {
      m_terms.push_back({equation[index], 1.0});
    } else if (m_status[index] == DofStatus::Dependent || m_status[index] == DofStatus::Skew) {
      for (const auto& [leaf, coefficient] : resolve(index)) {
        if (equation[leaf] >= 0 && coefficient != 0.0)
          m_terms.push_back({equation[leaf], coefficient});
      }
    }
  }
  m_term_offsets[n_dofs] = static_cast<int>(m_terms.size());
}

Eigen::VectorXd DofMap::expand(const Eigen::VectorXd& reduced) const {
  CARBODY_ASSERT(reduced.size() == m_n_equations);
  Eigen::VectorXd nodal = Eigen::VectorXd::Zero(kDofsPerNode * m_n_nodes);
  for (int index = 0; index < nodal.size(); ++index) {
    double value = 0.0;
    for (int t = m_term_offsets[index]; t < m_term_offsets[index + 1]; ++t) {
      value += m_terms[t].coefficient * reduced(m_terms[t].equation);
    }
    nodal(index) = value;
  }
  return nodal;
}

int DofMap::n_local_equations() const {
  return static_cast<int>(std::count_if(m_equation_axis.begin(), m_equation_axis.end(),
                                        [](int axis) { return axis >= 0; }));
}

int DofMap::count(DofStatus status) const {
  return static_cast<int>(std::count(m_status.begin(), m_status.end(), status));
}

}  // namespace carbody
