#include <Eigen/Eigenvalues>
#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/core/rigid_offset.hpp>
#include <carbody/dof/dof_map.hpp>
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

  // Raw multipoint constraints, in node-DOF indices.
  std::unordered_map<int, RawTerms> raw;
  std::unordered_map<int, std::string> defined_by;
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
      if (m_status[dependency] == DofStatus::Dependent) {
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
  std::vector<char> keep(n_dofs, 0);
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

  std::vector<int> equation(n_dofs, -1);
  for (int index = 0; index < n_dofs; ++index) {
    if (m_status[index] != DofStatus::Free) continue;
    if (!keep[index]) {
      m_status[index] = DofStatus::Inactive;
      continue;
    }
    equation[index] = m_n_equations++;
    m_equation_owner.push_back(index);
  }

  m_term_offsets.resize(n_dofs + 1);
  m_terms.reserve(m_n_equations + raw.size() * 3);
  for (int index = 0; index < n_dofs; ++index) {
    m_term_offsets[index] = static_cast<int>(m_terms.size());
    if (m_status[index] == DofStatus::Free) {
      m_terms.push_back({equation[index], 1.0});
    } else if (m_status[index] == DofStatus::Dependent) {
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

int DofMap::count(DofStatus status) const {
  return static_cast<int>(std::count(m_status.begin(), m_status.end(), status));
}

}  // namespace carbody
