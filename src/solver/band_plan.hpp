#pragma once
/// A request (core/modal_request.hpp) as the modal solver plans it: eigenvalue indices from the
/// bottom of the spectrum and the points of its Sturm certificate (private to src/solver/).
#include <carbody/core/types.hpp>
#include <carbody/solver/modal_solver.hpp>
#include <limits>
#include <string>

namespace carbody::modal_detail {

using Index = Eigen::Index;

/// The request (core/modal_request.hpp) as eigenvalue indices and certificate points. Modes are
/// computed from the bottom of the spectrum (σ < 0); those below the band's lower end (count_low of
/// them) are dropped at the end.
struct BandPlan {
  double omega2_low = -std::numeric_limits<double>::infinity();  ///< −∞: open
  double omega2_high = std::numeric_limits<double>::infinity();  ///< +∞: open
  int count_low = 0;  ///< ν(ω²_low): modes below the band (0 when open)
  /// The count at ω²_high was made before the eigensolve (n_band valid): the certificate is the
  /// band's when n_band ≤ k_max, else (gap) a count between modes k_max and k_max + 1.
  bool band_counted = false;
  int n_band = std::numeric_limits<int>::max() / 2;  ///< ν(ω²_high) when band_counted
  /// The certificate is a count in the gap between mode k_max and k_max + 1 (1-based, from the
  /// bottom) — or, when the band's top comes first (solve-first with a finite ω²_high), the count
  /// at ω²_high.
  bool gap = false;
  Index k_max = 0;                ///< last wanted mode from the bottom (count_low + N)
  Index wanted = 0;               ///< modes to compute from the bottom (k_max + 1 for a gap)
  bool cap_is_max_modes = false;  ///< N is the max_modes cap (the request has no n_modes)
  double f_low_hz() const { return frequency_hz(omega2_low); }
  double f_high_hz() const { return frequency_hz(omega2_high); }
};

/// Records one Sturm count of the certificate.
void add_certificate_point(ModalResult& result, const std::string& what, double omega2, int count);

}  // namespace carbody::modal_detail
