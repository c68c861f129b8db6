#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/rigid_offset.hpp>
#include <carbody/reduction/modal_invariants.hpp>

namespace carbody {

Eigen::MatrixXd expand_columns(const DofMap& dofs, const Eigen::MatrixXd& reduced) {
  Eigen::MatrixXd nodal(static_cast<Eigen::Index>(kDofsPerNode) * dofs.n_nodes(), reduced.cols());
  for (Eigen::Index j = 0; j < reduced.cols(); ++j) nodal.col(j) = dofs.expand(reduced.col(j));
  return nodal;
}

ModalInvariants compute_modal_invariants(const Model& model, const DofMap& dofs,
                                         const SparseMatrix& M, const Eigen::MatrixXd& modes,
                                         MassScheme mass_scheme) {
  const Mesh& mesh = model.mesh;
  const int n_nodes = mesh.n_nodes();
  const Eigen::Index n_modes = modes.cols();
  ModalInvariants inv;

  // One element loop: nodal rigid-field loads F = M R (6 n_nodes × 6, rigid fields about the
  // origin), the rigid-body mass Σ Rₑᵀ Mₑ Rₑ and the scalar translational node-pair masses.
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(kDofsPerNode) * n_nodes, 6);
  std::vector<Eigen::Triplet<double, int>> pair_mass;
  for_each_element(model, mass_scheme, [&](const auto& nodes, const auto& matrices) {
    constexpr int N = static_cast<int>(std::tuple_size<std::decay_t<decltype(nodes)>>::value);
    if (matrices.M.isZero(0.0)) return;  // springs
    Eigen::Matrix<double, 6 * N, 6> R;
    for (int p = 0; p < N; ++p)
      R.template block<6, 6>(6 * p, 0) = rigid_offset_transform(mesh.coordinates(nodes[p]));
    const Eigen::Matrix<double, 6 * N, 6> MR = matrices.M * R;
    inv.rigid_body_mass += R.transpose() * MR;
    for (int p = 0; p < N; ++p) {
      F.block<6, 6>(6 * static_cast<Eigen::Index>(nodes[p]), 0) +=
          MR.template block<6, 6>(6 * p, 0);
      for (int q = 0; q < N; ++q) {
        const double m = matrices.M.template block<3, 3>(6 * p, 6 * q).trace() / 3.0;
        if (m != 0.0) pair_mass.emplace_back(nodes[p], nodes[q], m);
      }
    }
  });
  SparseMatrix scalar_mass(n_nodes, n_nodes);  // full symmetric storage
  scalar_mass.setFromTriplets(pair_mass.begin(), pair_mass.end());

  inv.I1 = inv.rigid_body_mass.topLeftCorner<3, 3>().trace() / 3.0;
  // M_R[3:6, 0:3] = Σ m [s]× (rotation rows, translation columns): its axial vector is Σ m s.
  const Mat3 moment = inv.rigid_body_mass.block<3, 3>(3, 0);
  inv.I2 = Vec3(0.5 * (moment(2, 1) - moment(1, 2)), 0.5 * (moment(0, 2) - moment(2, 0)),
                0.5 * (moment(1, 0) - moment(0, 1)));
  inv.I7 = inv.rigid_body_mass.bottomRightCorner<3, 3>();
  inv.I7 = 0.5 * (inv.I7 + inv.I7.transpose()).eval();

  const Eigen::MatrixXd U = expand_columns(dofs, modes);  // nodal shapes
  inv.I3 = F.leftCols(3).transpose() * U;
  inv.I4 = F.rightCols(3).transpose() * U;
  inv.I6 = modes.transpose() * (M.selfadjointView<Eigen::Lower>() * modes);
  inv.I6 = 0.5 * (inv.I6 + inv.I6.transpose()).eval();

  // Second-order invariants from the component matrices Φ_a (n_nodes × n_modes).
  std::array<Eigen::MatrixXd, 3> phi, m_phi;
  Eigen::MatrixXd coordinates(n_nodes, 3);
  for (int p = 0; p < n_nodes; ++p) coordinates.row(p) = mesh.coordinates(p).transpose();
  for (int a = 0; a < 3; ++a) {
    phi[a].resize(n_nodes, n_modes);
    for (int p = 0; p < n_nodes; ++p)
      phi[a].row(p) = U.row(static_cast<Eigen::Index>(kDofsPerNode) * p + a);
    m_phi[a] = scalar_mass * phi[a];
  }
  std::array<std::array<Eigen::MatrixXd, 3>, 3> C;  // C[b][c] = Φ_bᵀ m Φ_c
  for (int b = 0; b < 3; ++b) {
    for (int c = 0; c < 3; ++c) C[b][c] = phi[b].transpose() * m_phi[c];
  }
  const Eigen::MatrixXd trace = C[0][0] + C[1][1] + C[2][2];
  inv.I5[0] = C[1][2] - C[2][1];
  inv.I5[1] = C[2][0] - C[0][2];
  inv.I5[2] = C[0][1] - C[1][0];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) inv.I9[a][b] = a == b ? (C[b][a] - trace).eval() : C[b][a];
  }
  // I8_j(a, b) = Σ m_pq s_b(p) φ_{j,a}(q) − δ_ab Σ m_pq s(p)·φ_j(q).
  Eigen::MatrixXd s_m_phi(9, n_modes);  // row 3a + b: S_bᵀ m Φ_a
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) s_m_phi.row(3 * a + b) = coordinates.col(b).transpose() * m_phi[a];
  }
  inv.I8.assign(static_cast<std::size_t>(n_modes), Mat3::Zero());
  for (Eigen::Index j = 0; j < n_modes; ++j) {
    const double s_dot_phi = s_m_phi(0, j) + s_m_phi(4, j) + s_m_phi(8, j);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b)
        inv.I8[static_cast<std::size_t>(j)](a, b) =
            s_m_phi(3 * a + b, j) - (a == b ? s_dot_phi : 0.0);
    }
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n_nodes);
  const Eigen::VectorXd row_sums = scalar_mass * ones;
  inv.scalar_mass = row_sums.sum();
  inv.scalar_first_moment = coordinates.transpose() * row_sums;
  return inv;
}

}  // namespace carbody
