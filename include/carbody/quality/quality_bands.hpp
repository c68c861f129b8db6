#pragma once
/// Quality bands for the band report: the official ANSYS skewness bands and the "mesh metrics
/// spectrum" bands of ANSYS training material used by the seed paper (Fig. 3). Definitions in
/// docs/reference/MESH_QUALITY.md.
///
/// Band semantics: a band with lower == upper is a point band (|value − lower| ≤
/// kPointBandTolerance), checked first; any other band is the half-open interval [lower, upper),
/// except that the band with the largest upper bound also takes values equal to it. Values outside
/// every band go to the nearest end band.
///
/// The spectrum chart leaves gaps (skewness 0.94–0.95 and 0.97–0.98, OQ 0.14–0.15 and 0.69–0.70);
/// here each band extends up to the next band's lower limit, so every element is counted once.
/// The ANSYS Meshing User's Guide defines no official orthogonal-quality bands (only the 0–1
/// range), so orthogonal quality is reported in the spectrum bands only.
#include <carbody/quality/shell_metrics.hpp>
#include <vector>

namespace carbody::quality {

inline constexpr double kPointBandTolerance = 1.0e-9;

struct BandDefinition {
  const char* label;
  double lower;
  double upper;
};

struct BandScheme {
  const char* key;                    ///< quality.json key: "ansys_official", "spectrum_seed_paper"
  const char* title;                  ///< heading of the text report
  std::vector<BandDefinition> bands;  ///< in report order
};

/// Official ANSYS skewness bands (any skewness measure): 0 equilateral; >0–0.25 excellent;
/// 0.25–0.5 good; 0.5–0.75 fair; 0.75–0.9 poor; 0.9–<1 bad (sliver); 1 degenerate.
const BandScheme& ansys_skewness_bands();
/// Spectrum skewness bands: 0–0.25 excellent; 0.25–0.50 very good; 0.50–0.80 good;
/// 0.80–0.95 acceptable; 0.95–0.98 bad; 0.98–1.00 unacceptable.
const BandScheme& spectrum_skewness_bands();
/// Spectrum orthogonal-quality bands: 0–0.001 unacceptable; 0.001–0.15 bad; 0.15–0.20 acceptable;
/// 0.20–0.70 good; 0.70–0.95 very good; 0.95–1.00 excellent.
const BandScheme& spectrum_orthogonal_quality_bands();

/// The band schemes reported for `metric` (skewness measures and orthogonal quality; empty for
/// the others, which are banded by their pass/warn/fail thresholds only).
std::vector<const BandScheme*> band_schemes_for(ShellMetric metric);

/// Index of the band of `value` in `scheme.bands`, or −1 for NaN.
int band_index(const BandScheme& scheme, double value);

}  // namespace carbody::quality
