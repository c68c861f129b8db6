#pragma once
/// Writers of the mesh-quality report: `quality.json` (machine-readable) and the
/// text report (per-band counts and percentages in the form of the seed paper's Fig. 3).
///
/// quality.json layout (NaN is written as null):
///   { "format": "carbody-quality", "version": 1, "status": "pass|warn|fail",
///     "mesh": { n_nodes, n_cells, n_points, n_beams, n_triangles, n_quads, triangle_fraction },
///     "thresholds": { ..., "metrics": { <key>: { "triangle": {warn, fail}, "quad": {warn, fail} }
///     } }, "metrics": { <12 issue-4 keys>: <metric> }, "additional_metrics": { "skew_angle_deg":
///     <metric>, "taper_ratio_nastran": <metric> }, "checks": { "summary": [...],
///     "degenerate_elements": [...], "coincident_nodes": [...],
///                 "unused_nodes": [...], "duplicate_elements": [...], "inconsistent_normals":
///                 {...}, "short_beams": [...], "beams_parallel_to_orientation": {...} },
///     "worst_elements": [ { id, type, group, degeneracy, failed, warned, values: {<key>: v} } ] }
///   <metric> = { title, source, applies_to, higher_is_worse, n_elements, n_evaluated,
///                min, max, mean, status, n_pass, n_warn, n_fail,
///                bands: { "thresholds": [{label, range, count, percent}],
///                         "ansys_official"?: [{label, lower, upper, range, count, percent}],
///                         "spectrum_seed_paper"?: [...] },
///                failing: [element ids] }
#include <carbody/quality/quality_report.hpp>
#include <ostream>
#include <string>

namespace carbody::quality {

/// Writes `report` as JSON to `path` (through `path`.tmp and a rename, so a reader never sees a
/// half-written file). Throws InputError if the file cannot be written.
void write_quality_json(const QualityReport& report, const std::string& path);

/// The JSON text written by write_quality_json (`indent` < 0: compact).
std::string quality_json_string(const QualityReport& report, int indent = 2);

/// Text report: overall status, per-band counts and percentages for skewness and orthogonal
/// quality (ANSYS official and spectrum bands), min/mean/max and pass/warn/fail shares of every
/// metric, the mesh checks and the worst elements. Lists longer than `max_list` are cut (the JSON
/// has them in full).
void print_quality_report(const QualityReport& report, std::ostream& out,
                          std::size_t max_list = 20);

}  // namespace carbody::quality
