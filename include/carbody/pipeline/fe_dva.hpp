#pragma once
/// The FE route of `carbody dva`: equipment items of a carbody model as dynamic
/// vibration absorbers on one mode of the FE car body, their optimum mounts, and the re-solved
/// coupled modes.
///
/// Equipment items are found in the model, not declared: a point mass is an item when springs join
/// its rigid set (the mass node plus the slaves of RBE2 links mastered at it: the item's legs) to
/// nodes outside it. Those springs are its mounts; their outside ends are the mount points on the
/// car body (typically RBE3 reference nodes over the underframe pads). Point masses without such
/// springs are rigidly attached (part of the body) and are listed, not tuned.
///
/// Procedure (seed paper §4, docs/reference/SEED.md "FE generalisation"):
///  1. Bare body: the model without the items (their point masses, mounts and leg RBE2s removed;
///     the mount points stay, driven by their RBE3 links). Solved with the model's analysis band.
///  2. The target mode: `mode` (1-based in the bare body's mode list) or, by default, the first
///  mode
///     labelled "1st vertical bending" (post/mode_labels.hpp).
///  3. Per item (fe_absorber.hpp): φ_j = a·u_j at its n mount points from the mass-normalised bare
///     mode (a: the mount axis, default global z), µ = m·mean(φ_j²), f_opt = f/(1+µ) (Eq. 47),
///     ζ_opt = √(3µ/(8(1+µ)³)) (Den Hartog), k_opt = m(2πf_opt)², c_opt = 2ζ_opt·m·2πf_opt, each
///     mount carrying k_opt/n and c_opt/n along its spring axis closest to a (other axes
///     unchanged).
///  4. The model as given and the tuned model (every item on its optimum mounts at once) are
///  solved;
///     each mode is compared with the bare target mode by the MAC of the translations at the
///     car-body nodes (unweighted), so the coupled branches of the target mode can be read off (MAC
///     ≥ 0.2).
///  5. f_low / f_high per item: the two branches of the one-mode model (bare mode + that item alone
///     on its optimum mount, undamped): λ² − λ(ω_p² + ω_a²(1+µ)) + ω_p²ω_a² = 0.
/// Limitations: the tuning treats every item independently against the same bare mode (as the
/// paper does); µ from mean(φ²) over the mounts ignores the item's own rotary inertia (see
/// fe_absorber.hpp); the MAC is unweighted (a mass-weighted one would need both DOF maps' masses).
/// Damping c_opt is stored in the tuned springs but the modal solve is undamped.
#include <carbody/core/types.hpp>
#include <carbody/dva/dva_pipeline.hpp>
#include <carbody/dva/fe_absorber.hpp>
#include <carbody/io/modal_output.hpp>
#include <carbody/model/model.hpp>
#include <string>
#include <vector>

namespace carbody::dva {

/// One elastic mount of an item: a spring from the item's rigid set to a car-body node.
struct EquipmentMount {
  int spring = -1;     ///< index into Model::springs
  int body_node = -1;  ///< the spring's end on the car body (node index)
};

struct EquipmentItem {
  int point_mass = -1;  ///< index into Model::point_masses
  std::string name;
  double mass = 0.0;             ///< [kg]
  Vec3 position = Vec3::Zero();  ///< centre of mass, global [m]
  std::vector<int> item_nodes;   ///< the mass node and its RBE2 leg slaves
  std::vector<int> leg_links;    ///< indices into Model::rigid_links mastered at the mass node
  std::vector<EquipmentMount> mounts;
};

/// The items of `model` (point masses with at least one mount), in point-mass order. Point masses
/// without mounts are returned in `rigid_names` when it is given.
std::vector<EquipmentItem> find_equipment(const Model& model,
                                          std::vector<std::string>* rigid_names = nullptr);

/// The model without the items (step 1). Mesh and node numbering unchanged.
Model bare_body(const Model& model, const std::vector<EquipmentItem>& items);

/// The model with every item's mounts set to its design (step 3): along the spring axis closest to
/// `axis`, stiffness = k_opt/n and damping = c_opt/n; `designs` parallel to `items`.
Model tuned_model(const Model& model, const std::vector<EquipmentItem>& items,
                  const std::vector<AbsorberDesign>& designs, const Vec3& axis);

/// The spring axis (0..2, a row of Spring::axes) most aligned with `axis`.
int mount_axis_index(const Spring& spring, const Vec3& axis);

/// The one-mode branches of step 5 [Hz], (low, high).
std::pair<double, double> one_mode_branches(double primary_frequency_hz,
                                            double absorber_frequency_hz, double effective_ratio);

struct FeDvaSettings {
  int mode = 0;                 ///< 1-based bare-body mode; 0: the first "1st vertical bending"
  Vec3 axis = Vec3::UnitZ();    ///< mount axis a (unit vector)
  double mac_branch_min = 0.2;  ///< MAC above which a coupled mode is reported as a branch
  bool verbose = false;         ///< solver progress on stderr
};

/// A solved configuration: the model's outcome and the MAC of every mode against the target.
struct FeConfiguration {
  std::string name;  ///< bare, given, tuned
  SolveOutcome outcome;
  std::vector<double> mac;  ///< per mode, against the bare target mode
};

struct FeDvaReport {
  std::string model_file;
  double bare_mass = 0.0;      ///< total mass of the bare body [kg]
  double body_origin_x = 0.0;  ///< smallest x of the car-body nodes: positions are x − this [m]
  int target_mode = -1;        ///< 0-based index in the bare outcome
  std::string target_label;
  double target_frequency_hz = 0.0;
  std::vector<EquipmentItem> items;
  std::vector<FeAbsorberResult> designs;            ///< parallel to items
  std::vector<std::pair<double, double>> branches;  ///< step 5, parallel to items
  std::vector<std::string> rigid_items;             ///< point masses without mounts
  std::vector<FeConfiguration> configurations;      ///< bare, given, tuned
  Model tuned;                                      ///< the tuned model (step 3)
};

/// Steps 1–5 on a model already read (no files). Throws InputError when the model has no items,
/// no target mode, or a solve fails (the solver status is named).
FeDvaReport analyse_fe_dva(const Model& model, const FeDvaSettings& settings);

/// The FE route's settings from the options of `carbody dva` (mode, direction, quiet); throws
/// InputError for a negative mode or a direction other than x, y, z.
FeDvaSettings fe_dva_settings(const DvaOptions& options);

/// The text of DIR/dva.json for a report: input, bare mass, the target mode (`direction` is the
/// mount axis as given: x, y or z), per item the design and its branches, the rigid items, and per
/// configuration the status and the modes (frequency, label, MAC against the target).
std::string fe_dva_json_text(const FeDvaReport& report, const std::string& direction);

/// `carbody dva MODEL --out DIR`: prints the report; writes DIR/dva.csv (the analytic route's
/// columns; position = x − body_origin_x, mass_ratio = m / bare mass, shape_value = φ with its sign
/// [1/√kg]), DIR/dva_modes.csv (configuration,mode,frequency_hz,label,mac_target), DIR/dva.json
/// and, for a YAML model, DIR/<stem>_tuned.yaml (the model file with the tuned mount stiffness and
/// damping; the mesh path rewritten relative to DIR). Returns 0; throws InputError.
int run_fe_dva(const DvaOptions& options);

/// Dispatches on the input kind: vehicle file → run_dva (analytic), model file → run_fe_dva.
int run_dva_job(const DvaOptions& options);

}  // namespace carbody::dva
