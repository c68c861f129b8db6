#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/quality/quality_output.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace carbody::quality {

namespace {

using nlohmann::json;

std::string upper(const char* text) {
  std::string result(text);
  for (char& c : result) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return result;
}

json limits_json(const MetricLimits& limits) {
  return {{"warn", limits.warn}, {"fail", limits.fail}};
}

json band_table_json(const BandTable& table) {
  json bands = json::array();
  const bool with_limits = table.key != "thresholds";
  for (const BandCount& band : table.bands) {
    json entry = {{"label", band.label}};
    if (with_limits) {
      entry["lower"] = band.lower;
      entry["upper"] = band.upper;
    }
    entry["range"] = band.range;
    entry["count"] = band.count;
    entry["percent"] = band.percent;
    bands.push_back(std::move(entry));
  }
  return bands;
}

json metric_json(const MetricSummary& summary) {
  const ShellMetricInfo& info = shell_metric_info(summary.metric);
  json applies = json::array();
  if (info.applies_to_triangles) applies.push_back("triangle");
  if (info.applies_to_quads) applies.push_back("quad");
  json bands = json::object();
  for (const BandTable& table : summary.bands) bands[table.key] = band_table_json(table);
  json entry = {{"title", info.title},
                {"source", info.source},
                {"applies_to", applies},
                {"higher_is_worse", info.higher_is_worse},
                {"n_elements", summary.n_elements},
                {"n_evaluated", summary.n_evaluated},
                {"min", summary.min},
                {"max", summary.max},
                {"mean", summary.mean},
                {"status", status_name(summary.status)},
                {"n_pass", summary.n_pass},
                {"n_warn", summary.n_warn},
                {"n_fail", summary.n_fail},
                {"bands", bands},
                {"failing", summary.failing_ids}};
  if (summary.metric == ShellMetric::OrthogonalQuality) {
    entry["note"] = "the ANSYS Meshing User's Guide defines no official orthogonal-quality bands";
  }
  return entry;
}

json build_json(const QualityReport& report) {
  json root;
  root["format"] = "carbody-quality";
  root["version"] = 1;
  root["status"] = status_name(report.status);
  root["mesh"] = {{"n_nodes", report.n_nodes},
                  {"n_cells", report.n_cells},
                  {"n_points", report.n_points},
                  {"n_beams", report.n_beams},
                  {"n_triangles", report.n_triangles},
                  {"n_quads", report.n_quads},
                  {"triangle_fraction", report.triangle_fraction}};

  const QualityThresholds& thresholds = report.thresholds;
  json metric_limits = json::object();
  for (const ShellMetric metric : all_shell_metrics()) {
    metric_limits[shell_metric_info(metric).key] = {
        {"triangle", limits_json(thresholds[metric].triangle)},
        {"quad", limits_json(thresholds[metric].quad)}};
  }
  root["thresholds"] = {{"coincident_node_tolerance_m", thresholds.coincident_node_tolerance},
                        {"zero_area_tolerance", thresholds.zero_area_tolerance},
                        {"min_beam_length_m", thresholds.min_beam_length},
                        {"triangle_fraction_warn", thresholds.triangle_fraction_warn},
                        {"triangle_fraction_fail", thresholds.triangle_fraction_fail},
                        {"metrics", metric_limits}};

  json metrics = json::object();
  json additional = json::object();
  for (const ShellMetric metric : all_shell_metrics()) {
    json& target = static_cast<int>(metric) < kNumPrimaryMetrics ? metrics : additional;
    target[shell_metric_info(metric).key] = metric_json(report.summary(metric));
  }
  root["metrics"] = std::move(metrics);
  root["additional_metrics"] = std::move(additional);

  json checks;
  json summary = json::array();
  for (const MeshCheckSummary& check : mesh_check_summaries(report)) {
    summary.push_back({{"key", check.key},
                       {"title", check.title},
                       {"count", check.count},
                       {"status", status_name(check.status)}});
  }
  checks["summary"] = std::move(summary);
  json degenerate = json::array();
  for (const DegenerateElement& element : report.degenerate_elements) {
    degenerate.push_back({{"id", element.id},
                          {"type", cell_type_name(element.type)},
                          {"reason", degeneracy_name(element.reason)},
                          {"group", element.group}});
  }
  checks["degenerate_elements"] = std::move(degenerate);
  json coincident = json::array();
  for (const CoincidentNodePair& pair : report.coincident_nodes) {
    coincident.push_back(
        {{"node_a", pair.id_a}, {"node_b", pair.id_b}, {"distance_m", pair.distance}});
  }
  checks["coincident_nodes"] = std::move(coincident);
  checks["unused_nodes"] = report.unused_node_ids;
  json duplicates = json::array();
  for (const DuplicateElement& duplicate : report.duplicate_elements) {
    duplicates.push_back({{"id", duplicate.id}, {"duplicate_of", duplicate.original_id}});
  }
  checks["duplicate_elements"] = std::move(duplicates);
  json conflicts = json::array();
  for (const NormalConflict& conflict : report.normals.conflicts) {
    conflicts.push_back({{"element_a", conflict.id_a},
                         {"element_b", conflict.id_b},
                         {"edge", {conflict.node_id_a, conflict.node_id_b}}});
  }
  checks["inconsistent_normals"] = {{"n_shared_edges", report.normals.n_shared_edges},
                                    {"n_nonmanifold_edges", report.normals.n_nonmanifold_edges},
                                    {"pairs", std::move(conflicts)}};
  json short_beams = json::array();
  for (const ShortBeam& beam : report.short_beams) {
    short_beams.push_back({{"id", beam.id}, {"length_m", beam.length}});
  }
  checks["short_beams"] = std::move(short_beams);
  json orientation = json::array();
  for (const BeamOrientationIssue& issue : report.beam_orientation_issues) {
    orientation.push_back({{"id", issue.id}, {"angle_deg", issue.angle_deg}});
  }
  checks["beams_parallel_to_orientation"] = {{"checked", report.beam_orientation_checked},
                                             {"elements", std::move(orientation)}};
  root["checks"] = std::move(checks);

  json worst = json::array();
  for (const WorstElement& element : report.worst_elements) {
    json values = json::object();
    json failed = json::array();
    json warned = json::array();
    for (const ShellMetric metric : all_shell_metrics()) {
      values[shell_metric_info(metric).key] = element.values[static_cast<int>(metric)];
    }
    for (const ShellMetric metric : element.failed) failed.push_back(shell_metric_info(metric).key);
    for (const ShellMetric metric : element.warned) warned.push_back(shell_metric_info(metric).key);
    worst.push_back({{"id", element.id},
                     {"type", cell_type_name(element.type)},
                     {"group", element.group},
                     {"degeneracy", degeneracy_name(element.degeneracy)},
                     {"failed", std::move(failed)},
                     {"warned", std::move(warned)},
                     {"values", std::move(values)}});
  }
  root["worst_elements"] = std::move(worst);
  return root;
}

/// Fixed-width number, "-" for NaN.
std::string cell_text(double value, int width, int precision) {
  std::ostringstream out;
  out << std::setw(width);
  if (std::isnan(value)) {
    out << "-";
  } else {
    out << std::fixed << std::setprecision(precision) << value;
  }
  return out.str();
}

std::string percent_text(double percent) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << std::setw(7) << percent << " %";
  return out.str();
}

void print_band_table(const BandTable& table, std::ostream& out) {
  out << "  " << table.title << "\n";
  for (const BandCount& band : table.bands) {
    out << "    " << std::left << std::setw(14) << band.label << std::setw(38) << band.range
        << std::right << std::setw(10) << band.count << percent_text(band.percent) << "\n";
  }
}

void print_metric_block(const MetricSummary& summary, std::ostream& out) {
  const ShellMetricInfo& info = shell_metric_info(summary.metric);
  out << info.title << "  [" << info.key << "; " << info.source << "]\n";
  out << "  " << summary.n_elements << " elements";
  if (summary.n_evaluated != summary.n_elements) {
    out << " (" << summary.n_elements - summary.n_evaluated << " undefined: degenerate)";
  }
  out << ": min " << cell_text(summary.min, 0, 4) << "  mean " << cell_text(summary.mean, 0, 4)
      << "  max " << cell_text(summary.max, 0, 4) << "  status "
      << upper(status_name(summary.status)) << "\n";
  if (summary.n_elements == 0) {
    out << "  (no applicable elements)\n\n";
    return;
  }
  for (std::size_t t = 1; t < summary.bands.size(); ++t) print_band_table(summary.bands[t], out);
  if (summary.metric == ShellMetric::OrthogonalQuality) {
    out << "  (the ANSYS Meshing User's Guide defines no official orthogonal-quality bands)\n";
  }
  if (!summary.bands.empty()) print_band_table(summary.bands.front(), out);
  out << "\n";
}

template <typename Items, typename Print>
void print_list(const char* title, const Items& items, std::size_t max_list, std::ostream& out,
                Print print) {
  if (items.empty()) return;
  out << "  " << title << ":\n";
  std::size_t shown = 0;
  for (const auto& item : items) {
    if (shown == max_list) break;
    out << "    ";
    print(item);
    out << "\n";
    ++shown;
  }
  if (items.size() > shown) {
    out << "    ... and " << items.size() - shown << " more (quality.json lists all)\n";
  }
}

}  // namespace

std::string quality_json_string(const QualityReport& report, int indent) {
  // Invalid UTF-8 (a group name from a Latin-1 file) becomes U+FFFD instead of an exception.
  return build_json(report).dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void write_quality_json(const QualityReport& report, const std::string& path) {
  const std::string text = quality_json_string(report, 2);
  write_file_atomically(path, [&](std::ostream& out) { out << text << "\n"; });
}

void print_quality_report(const QualityReport& report, std::ostream& stream, std::size_t max_list) {
  std::ostringstream out;  // formatting flags stay local
  const std::size_t n_shells = report.n_triangles + report.n_quads;
  out << "carbody mesh quality report\n"
      << "===========================\n"
      << "mesh: " << report.n_nodes << " nodes, " << report.n_cells << " cells: " << report.n_quads
      << " quads, " << report.n_triangles << " triangles (" << std::fixed << std::setprecision(1)
      << 100.0 * report.triangle_fraction << " % of " << n_shells << " shells), " << report.n_beams
      << " beams, " << report.n_points << " points\n"
      << "overall status: " << upper(status_name(report.status)) << "\n\n";
  out.unsetf(std::ios::floatfield);

  // Band reports in the seed paper's form, headline metrics first.
  for (const ShellMetric metric : {ShellMetric::EquiangularSkewness, ShellMetric::OrthogonalQuality,
                                   ShellMetric::EquilateralAreaSkewness}) {
    print_metric_block(report.summary(metric), out);
  }

  out << "All metrics (min/mean/max over evaluated elements; % of applicable elements)\n";
  out << "  " << std::left << std::setw(28) << "metric" << std::right << std::setw(9) << "elements"
      << std::setw(11) << "min" << std::setw(11) << "mean" << std::setw(11) << "max" << std::setw(9)
      << "% warn" << std::setw(9) << "% fail"
      << "  status\n";
  for (const ShellMetric metric : all_shell_metrics()) {
    const MetricSummary& summary = report.summary(metric);
    const auto share = [&](std::size_t count) {
      return summary.n_elements > 0
                 ? 100.0 * static_cast<double>(count) / static_cast<double>(summary.n_elements)
                 : 0.0;
    };
    out << "  " << std::left << std::setw(28) << shell_metric_info(metric).key << std::right
        << std::setw(9) << summary.n_elements << cell_text(summary.min, 11, 4)
        << cell_text(summary.mean, 11, 4) << cell_text(summary.max, 11, 4)
        << cell_text(share(summary.n_warn), 9, 2) << cell_text(share(summary.n_fail), 9, 2) << "  "
        << upper(status_name(summary.status)) << "\n";
  }
  out << "\n";

  out << "Mesh checks\n";
  for (const MeshCheckSummary& check : mesh_check_summaries(report)) {
    out << "  " << std::left << std::setw(58) << check.title << std::right << std::setw(9)
        << check.count << "  " << upper(status_name(check.status));
    if (std::string(check.key) == "triangle_fraction") {
      out << "  (" << std::fixed << std::setprecision(1) << 100.0 * report.triangle_fraction
          << " %; warn > " << 100.0 * report.thresholds.triangle_fraction_warn << " %, fail > "
          << 100.0 * report.thresholds.triangle_fraction_fail << " %)";
      out.unsetf(std::ios::floatfield);
    }
    out << "\n";
  }
  print_list("degenerate elements (id, type, reason, group)", report.degenerate_elements, max_list,
             out, [&](const DegenerateElement& e) {
               out << e.id << "  " << cell_type_name(e.type) << "  " << degeneracy_name(e.reason)
                   << "  " << e.group;
             });
  print_list("duplicate elements (id = duplicate of id)", report.duplicate_elements, max_list, out,
             [&](const DuplicateElement& d) { out << d.id << " = " << d.original_id; });
  print_list(
      "coincident nodes (node, node, distance [m])", report.coincident_nodes, max_list, out,
      [&](const CoincidentNodePair& p) { out << p.id_a << "  " << p.id_b << "  " << p.distance; });
  print_list("unused nodes", report.unused_node_ids, max_list, out, [&](long id) { out << id; });
  print_list("shells with opposite normals (element, element, shared edge)",
             report.normals.conflicts, max_list, out, [&](const NormalConflict& c) {
               out << c.id_a << "  " << c.id_b << "  edge " << c.node_id_a << "-" << c.node_id_b;
             });
  if (report.normals.n_nonmanifold_edges > 0) {
    out << "  (" << report.normals.n_nonmanifold_edges
        << " edges shared by 3+ shells, e.g. T-joints, are not orientation-checked)\n";
  }
  print_list("near-zero-length beams (id, length [m])", report.short_beams, max_list, out,
             [&](const ShortBeam& b) { out << b.id << "  " << b.length; });
  print_list("beams parallel to the orientation vector (id, angle [deg])",
             report.beam_orientation_issues, max_list, out,
             [&](const BeamOrientationIssue& b) { out << b.id << "  " << b.angle_deg; });
  out << "\n";

  if (!report.worst_elements.empty()) {
    out << "Worst " << report.worst_elements.size()
        << " shell elements (degenerate first, then most failed/warned metrics, then skewness)\n";
    out << "  " << std::setw(10) << "id"
        << "  " << std::left << std::setw(9) << "type" << std::setw(18) << "group" << std::right
        << std::setw(7) << "skew" << std::setw(7) << "OQ" << std::setw(8) << "AR" << std::setw(7)
        << "SJ" << std::setw(7) << "warp" << std::setw(7) << "min" << std::setw(7) << "max"
        << "  failed; warned metrics\n";
    for (const WorstElement& element : report.worst_elements) {
      const auto value = [&](ShellMetric metric) {
        return element.values[static_cast<int>(metric)];
      };
      out << "  " << std::setw(10) << element.id << "  " << std::left << std::setw(9)
          << cell_type_name(element.type) << std::setw(18)
          << (element.group.empty() ? "-" : element.group) << std::right
          << cell_text(value(ShellMetric::EquiangularSkewness), 7, 3)
          << cell_text(value(ShellMetric::OrthogonalQuality), 7, 3)
          << cell_text(value(ShellMetric::AspectRatio), 8, 2)
          << cell_text(value(ShellMetric::ScaledJacobian), 7, 3)
          << cell_text(value(ShellMetric::WarpAngleDeg), 7, 1)
          << cell_text(value(ShellMetric::MinAngleDeg), 7, 1)
          << cell_text(value(ShellMetric::MaxAngleDeg), 7, 1) << "  ";
      const auto print_metrics = [&](const char* label, const std::vector<ShellMetric>& metrics) {
        if (metrics.empty()) return;
        out << label;
        for (std::size_t m = 0; m < metrics.size(); ++m) {
          out << (m == 0 ? "" : ",") << shell_metric_info(metrics[m]).key;
        }
        out << " ";
      };
      if (element.degeneracy != Degeneracy::None) {
        out << "DEGENERATE (" << degeneracy_name(element.degeneracy) << ")";
      } else {
        print_metrics("fail: ", element.failed);
        print_metrics("warn: ", element.warned);
      }
      out << "\n";
    }
  }
  stream << out.str();
}

}  // namespace carbody::quality
