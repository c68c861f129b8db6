#pragma once
/// Inertia invariants I1–I9 of a flexible body with mode shapes φ_j (translation) and φ*_j
/// (rotation) at the nodes, positions s about the body reference (the global origin), as in
/// Adams/Flex, SIMPACK SID and MBDyn (docs/reference/MBS_FORMATS.md; Shabana, "Dynamics of
/// Multibody Systems", 3rd ed., §5.5; Schwertassek & Wallrapp 1999, Table 6.9):
///   I1 = Σ m,  I2 = Σ m s,  I3_j = Σ m φ_j,  I4_j = Σ (m s̃ φ_j + I φ*_j),  I5_jk = Σ m φ̃_j φ_k,
///   I6_jk = Σ (m φ_jᵀφ_k + φ*_jᵀ I φ*_k),  I7 = Σ (m s̃ᵀ s̃ + I),  I8_j = Σ m s̃ φ̃_j,
///   I9_jk = Σ m φ̃_j φ̃_k.
/// With consistent (non-diagonal) element masses the sums are NOT taken over a diagonal lump; they
/// are the quadratic forms of the element mass matrices Mₑ themselves (one element loop,
/// assembly/element_loop.hpp, the same Mₑ as the assembled M and the mass report):
///  - I1, I2, I7 (rigid-rigid) and I3, I4 (rigid-elastic) are exact: with R the nodal rigid fields
///    about the origin (unit translations, unit rotations u = θ × s), [I1 I2ᵀ…; I7] = Σₑ Rₑᵀ Mₑ Rₑ
///    (= AssembledSystem::rigid_body_mass) and [I3; I4] = Σₑ Rₑᵀ Mₑ Φₑ (rotary inertia and offset
///    masses included, fixed and dependent nodes included through the expanded shapes).
///  - I6 = Φᵀ M̂ Φ with the assembled reduced M̂ (identical to Σₑ Φₑᵀ Mₑ Φₑ).
///  - I5, I8, I9 (second order: products of two fields at a point) use the translational "scalar"
///    mass m_pq = tr(Mₑ[p,q]_tt)/3 between nodes p and q, Σ over node pairs instead of points:
///    e.g. I9_jk(a,b) = Σ_pq m_pq φ_{k,a}(q) φ_{j,b}(p) − δ_ab Σ_pq m_pq φ_j(p)·φ_k(q).
///    This is the exact ∫ρ(…)dV of the FE interpolation when an element's translational mass is
///    isotropic, m_pq I₃ (shells, point masses); for beams (different axial and transverse
///    consistent coefficients, translation–rotation coupling) and for the offset of point masses it
///    is an approximation of O(element size) in these second-order terms only.
#include <array>
#include <carbody/dof/dof_map.hpp>
#include <carbody/model/model.hpp>
#include <vector>

namespace carbody {

struct ModalInvariants {
  double I1 = 0.0;                                   ///< [kg]
  Vec3 I2 = Vec3::Zero();                            ///< [kg·m]
  Eigen::MatrixXd I3;                                ///< 3 × n_modes
  Eigen::MatrixXd I4;                                ///< 3 × n_modes
  std::array<Eigen::MatrixXd, 3> I5;                 ///< I5[a](j, k) = (Σ m φ_j × φ_k)_a
  Eigen::MatrixXd I6;                                ///< n_modes × n_modes
  Mat3 I7 = Mat3::Zero();                            ///< inertia tensor about the origin [kg·m²]
  std::vector<Mat3> I8;                              ///< per mode, 3 × 3
  std::array<std::array<Eigen::MatrixXd, 3>, 3> I9;  ///< I9[a][b](j, k) = (Σ m φ̃_j φ̃_k)_ab
  Mat6 rigid_body_mass = Mat6::Zero();  ///< Σₑ Rₑᵀ Mₑ Rₑ about the origin (this loop)
  double scalar_mass = 0.0;             ///< Σ_pq m_pq (equals I1 for every element)
  Vec3 scalar_first_moment = Vec3::Zero();  ///< Σ_pq m_pq s_q (equals I2 for isotropic elements)
  int n_modes() const { return static_cast<int>(I6.cols()); }
};

/// Invariants of the modes (columns of `modes`, reduced equations of `dofs`), with `M` the
/// assembled reduced mass of the same model and scheme.
ModalInvariants compute_modal_invariants(const Model& model, const DofMap& dofs,
                                         const SparseMatrix& M, const Eigen::MatrixXd& modes,
                                         MassScheme mass_scheme);

/// Nodal shapes (6 per node, node-major UX..RZ) of reduced vectors: U = T X (DofMap::expand).
Eigen::MatrixXd expand_columns(const DofMap& dofs, const Eigen::MatrixXd& reduced);

}  // namespace carbody
