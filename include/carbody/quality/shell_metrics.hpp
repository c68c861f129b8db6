#pragma once
/// Shell-element quality metrics: the ONE place where every metric carbody reports is defined.
///
/// Each enumerator of ShellMetric documents its formula, its source and its range. The ANSYS and
/// Nastran-style metrics are computed here (Eigen only); the Verdict metrics are computed by VTK's
/// vtkMeshQuality (see verdict_metrics.hpp) and only documented here. Definitions follow
/// docs/reference/MESH_QUALITY.md.
///
/// Conventions: corners P0..P(n-1) in the cell's node order (n = 3 or 4), coordinates [m], angles
/// in degrees where the key ends in `_deg`. A metric that does not apply to a cell type (e.g. taper
/// of a triangle) is NaN. Non-planar quads: corner angles are measured in 3D, the element normal is
/// the diagonal cross product n = (P2 − P0) × (P3 − P1).
#include <array>
#include <carbody/core/types.hpp>
#include <limits>

namespace carbody::quality {

enum class ShellMetric : int {
  /// ANSYS normalised equiangular skewness (ANSYS Meshing User's Guide, "Skewness"):
  ///   skew = max[(θmax − θe)/(180° − θe), (θe − θmin)/θe],  θe = 60° (tri), 90° (quad),
  /// θ the interior corner angles. Range 0 (equilateral/square) … 1 (degenerate); a concave quad
  /// (an angle > 180°) is clamped to 1. Tri and quad.
  EquiangularSkewness = 0,
  /// ANSYS orthogonal quality, 2D (face) form (ANSYS Meshing User's Guide, "Orthogonal Quality"):
  ///   OQ = min_i (A_i · e_i) / (|A_i| |e_i|),
  /// A_i the in-plane outward normal of edge i (A_i = (P_{i+1} − P_i) × n̂), e_i the vector from
  /// the face centroid (area-weighted) to the midpoint of edge i. Range 0 (worst) … 1 (best),
  /// negative cosines (centroid outside an edge: concave/inverted) are clamped to 0. Tri and quad.
  OrthogonalQuality,
  /// ANSYS equilateral-volume skewness, area form (ANSYS Meshing User's Guide, "Skewness"):
  ///   skew = (A_opt − A)/A_opt,  A_opt = (3√3/4) R² the equilateral triangle with the same
  /// circumradius R = abc/(4A); evaluated as 1 − 64 A³ / (3√3 a² b² c²) so that A → 0 gives 1.
  /// Range 0 … 1. Triangles only.
  EquilateralAreaSkewness,
  /// Verdict aspect ratio (vtkMeshQuality; Pebay 2004 for quads, Pebay & Baker 2003 for tris):
  ///   quad L_max (ΣL_i) / (4A),  tri L_max (ΣL_i) / (4√3 A).  1 for the square/equilateral.
  AspectRatio,
  /// Verdict edge ratio (vtkMeshQuality): L_max / L_min. Equals the Nastran/OptiStruct "aspect"
  /// (longest/shortest side). 1 for the square/equilateral. Tri and quad.
  EdgeRatio,
  /// Verdict quad skew (vtkMeshQuality): |X̂1 · X̂2|, principal axes X1 = (P1−P0)+(P2−P3),
  /// X2 = (P2−P1)+(P3−P0). 0 for a rectangle. Equals sin(skew_angle_deg). Quads only.
  VerdictSkew,
  /// Verdict quad taper (vtkMeshQuality): |X12| / min(|X1|, |X2|), X12 = (P0−P1)+(P2−P3).
  /// 0 for a parallelogram. Quads only.
  Taper,
  /// Verdict quad warpage as coded in VTK 9.1 (vtkMeshQuality::QuadWarpage):
  ///   min(n̂0·n̂2, n̂1·n̂3)³, n̂_i the unit corner normals (N0 = L3 × L0, …).
  /// 1 for a planar quad, smaller is more warped (≤ 0 for a concave quad). Quads only.
  Warpage,
  /// Nastran/OptiStruct CQUAD4 warp angle: the quad is split into two triangles along each
  /// diagonal; the warp is the largest angle between the two triangle normals over both splits.
  /// 0° for a planar convex quad; a planar concave quad gives 180° on one split. Quads only.
  WarpAngleDeg,
  /// Verdict scaled Jacobian (vtkMeshQuality): quad min_i α_i/(|L_i||L_{i−1}|) (= min sin θ_i for
  /// a planar quad), tri (2/√3) min over corners of α/(|L_a||L_b|) (= (2/√3) sin θmin). 1 for the
  /// square/equilateral, ≤ 0 for inverted corners. Tri and quad.
  ScaledJacobian,
  /// Verdict minimum corner angle [deg] (vtkMeshQuality). 90° square, 60° equilateral. Tri and
  /// quad.
  MinAngleDeg,
  /// Verdict maximum corner angle [deg] (vtkMeshQuality; > 180° for a concave quad). Tri and quad.
  MaxAngleDeg,
  /// Nastran/OptiStruct skew angle [deg]. Quad: 90° − the (acute) angle between the two lines
  /// joining opposite mid-sides. Triangle (OptiStruct/HyperMesh CTRIA3): at each vertex the angle
  /// between the line to the opposite mid-side and the line joining the two adjacent mid-sides;
  /// skew = 90° − the minimum over the vertices. 0° square/equilateral. Tri and quad.
  SkewAngleDeg,
  /// Nastran-style taper ratio (HyperMesh "Nastran" element checks): the four corner triangles
  /// (P_{i−1}, P_i, P_{i+1}) have areas A_i; taper = max_i A_i / (A/2), A = ΣA_i / 2 the quad area.
  /// 1 for a parallelogram, up to 2. Quads only.
  TaperRatioNastran,
};

inline constexpr int kNumShellMetrics = 14;
/// The first kNumPrimaryMetrics metrics form the `metrics` object of quality.json; the
/// others (Nastran skew angle and taper) are reported as `additional_metrics`.
inline constexpr int kNumPrimaryMetrics = 12;

/// Static description of a metric.
struct ShellMetricInfo {
  ShellMetric metric;
  const char* key;       ///< quality.json key, e.g. "equiangular_skewness"
  const char* title;     ///< human-readable name for the text report
  const char* source;    ///< where the definition comes from
  bool higher_is_worse;  ///< true: large values are bad (skewness); false: small values (OQ)
  bool applies_to_triangles;
  bool applies_to_quads;
};

/// Registry entry for `metric`.
const ShellMetricInfo& shell_metric_info(ShellMetric metric);
/// All metrics in enum order.
const std::array<ShellMetric, kNumShellMetrics>& all_shell_metrics();
/// True if `metric` is defined for a shell with `n_corners` corners (3 or 4).
bool metric_applies(ShellMetric metric, int n_corners);

/// Corner coordinates of one shell element (n_corners = 3 or 4) [m].
struct ShellGeometry {
  int n_corners = 0;
  std::array<Vec3, 4> corners{};
};

/// One value per ShellMetric (NaN where not applicable or undefined).
using ShellMetricValues = std::array<double, kNumShellMetrics>;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Vector area of the element: tri (P1−P0)×(P2−P0)/2, quad (P2−P0)×(P3−P1)/2 [m²]. Its norm is the
/// area of a planar element (signed sum of the two triangles for a concave quad).
Vec3 shell_area_vector(const ShellGeometry& shell);
/// Interior corner angles [deg], signed against the element normal so that a re-entrant quad
/// corner is reported as 360° − θ. Only the first n_corners entries are used.
std::array<double, 4> interior_angles_deg(const ShellGeometry& shell);

/// See ShellMetric::EquiangularSkewness.
double equiangular_skewness(const ShellGeometry& shell);
/// See ShellMetric::OrthogonalQuality.
double orthogonal_quality(const ShellGeometry& shell);
/// See ShellMetric::EquilateralAreaSkewness (NaN for quads).
double equilateral_area_skewness(const ShellGeometry& shell);
/// See ShellMetric::WarpAngleDeg (NaN for triangles).
double warp_angle_deg(const ShellGeometry& shell);
/// See ShellMetric::SkewAngleDeg.
double skew_angle_deg(const ShellGeometry& shell);
/// See ShellMetric::TaperRatioNastran (NaN for triangles).
double taper_ratio_nastran(const ShellGeometry& shell);

class VerdictEvaluator;

/// Every metric of one non-degenerate shell element. The Verdict metrics come from `verdict`
/// (VTK); the others from the functions above. Callers should screen degenerate elements first
/// (mesh_checks.hpp: shell_degeneracy); VTK returns meaningless values for them.
ShellMetricValues evaluate_shell_metrics(const ShellGeometry& shell, VerdictEvaluator& verdict);

/// The values ANSYS assigns to a degenerate element: equiangular skewness 1, equilateral-area
/// skewness 1 (triangles), orthogonal quality 0; every other metric NaN (undefined).
ShellMetricValues degenerate_shell_metrics(int n_corners);

}  // namespace carbody::quality
