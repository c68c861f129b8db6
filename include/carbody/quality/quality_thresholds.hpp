#pragma once
/// Pass/warn/fail limits for the shell metrics and the mesh checks.
///
/// Defaults are carbody project defaults from common car-body practice
/// (docs/reference/MESH_QUALITY.md: "no authoritative public source; use as configurable project
/// defaults"), translated to each metric:
///
/// - equiangular_skewness: warn > 0.5, fail > 0.9 (0.5 ≡ quad angles 45–135°, tri 30–120°;
///   0.9 = ANSYS "bad (sliver)").
/// - equilateral_area_skewness: warn > 0.5, fail > 0.9 (the same ANSYS skewness bands).
/// - orthogonal_quality: warn < 0.20, fail < 0.15 (spectrum bands: below "good", "bad").
/// - aspect_ratio (Verdict): warn > 2, fail > 3 (Verdict value of 3:1 and 5:1 rectangles;
///   car-body aspect < 5).
/// - edge_ratio: warn > 3, fail > 5 (car-body aspect, longest/shortest side, < 5).
/// - verdict_skew: warn > 0.7072, fail > 0.8661 (sin 45°, sin 60° rounded up: the Nastran skew
///   angles 45°/60°).
/// - taper (Verdict): warn > 0.7, no fail (Verdict acceptable range 0–0.7).
/// - warpage (Verdict, 1 = flat): warn < 0.3, no fail (Verdict acceptable range 0.3–1).
/// - warp_angle_deg: warn > 10°, fail > 15° (car-body warp < 10–15°).
/// - scaled_jacobian: warn quad < 0.7, tri < 0.577; fail < 0.3 (≈ sin 45° for quads,
///   (2/√3) sin 30° for tris; 0.3 ≈ a 15° corner and the Verdict lower limit).
/// - min_angle_deg: warn quad < 45°, tri < 30°; fail < 15° (car-body angles; Nastran
///   vertex-angle warning 15°).
/// - max_angle_deg: warn quad > 135°, tri > 120°; fail > 165° (car-body angles; Nastran
///   vertex-angle warning 165°).
/// - skew_angle_deg: warn quad > 45°, tri > 50°; fail quad > 60°, tri > 70° (car-body skew
///   45–60°; a 30-30-120° triangle has 49°, a 15° sliver 61–70°).
/// - taper_ratio_nastran: reported only (no public limit for this definition).
///
/// Mesh checks (fixed severities): degenerate or duplicate elements and beams parallel to their
/// orientation vector fail; coincident nodes, unused nodes, inconsistent normals and short beams
/// warn; the triangle share warns above 5 % and fails above 10 % of the shells.
#include <array>
#include <carbody/quality/shell_metrics.hpp>

namespace carbody::quality {

enum class QualityStatus { Pass = 0, Warn = 1, Fail = 2 };
/// "pass", "warn", "fail".
const char* status_name(QualityStatus status);
/// The more severe of the two.
QualityStatus worse(QualityStatus a, QualityStatus b);

/// Limits of one metric for one cell type. "Beyond" means above for a higher-is-worse metric and
/// below otherwise (ShellMetricInfo::higher_is_worse). NaN disables a limit.
struct MetricLimits {
  double warn = kNaN;
  double fail = kNaN;
};

struct MetricThreshold {
  MetricLimits triangle;
  MetricLimits quad;
  const MetricLimits& for_corners(int n_corners) const { return n_corners == 3 ? triangle : quad; }
};

/// The car-body defaults of the table above, indexed by ShellMetric.
std::array<MetricThreshold, kNumShellMetrics> car_body_metric_thresholds();

struct QualityThresholds {
  std::array<MetricThreshold, kNumShellMetrics> metrics = car_body_metric_thresholds();
  /// Nodes closer than this are coincident; also the zero-length limit of edges and beams [m].
  double coincident_node_tolerance = 1.0e-6;
  /// A shell is zero-area when |area| ≤ zero_area_tolerance · L_max² (dimensionless).
  double zero_area_tolerance = 1.0e-10;
  /// Beams shorter than this are listed as near-zero length (warn) [m].
  double min_beam_length = 1.0e-4;
  /// Share of triangles among the shell elements: warn / fail above (car-body practice 5–10 %).
  double triangle_fraction_warn = 0.05;
  double triangle_fraction_fail = 0.10;
  /// Length of the worst-element list.
  int n_worst_elements = 20;

  MetricThreshold& operator[](ShellMetric metric) { return metrics[static_cast<int>(metric)]; }
  const MetricThreshold& operator[](ShellMetric metric) const {
    return metrics[static_cast<int>(metric)];
  }
};

/// Status of one metric value of a shell with `n_corners` corners. A non-finite value (undefined,
/// e.g. a degenerate element) fails.
QualityStatus classify(ShellMetric metric, double value, int n_corners,
                       const QualityThresholds& thresholds);

}  // namespace carbody::quality
