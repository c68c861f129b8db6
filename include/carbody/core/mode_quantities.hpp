#pragma once
/// Quantities of computed modes as plain data: the model's mass properties, the modal
/// participation table, the rigid-mode check and the shape labels. post/ computes them
/// (post/mass_properties.hpp, post/modal_quantities.hpp, post/mode_labels.hpp, where each
/// definition is given in full); the writers (io/) and the pipelines read them.
#include <array>
#include <carbody/core/types.hpp>
#include <string>

namespace carbody {

/// Mass, centre of mass and inertia tensor of the model (post/mass_properties.hpp).
struct MassProperties {
  double mass = 0.0;                   ///< [kg]
  Vec3 center_of_mass = Vec3::Zero();  ///< [m]
  Mat3 inertia = Mat3::Zero();         ///< tensor about the centre of mass [kg·m²]
};

/// Modal participation (Nastran MEFFMASS convention, post/modal_quantities.hpp), mode i, rigid
/// direction j (x y z rx ry rz; rotations about the centre of mass):
///   L_ij = φ_iᵀ M r_j,  m_i = φ_iᵀ M φ_i (generalised mass),  Γ_ij = L_ij / m_i,
///   effective mass m_eff,ij = L_ij² / m_i,  cumulative fraction Σ_{k≤i} m_eff,kj / (r_jᵀ M r_j).
/// Effective "masses" of rotations are inertias [kg·m²].
struct ParticipationTable {
  Eigen::VectorXd generalized_mass;     ///< m_i [kg]
  Eigen::MatrixXd factors;              ///< Γ (n_modes × 6)
  Eigen::MatrixXd effective_mass;       ///< m_eff (n_modes × 6) [kg, kg·m²]
  Eigen::MatrixXd cumulative_fraction;  ///< (n_modes × 6)
  Vec6 reference = Vec6::Zero();  ///< r_jᵀ M r_j: mass (×3) and inertias (×3) of the free DOFs
};

/// Rigid-mode check (post/modal_quantities.hpp, check_rigid_modes): the rigid-body motions the
/// supports leave free that the request includes (expected) against the computed modes below the
/// threshold (found); `diagnosis` names the DOFs of extra near-zero modes (mechanisms).
struct RigidModeCheck {
  int expected = 0;
  int found = 0;
  bool ok = true;
  double threshold_hz = 0.0;  ///< [Hz]
  std::string diagnosis;
};

/// The elastic energy shares of a mode shape (post/mode_labels.hpp, step 2), in the order of
/// shape_component_names().
enum class ShapeComponent {
  VerticalBending,
  LateralBending,
  Torsion,
  Longitudinal,
  Breathing,
  Rhombic,
  Equipment,
  Local
};
constexpr int kNumShapeComponents = 8;
/// "vertical_bending", "lateral_bending", "torsion", "longitudinal", "breathing", "rhombic",
/// "equipment", "local" (column names of modes.csv).
const std::array<const char*, kNumShapeComponents>& shape_component_names();

/// The shape label of one mode and the kinetic-energy fractions behind it (post/mode_labels.hpp:
/// T the mode's kinetic energy, T_e its elastic part).
struct ModeLabel {
  std::string label;
  double fraction = 0.0;        ///< the energy fraction behind the label
  std::string secondary_label;  ///< second largest share when ≥ secondary_fraction_min, else empty
  double secondary_fraction = 0.0;
  double rigid_fraction = 0.0;  ///< step 1 (of T)
  double beam_fraction =
      0.0;  ///< beam-like share of T_e (vertical + lateral + torsion + longitudinal)
  double equipment_fraction = 0.0;  ///< largest point-mass share of T_e
  /// Step 2 shares of T_e (zero for rigid and rotation-only modes); they sum to 1.
  std::array<double, kNumShapeComponents> components{};
  std::string dominant_group;  ///< group (or point mass) with the largest share of T
  double dominant_group_fraction = 0.0;
  /// "label (0.87)" or "label (0.45) + secondary (0.30)".
  std::string text() const;
};

}  // namespace carbody
