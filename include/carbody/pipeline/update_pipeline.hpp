#pragma once
/// `carbody update MODEL --targets T.yaml --out DIR`: model updating to measured frequencies.
///
/// Targets file (YAML):
///     parameters:                  # what may change, with bounds (post/eigen_sensitivity.hpp)
///       - {name: roof_t, kind: shell_thickness, target: roof, lower: 0.0015, upper: 0.003}
///       - {name: mounts, kind: spring_stiffness_scale, target: "E3_mount*", lower: 0.5, upper: 2}
///     targets:                     # frequencies of modes found by label ...
///       - {label: 1st vertical bending, frequency_hz: 12.14, weight: 1}
///     test_modes: test.csv         # ... and/or test shapes (.csv, .unv), paired by MAC
///     min_mac: 0.6                 # pairing threshold for test_modes
///     tolerance: 0.01              # sensor-to-node matching distance [m]
///     regularisation: 1e-6         # α (below)
///     max_iterations: 30
/// Relative paths are relative to the targets file. A label target pairs with the mode whose
/// label (post/mode_labels.hpp, the label without its fraction) equals it, nearest in frequency;
/// test modes pair with FE modes by the Hungarian MAC pairing of `carbody compare` (each iteration
/// anew, so the pairing follows mode swaps), and each paired test mode is a frequency target.
///
/// Method: bounded, regularised Levenberg–Marquardt on x_j = ln(p_j / p_j⁰) (relative changes;
/// bounds are boxes in x), residuals r_k = w_k (f_k − f̂_k)/f̂_k,
///   J_kj = w_k p_j (∂f_k/∂p_j)/f̂_k,  ∂f/∂p = (∂λ/∂p)/(8π² f)   (λ = (2πf)²,
///   eigen_sensitivity.hpp), (JᵀJ + α I + μ diag(JᵀJ)) δ = −(Jᵀ r + α x),  x ← clamp(x + δ),
/// a step is taken only when ‖r‖² + α‖x‖² decreases (μ ÷ 3), else μ × 4 (Marquardt 1963). Stops
/// when the largest step is < 1e-9 or the cost changes by < 1e-14 relatively.
///
/// Outputs in DIR (atomic files): updated.yaml (the model file with the updated values, which
/// `carbody solve` runs as it is: shell thickness, a per-group copy of the material for E, beam
/// section values, spring stiffnesses, point-mass mass and inertia; `mesh:` re-pointed),
/// history.csv (iteration, cost, parameter values), update.csv (one row per target: frequency
/// target, before, after, change, error before/after, MAC before/after for test modes),
/// sensitivity.csv (relative sensitivities (p_j/f_k) ∂f_k/∂p_j at the result, one row per target),
/// update.json. tools/plot_update.py DIR draws sensitivity.png and history.png.
/// Limitation: YAML models only (decks carry no such structure to write back).
#include <carbody/post/eigen_sensitivity.hpp>
#include <string>
#include <vector>

namespace carbody {

struct FrequencyTarget {
  std::string label;  ///< mode label to pair with ("" for test modes)
  double frequency_hz = 0.0;
  double weight = 1.0;
};

struct UpdateSpec {
  std::vector<ModelParameter> parameters;
  std::vector<FrequencyTarget> targets;
  std::string test_modes;  ///< path (resolved), "" none
  double min_mac = 0.6;
  double tolerance = 0.01;
  double regularisation = 1e-6;
  int max_iterations = 30;
};

/// Reads a targets file (above). Throws InputError naming file and entry.
UpdateSpec read_update_spec(const std::string& path);

/// One target of the result table.
struct TargetRow {
  std::string name;  ///< label, or "test mode N"
  double target_hz = 0.0;
  double before_hz = NAN, after_hz = NAN;
  int mode_before = -1, mode_after = -1;  ///< 1-based FE modes paired (−1: none)
  double mac_before = NAN, mac_after = NAN;
};

struct UpdateResult {
  std::vector<double> initial_values, final_values;
  std::vector<std::vector<double>> history;  ///< parameter values per accepted iteration
  std::vector<double> cost_history;
  std::vector<TargetRow> rows;
  Eigen::MatrixXd relative_sensitivity;  ///< targets × parameters, (p/f) ∂f/∂p at the result
  bool converged = false;
  int iterations = 0;
};

/// Runs the updating of a YAML model (read_model) against `spec`.
UpdateResult update_model(const Model& base, const UpdateSpec& spec, bool verbose);

/// Writes `base_path`'s YAML with the parameters set to `values` to `out_path` (see above).
void write_updated_model(const std::string& base_path, const std::string& out_path,
                         const std::vector<ModelParameter>& parameters,
                         const std::vector<double>& values);

struct UpdateOptions {
  std::string model_path;
  std::string targets_path;
  std::string out_dir;
  bool quiet = false;
};

/// The `update` job. Returns 0 when converged, 3 otherwise; throws InputError.
int run_update(const UpdateOptions& options);

}  // namespace carbody
