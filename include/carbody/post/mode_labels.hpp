#pragma once
/// Automatic car-body mode labels from a quantitative criterion, with the fraction that supports
/// each label so it can be checked.
///
/// Axes: x longitudinal (the car-body axis), y lateral, z vertical (global axes). Kinetic energy is
/// measured with the nodes' translational lumped masses, T = Σ m_i |u_i|² (rotational inertia of
/// nodes is ignored for labelling; point masses count with their mass).
/// Steps, for each mode shape u (translations at the nodes):
///  0. Rotation modes: if T < rotational_share (modes are mass-normalised), the mode lives in the
///     nodal rotations: "k-th torsion" when rotations about x dominate, else "rotation".
///  1. Rigid: the mass-weighted least-squares rigid motion of the whole model; if it carries more
///     than `rigid_fraction_min` of T → "rigid: longitudinal | sway | bounce | roll | pitch | yaw"
///     by the largest kinetic term (m v² per translation, θᵀJθ per rotation about the CG). Only
///     for models without fixed supports (springs to ground allowed).
///  2. Energy partition of the elastic part T_e = T − T_rigid (global rigid fit removed), every
///     share a fraction of T_e:
///     - beam-like: the structure without the point masses is cut into `n_sections` slices along
///       x; the mass-weighted rigid motion (t, θ) of each slice is fitted and its energy split by
///       the diagonal terms of the 6×6 normal matrix N: vertical bending N_zz t_z² + N_θyθy θ_y²,
///       lateral bending N_yy t_y² + N_θzθz θ_z², torsion N_θxθx θ_x², longitudinal N_xx t_x²;
///     - equipment: m_k |u_k − u_s(c_k)|² of each point mass k, its motion relative to the rigid
///       motion u_s of the slice s it hangs from, evaluated at its centre of gravity c_k (the
///       share of all items is the equipment component, the largest single item the candidate
///       for the label); the rest of its energy, m_k |u_k|² minus that, rides with the section
///       and is added to the slice's beam-like shares in their proportion;
///     - cross-section deformation: the residual of the slice fits is fitted, slice by slice, on
///       three section fields about the slice centroid (y₀, z₀), with half width b and half
///       height h of the structure: lateral stretch (u_y = (y − y₀)/b: side walls in anti-phase),
///       vertical stretch (u_z = (z − z₀)/h: roof against floor), together "breathing", and the
///       pure shear of the section u_y = (z − z₀)/h, u_z = (y − y₀)/b, "diagonal distortion"
///       (rhombic: one diagonal lengthens, the other shortens);
///     - local: what the fits leave, T_e minus all the above, attributed to the group with the
///       largest share of the remaining motion ("local: <group>", a panel mode).
///     The label is the largest share ("equipment: <name>", "k-th vertical bending", "k-th lateral
///     bending", "k-th torsion", "k-th longitudinal", "breathing", "diagonal distortion", "local:
///     <group>"); the second largest, when at least `secondary_fraction_min`, is the secondary
///     label (printed as "label + secondary"). k counts the sign changes of the slice motion
///     along x (free-free: 2 nodes → 1st bending, 1 node → 1st torsion).
/// Limitation: assumes a car body elongated along global x; labels of strongly coupled modes pick
/// the dominant mechanism and report its fraction.
#include <carbody/core/mode_quantities.hpp>
#include <carbody/core/types.hpp>
#include <carbody/model/model.hpp>
#include <string>
#include <vector>

namespace carbody {

struct ModeLabelOptions {
  int n_sections = 20;
  double rigid_fraction_min = 0.9;
  double secondary_fraction_min = 0.2;
  /// A mass-normalised mode (φᵀMφ = 1) whose translational energy is below this is a rotation
  /// mode (torsion of beam lines): labelled from the nodal rotations per slice.
  double rotational_share = 0.05;
};

/// The shares of step 2 are ShapeComponent, the labels ModeLabel (core/mode_quantities.hpp).
/// `nodal_modes`: the mass-normalised modes at every node (6·n_nodes × n_modes, node-major, as
/// SolveOutcome::nodal_modes); one label per column.
std::vector<ModeLabel> label_modes(const Model& model, const Eigen::MatrixXd& nodal_modes,
                                   const ModeLabelOptions& options = {});

}  // namespace carbody
