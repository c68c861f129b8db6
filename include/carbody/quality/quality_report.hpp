#pragma once
/// Mesh-quality report: every shell metric per element, per-metric statistics and band counts,
/// the mesh checks, the worst elements and a pass/warn/fail verdict.
///
/// Counting rules:
///  - A metric's population is the shells it applies to (ShellMetricInfo), degenerate ones
///    included; percentages are of that population.
///  - Degenerate shells get the ANSYS limiting values (equiangular and equilateral-area skewness 1,
///    orthogonal quality 0) and NaN for every other metric; they are never handed to VTK.
///  - min/mean/max use the finite values only; an applicable element whose value is not finite
///    (degenerate or undefined) counts as failing that metric.
///  - Per-element arrays (`element_values`) are indexed like Mesh::cells(), NaN for cells the
///  metric
///    does not apply to (points, beams, the other shell type), ready to be written as VTK cell
///    data.
#include <array>
#include <carbody/mesh/mesh.hpp>
#include <carbody/quality/mesh_checks.hpp>
#include <carbody/quality/quality_thresholds.hpp>
#include <carbody/quality/shell_metrics.hpp>
#include <cstddef>
#include <string>
#include <vector>

namespace carbody::quality {

struct BandCount {
  std::string label;
  double lower = kNaN;  ///< band limits (NaN for the pass/warn/fail table)
  double upper = kNaN;
  std::string range;  ///< human-readable range, e.g. "0.25 – 0.5", "> 0.9 or undefined"
  std::size_t count = 0;
  double percent = 0.0;  ///< of MetricSummary::n_elements
};

struct BandTable {
  std::string key;  ///< "thresholds", "ansys_official", "spectrum_seed_paper"
  std::string title;
  std::vector<BandCount> bands;
};

struct MetricSummary {
  ShellMetric metric = ShellMetric::EquiangularSkewness;
  std::size_t n_elements = 0;   ///< applicable shells, degenerate included
  std::size_t n_evaluated = 0;  ///< of those, with a finite value
  double min = kNaN;
  double mean = kNaN;
  double max = kNaN;
  std::size_t n_pass = 0;
  std::size_t n_warn = 0;
  std::size_t n_fail = 0;
  QualityStatus status = QualityStatus::Pass;
  /// "thresholds" (pass/warn/fail) first, then the ANSYS official and spectrum bands where defined.
  std::vector<BandTable> bands;
  std::vector<long> failing_ids;  ///< external ids, in mesh order
};

struct DegenerateElement {
  int cell = -1;
  long id = 0;
  CellType type = CellType::Quad4;
  Degeneracy reason = Degeneracy::None;
  std::string group;
};

struct WorstElement {
  int cell = -1;
  long id = 0;
  CellType type = CellType::Quad4;
  std::string group;  ///< physical group(s) of the cell, "+"-joined; empty if none
  Degeneracy degeneracy = Degeneracy::None;
  ShellMetricValues values{};
  std::vector<ShellMetric> failed;
  std::vector<ShellMetric> warned;
};

/// One line of the mesh-check summary.
struct MeshCheckSummary {
  const char* key;  ///< quality.json key under "checks"
  const char* title;
  std::size_t count;
  QualityStatus status;
};

struct QualityReport {
  QualityThresholds thresholds;

  std::size_t n_nodes = 0;
  std::size_t n_cells = 0;
  std::size_t n_points = 0;
  std::size_t n_beams = 0;
  std::size_t n_triangles = 0;
  std::size_t n_quads = 0;
  double triangle_fraction = 0.0;  ///< n_triangles / (n_triangles + n_quads), 0 without shells

  std::array<MetricSummary, kNumShellMetrics> metrics{};
  /// element_values[metric][cell]: see the counting rules above.
  std::array<std::vector<double>, kNumShellMetrics> element_values{};
  /// Worst status of each cell over its metrics and checks (points pass).
  std::vector<QualityStatus> element_status;

  std::vector<DegenerateElement> degenerate_elements;
  std::vector<CoincidentNodePair> coincident_nodes;
  std::vector<long> unused_node_ids;
  std::vector<DuplicateElement> duplicate_elements;
  NormalConsistency normals;
  std::vector<ShortBeam> short_beams;
  bool beam_orientation_checked = false;  ///< set by add_beam_orientation_check
  std::vector<BeamOrientationIssue> beam_orientation_issues;

  std::vector<WorstElement> worst_elements;
  QualityStatus status = QualityStatus::Pass;  ///< overall: worst of metrics and checks

  const MetricSummary& summary(ShellMetric metric) const {
    return metrics[static_cast<int>(metric)];
  }
  const std::vector<double>& values(ShellMetric metric) const {
    return element_values[static_cast<int>(metric)];
  }
};

/// Runs every metric and check on `mesh`. `externally_used_nodes` lists node indices referenced
/// outside the mesh cells (point masses, springs, RBE2/RBE3), which are then not "unused".
/// Never throws for bad elements; throws InputError only for invalid thresholds.
QualityReport check_mesh_quality(const Mesh& mesh, const QualityThresholds& thresholds = {},
                                 const std::vector<int>& externally_used_nodes = {});

/// Adds the beam orientation check (find_beams_parallel_to_orientation) for `beam_cells` with
/// orientation vector `orientation` to `report` and updates the statuses; may be called once per
/// beam section / orientation vector.
void add_beam_orientation_check(QualityReport& report, const Mesh& mesh,
                                const std::vector<int>& beam_cells, const Vec3& orientation,
                                double tolerance_deg = 1.0);

/// The mesh-check lines (degenerate, duplicate, coincident, unused, normals, short beams, beam
/// orientation, triangle share) with their counts and statuses.
std::vector<MeshCheckSummary> mesh_check_summaries(const QualityReport& report);

/// Physical group name(s) of every cell, "+"-joined, indexed like Mesh::cells().
std::vector<std::string> cell_group_names(const Mesh& mesh);

}  // namespace carbody::quality
