#pragma once
/// FE generalisation of the DVA tuning (seed docs/reference/SEED.md §4.2 note): equipment
/// items on a solved FE car body. Pure function, no I/O, no model access: the caller extracts the
/// mode values.
///
/// Inputs per item: its mass m [kg] and the values φ_j of ONE mass-normalised car-body mode
/// (φᵀ M φ = 1, units 1/√kg) at its n mount points, each taken along the mount axis (normally the
/// vertical component UZ). Effective mass ratio:
///   µ = m · (1/n) Σ_j φ_j²
/// i.e. the mean of φ² over the mounts — equivalent to lumping m/n at each mount; exact for a rigid
/// item whose mounts all move alike (φ_j equal). If the φ_j differ strongly (a mount near a node
/// line, or the item rocks) the item's own rotations matter and this is an approximation; compare
/// `mean_value²` with `mean_square` (their difference is the variance of φ over the mounts).
/// Then f_opt = f / (1 + µ), ζ_opt = √(3µ / (8(1+µ)³)), k_opt = m (2π f_opt)², c_opt = 2 ζ_opt m 2π
/// f_opt, split equally over the n mounts (absorber_tuning.hpp). Consistency with the analytic beam
/// route: for a uniform beam φ = Y_1/√(ρAL), so µ = m Y_1²/(ρAL) = u Y_1².
#include <carbody/dva/absorber_tuning.hpp>
#include <string>
#include <vector>

namespace carbody::dva {

struct FeAbsorberInput {
  std::string name;
  double mass = 0.0;  ///< item mass [kg]
  std::vector<double>
      mode_values;  ///< φ at each mount along the mount axis [1/√kg]; size = n mounts
};

struct FeAbsorberResult {
  AbsorberDesign
      design;  ///< shape_value = sign(mean φ)·√(mean φ²) [1/√kg]; n_mounts = mode_values.size()
  double mean_value = 0.0;   ///< (1/n) Σ φ_j
  double mean_square = 0.0;  ///< (1/n) Σ φ_j²
};

/// Tunes one item to a car-body mode of frequency `mode_frequency_hz` (f > 0). Throws InputError
/// for an empty mount list, non-finite φ, m ≤ 0 or f ≤ 0.
FeAbsorberResult design_fe_absorber(const FeAbsorberInput& item, double mode_frequency_hz);

/// Every item, each tuned independently to the same mode (as the seed paper does per item).
std::vector<FeAbsorberResult> design_fe_absorbers(const std::vector<FeAbsorberInput>& items,
                                                  double mode_frequency_hz);

}  // namespace carbody::dva
