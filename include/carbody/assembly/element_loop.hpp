#pragma once
/// The one loop over every element of a Model: shells (Tri3 → shell_tri3, Quad4 → shell_mitc4),
/// beams (beam3d), point masses and springs. Element kernels are called here with coordinates and
/// sections only; the visitor receives the element's node indices and its local matrices
/// (per node UX..RZ, global axes) and decides what to do with them (assemble, sum mass, …).
#include <Eigen/Cholesky>
#include <array>
#include <carbody/core/error.hpp>
#include <carbody/elements/beam3d.hpp>
#include <carbody/elements/point_mass.hpp>
#include <carbody/elements/shell_mitc4.hpp>
#include <carbody/elements/shell_tri3.hpp>
#include <carbody/elements/spring6.hpp>
#include <carbody/model/model.hpp>
#include <vector>

namespace carbody {

/// Beam with rigid end offsets and pin flags (Nastran CBAR/CBEAM WA/WB, PA/PB): the beam runs
/// between x1 + offsets[0] and x2 + offsets[1]; `releases[e]` bit d frees local DOF d (ux..rz in
/// the element frame) at end e by static condensation of K, K* = K_cc − K_cr K_rr⁻¹ K_rc (M is
/// kept); then each end is carried rigidly to its node, K = Tᵀ K* T, M = Tᵀ M T with T =
/// diag(rigid_offset_transform(offsets[0]), rigid_offset_transform(offsets[1])). Throws InputError
/// when the releases leave the element a mechanism (K_rr singular).
inline ElementMatrices<2> beam3d_with_end_conditions(const Vec3& x1, const Vec3& x2,
                                                     const Vec3& orientation,
                                                     const BeamSection& section, MassScheme mass,
                                                     const std::array<Vec3, 2>& offsets,
                                                     const std::array<unsigned char, 2>& releases) {
  using Matrix = ElementMatrices<2>::Matrix;
  const Vec3 a = x1 + offsets[0], b = x2 + offsets[1];
  ElementMatrices<2> e = beam3d(a, b, orientation, section, mass);
  std::vector<int> released, kept;
  for (int i = 0; i < 12; ++i) ((releases[i / 6] >> (i % 6)) & 1 ? released : kept).push_back(i);
  if (!released.empty()) {
    Matrix R = Matrix::Zero();
    const Mat3 axes = beam_local_axes(a, b, orientation);
    for (int block = 0; block < 4; ++block) R.block<3, 3>(3 * block, 3 * block) = axes;
    const Matrix local = R * e.K * R.transpose();
    const int nr = static_cast<int>(released.size()), nc = static_cast<int>(kept.size());
    Eigen::MatrixXd Krr(nr, nr), Krc(nr, nc), Kcc(nc, nc);
    for (int i = 0; i < nr; ++i) {
      for (int j = 0; j < nr; ++j) Krr(i, j) = local(released[i], released[j]);
      for (int j = 0; j < nc; ++j) Krc(i, j) = local(released[i], kept[j]);
    }
    for (int i = 0; i < nc; ++i) {
      for (int j = 0; j < nc; ++j) Kcc(i, j) = local(kept[i], kept[j]);
    }
    const Eigen::LDLT<Eigen::MatrixXd> factor(Krr);
    CARBODY_REQUIRE(
        factor.info() == Eigen::Success && factor.isPositive() &&
            factor.vectorD().minCoeff() > 1e-12 * factor.vectorD().maxCoeff(),
        "beam pin flags release a rigid-body motion of the element (e.g. the same torsion "
        "or axial DOF at both ends); the element would be a mechanism");
    const Eigen::MatrixXd condensed = Kcc - Krc.transpose() * factor.solve(Krc);
    Matrix reduced = Matrix::Zero();
    for (int i = 0; i < nc; ++i) {
      for (int j = 0; j < nc; ++j) reduced(kept[i], kept[j]) = condensed(i, j);
    }
    e.K = R.transpose() * reduced * R;
  }
  Matrix T = Matrix::Zero();
  T.topLeftCorner<6, 6>() = rigid_offset_transform(offsets[0]);
  T.bottomRightCorner<6, 6>() = rigid_offset_transform(offsets[1]);
  e.K = T.transpose() * e.K * T;
  e.M = T.transpose() * e.M * T;
  return e;
}

/// Stiffness of a spring between two nodes (per node UX..RZ, global axes): spring6 at the midpoint
/// of the nodes, or, for a scalar spring (Spring::scalar), spring6 with no offsets, the CELAS /
/// SPRING2 matrix k [1 −1; −1 1] between the same DOF of both nodes.
inline ElementMatrices<2>::Matrix two_node_spring_stiffness(const Spring& spring,
                                                            const Mesh& mesh) {
  if (spring.scalar) return spring6(spring.stiffness, spring.axes);
  return spring6(spring.stiffness, spring.axes, mesh.coordinates(spring.node_a),
                 mesh.coordinates(spring.node_b));
}

/// `kernel(scheme)` for Consistent or Lumped; for Averaged, both and M = ½(M_c + M_l) (types.hpp).
template <typename Kernel>
auto with_mass_scheme(MassScheme scheme, Kernel&& kernel) {
  if (scheme != MassScheme::Averaged) return kernel(scheme);
  auto matrices = kernel(MassScheme::Consistent);
  matrices.M = 0.5 * (matrices.M + kernel(MassScheme::Lumped).M);
  return matrices;
}

/// Calls `visitor(nodes, matrices)` for every element, with `nodes` a std::array<int, N> of node
/// indices and `matrices` an ElementMatrices<N>. N is 1 (point mass, grounded spring), 2 (beam,
/// spring) 3 or 4 (shells).
template <typename Visitor>
void for_each_element(const Model& model, MassScheme mass_scheme, Visitor&& visitor) {
  const Mesh& mesh = model.mesh;
  for (const auto& shell : model.shells) {
    for (int c : mesh.groups()[shell.group].cells) {
      const Cell& cell = mesh.cell(c);
      if (cell.type == CellType::Quad4) {
        const std::array<int, 4> nodes{
            {cell.nodes[0], cell.nodes[1], cell.nodes[2], cell.nodes[3]}};
        const std::array<Vec3, 4> xyz{{mesh.coordinates(nodes[0]), mesh.coordinates(nodes[1]),
                                       mesh.coordinates(nodes[2]), mesh.coordinates(nodes[3])}};
        visitor(nodes, with_mass_scheme(mass_scheme, [&](MassScheme m) {
                  return shell_mitc4(xyz, shell.section, m);
                }));
      } else {
        const std::array<int, 3> nodes{{cell.nodes[0], cell.nodes[1], cell.nodes[2]}};
        const std::array<Vec3, 3> xyz{
            {mesh.coordinates(nodes[0]), mesh.coordinates(nodes[1]), mesh.coordinates(nodes[2])}};
        visitor(nodes, with_mass_scheme(mass_scheme, [&](MassScheme m) {
                  return shell_tri3(xyz, shell.section, m);
                }));
      }
    }
  }
  for (const auto& beam : model.beams) {
    const std::vector<int>& cells = mesh.groups()[beam.group].cells;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const Cell& cell = mesh.cell(cells[k]);
      const std::array<int, 2> nodes{{cell.nodes[0], cell.nodes[1]}};
      const Vec3& v = beam.cell_orientations.empty() ? beam.orientation : beam.cell_orientations[k];
      if (beam.cell_offsets.empty() && beam.cell_releases.empty()) {
        visitor(nodes, with_mass_scheme(mass_scheme, [&](MassScheme m) {
                  return beam3d(mesh.coordinates(nodes[0]), mesh.coordinates(nodes[1]), v,
                                beam.section, m);
                }));
      } else {
        visitor(nodes, with_mass_scheme(mass_scheme, [&](MassScheme m) {
                  return beam3d_with_end_conditions(
                      mesh.coordinates(nodes[0]), mesh.coordinates(nodes[1]), v, beam.section, m,
                      beam.cell_offsets.empty() ? std::array<Vec3, 2>{{Vec3::Zero(), Vec3::Zero()}}
                                                : beam.cell_offsets[k],
                      beam.cell_releases.empty() ? std::array<unsigned char, 2>{{0, 0}}
                                                 : beam.cell_releases[k]);
                }));
      }
    }
  }
  for (const auto& mass : model.point_masses) {
    ElementMatrices<1> matrices;
    matrices.M = point_mass_matrix(mass.mass, mass.inertia, mass.offset);
    visitor(std::array<int, 1>{{mass.node}}, matrices);
  }
  for (const auto& spring : model.springs) {
    if (spring.node_b == kGround) {
      ElementMatrices<1> matrices;
      matrices.K = spring_block(spring.stiffness, spring.axes);
      visitor(std::array<int, 1>{{spring.node_a}}, matrices);
    } else {
      ElementMatrices<2> matrices;
      matrices.K = two_node_spring_stiffness(spring, mesh);
      visitor(std::array<int, 2>{{spring.node_a, spring.node_b}}, matrices);
    }
  }
}

/// Calls `visitor(nodes, n)` with the node indices of every element (no matrices computed), in the
/// same order as for_each_element.
template <typename Visitor>
void for_each_element_nodes(const Model& model, Visitor&& visitor) {
  const Mesh& mesh = model.mesh;
  for (const auto& shell : model.shells) {
    for (int c : mesh.groups()[shell.group].cells)
      visitor(mesh.cell(c).nodes.data(), mesh.cell(c).n_nodes());
  }
  for (const auto& beam : model.beams) {
    for (int c : mesh.groups()[beam.group].cells) visitor(mesh.cell(c).nodes.data(), 2);
  }
  for (const auto& mass : model.point_masses) visitor(&mass.node, 1);
  for (const auto& spring : model.springs) {
    const int nodes[2] = {spring.node_a, spring.node_b};
    visitor(nodes, spring.node_b == kGround ? 1 : 2);
  }
}

/// Flags (6 per node) of the DOFs some element gives stiffness or mass: all six at shell and beam
/// nodes; at point masses and springs the DOFs whose diagonal term is nonzero.
std::vector<char> active_dofs(const Model& model);

}  // namespace carbody
