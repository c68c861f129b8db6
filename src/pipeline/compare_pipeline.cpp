#include <algorithm>
#include <carbody/assembly/assembler.hpp>
#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/file_system.hpp>
#include <carbody/core/json_file.hpp>
#include <carbody/io/test_modes_csv.hpp>
#include <carbody/io/uff.hpp>
#include <carbody/pipeline/compare_pipeline.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

namespace carbody {

namespace fs = std::filesystem;

namespace {

/// Keeps the modes `keep` (indices) of a shape set.
void select_modes(ModeShapeSet& shapes, const std::vector<int>& keep) {
  Eigen::MatrixXd values(shapes.n_channels(), static_cast<Eigen::Index>(keep.size()));
  std::vector<double> frequency, damping;
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < keep.size(); ++k) {
    values.col(static_cast<Eigen::Index>(k)) = shapes.values.col(keep[k]);
    frequency.push_back(shapes.frequency_hz[keep[k]]);
    damping.push_back(shapes.damping_ratio[keep[k]]);
    labels.push_back(shapes.labels[keep[k]]);
  }
  shapes.values = std::move(values);
  shapes.frequency_hz = std::move(frequency);
  shapes.damping_ratio = std::move(damping);
  shapes.labels = std::move(labels);
}

/// The model file named in a summary.json: as written, else relative to the result folder.
std::string locate_model(const std::string& model_file, const std::string& folder) {
  if (model_file.empty() || path_exists(model_file)) return model_file;
  const fs::path beside = fs::path(folder) / model_file;
  return path_exists(beside.string()) ? beside.string() : "";
}

bool same_mesh(const ModeShapeSet& a, const ModeShapeSet& b) {
  if (a.n_points() != b.n_points()) return false;
  for (int p = 0; p < a.n_points(); ++p) {
    if (a.point_ids[p] != b.point_ids[p]) return false;
    if ((a.point_coordinates[p] - b.point_coordinates[p]).norm() > 1e-6) return false;
  }
  return true;
}

bool has_rotations_everywhere(const ModeShapeSet& shapes) {
  std::vector<int> count(shapes.n_points(), 0);
  for (int c = 0; c < shapes.n_channels(); ++c) count[shapes.channel_point[c]] += 1;
  return std::all_of(count.begin(), count.end(), [](int n) { return n == 6; });
}

struct SharedMass {
  Model model;
  std::shared_ptr<DofMap> dofs;
  SparseMatrix M;
};

/// The shared mass matrix of two result folders, or the reason why there is none.
std::optional<SharedMass> shared_mass(const CompareInput& a, const CompareInput& b,
                                      std::string& reason) {
  if (a.model_file.empty() || b.model_file.empty()) {
    reason = "an input is not a result folder with a summary.json model_file";
    return std::nullopt;
  }
  if (!same_mesh(a.shapes, b.shapes)) {
    reason = "the inputs have different nodes";
    return std::nullopt;
  }
  if (!has_rotations_everywhere(a.shapes) || !has_rotations_everywhere(b.shapes)) {
    reason = "the shapes lack rotations";
    return std::nullopt;
  }
  const std::string path_a = locate_model(a.model_file, a.path);
  const std::string path_b = locate_model(b.model_file, b.path);
  if (path_a.empty() || path_b.empty()) {
    reason = "model file '" + (path_a.empty() ? a.model_file : b.model_file) + "' not found";
    return std::nullopt;
  }
  SharedMass shared;
  shared.model = read_model(path_a, a.units);
  const Model model_b = read_model(path_b, b.units);
  for (const Model* model : std::initializer_list<const Model*>{&shared.model, &model_b}) {
    if (model->mesh.n_nodes() != a.shapes.n_points()) {
      reason = "the model file " + model->source + " no longer matches the result's nodes";
      return std::nullopt;
    }
  }
  shared.dofs = std::make_shared<DofMap>(shared.model, active_dofs(shared.model));
  const DofMap dofs_b(model_b, active_dofs(model_b));
  const AssembledSystem system_a = assemble(shared.model, *shared.dofs, shared.model.analysis.mass);
  const AssembledSystem system_b = assemble(model_b, dofs_b, model_b.analysis.mass);
  const double mass_a = system_a.rigid_body_mass(0, 0), mass_b = system_b.rigid_body_mass(0, 0);
  if (std::abs(mass_a - a.total_mass) > 1e-9 * mass_a ||
      std::abs(mass_b - b.total_mass) > 1e-9 * mass_b) {
    reason = "a model file's mass differs from its summary.json total_mass (changed since solve)";
    return std::nullopt;
  }
  if (system_a.M.rows() != system_b.M.rows() || system_a.M.nonZeros() != system_b.M.nonZeros() ||
      (system_a.M - system_b.M).norm() > 1e-12 * system_a.M.norm()) {
    reason = "the two models have different mass matrices";
    return std::nullopt;
  }
  shared.M = system_a.M;
  return shared;
}

std::string csv_text(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

CompareInput read_compare_input(const std::string& path, bool keep_rigid) {
  CompareInput input;
  input.path = path;
  std::string uff_path = path;
  std::error_code error;
  if (fs::is_directory(path, error)) {
    uff_path = (fs::path(path) / "modes.unv").string();
    CARBODY_REQUIRE(path_exists(uff_path),
                    path << ": no modes.unv in the result folder (written by `carbody solve`)");
    const fs::path summary = fs::path(path) / "summary.json";
    if (path_exists(summary.string())) {
      const nlohmann::json j = read_json_file(summary.string(), "result summary");
      input.model_file = j.value("model_file", "");
      input.total_mass = j.value("total_mass", 0.0);
      if (j.contains("units")) input.units = j["units"].value("input", "SI");
    }
  } else {
    CARBODY_REQUIRE(path_exists(path), path << ": no such result folder or file");
  }
  std::string extension = fs::path(uff_path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  input.shapes = extension == ".csv" ? read_test_modes_csv(uff_path) : read_uff(uff_path);
  const std::vector<double>& f = input.shapes.frequency_hz;
  const double f_max = f.empty() ? 0.0 : *std::max_element(f.begin(), f.end());
  std::vector<int> keep;
  for (int m = 0; m < input.shapes.n_modes(); ++m) {
    if (keep_rigid || f[m] >= 1e-3 * f_max) keep.push_back(m);
  }
  select_modes(input.shapes, keep);
  for (int m : keep) input.mode_numbers.push_back(m + 1);
  CARBODY_REQUIRE(input.shapes.n_modes() > 0, path << ": no modes to compare");
  return input;
}

CompareResult compare_modes(const CompareInput& a, const CompareInput& b,
                            const CompareOptions& options) {
  CompareResult result;
  std::optional<SharedMass> shared;
  if (options.node_set.empty())
    shared = shared_mass(a, b, result.weighting_reason);
  else
    result.weighting_reason = "matched on the node set '" + options.node_set + "'";
  if (shared) {
    const Eigen::MatrixXd x_a = reduced_mode_shapes(a.shapes, shared->model.mesh, *shared->dofs);
    const Eigen::MatrixXd x_b = reduced_mode_shapes(b.shapes, shared->model.mesh, *shared->dofs);
    result.mac = mac_matrix(x_a, x_b, shared->M);
    result.weighting = "mass";
    result.weighting_reason = "same mesh and mass matrix (" + shared->model.source + ")";
    result.n_dofs = static_cast<int>(x_a.rows());
    result.n_points_matched = a.shapes.n_points();
  } else {
    result.weighting = "plain";
    // The complete side F is sampled along the channels of the other side S.
    const std::vector<std::array<int, 3>> a_axes = a.shapes.translation_channels();
    const bool a_complete = std::all_of(
        a_axes.begin(), a_axes.end(),
        [](const std::array<int, 3>& c) { return c[0] >= 0 && c[1] >= 0 && c[2] >= 0; });
    const bool b_is_sensors =
        a_complete && (b.shapes.n_points() <= a.shapes.n_points() || !options.node_set.empty());
    const CompareInput& full = b_is_sensors ? a : b;
    const CompareInput& sensors = b_is_sensors ? b : a;
    std::vector<int> allowed;
    if (!options.node_set.empty()) {
      CARBODY_REQUIRE(!a.model_file.empty(),
                      "--node-set needs A to be a result folder (its model defines the groups)");
      const std::string model_path = locate_model(a.model_file, a.path);
      CARBODY_REQUIRE(!model_path.empty(), a.path << ": model file '" << a.model_file
                                                  << "' not found (needed for --node-set)");
      const Model model = read_model(model_path, a.units);
      const PhysicalGroup* group = model.mesh.find_group(options.node_set);
      CARBODY_REQUIRE(group, model_path << ": no group '" << options.node_set << "'");
      std::vector<char> in_set(model.mesh.n_nodes(), 0);
      for (int node : group->nodes) in_set[node] = 1;
      for (int p = 0; p < a.shapes.n_points(); ++p) {
        const int node = model.mesh.find_node(a.shapes.point_ids[p]);
        if (node >= 0 && in_set[node]) allowed.push_back(p);
      }
      CARBODY_REQUIRE(!allowed.empty(), options.node_set << ": none of its nodes is in " << a.path);
      CARBODY_REQUIRE(b_is_sensors, "--node-set: A must have the three translations at its nodes");
    }
    const ChannelMatch match =
        match_channels(sensors.shapes, full.shapes, options.tolerance, allowed);
    CARBODY_REQUIRE(!match.s_channels.empty(),
                    "no point of " << sensors.path << " is within " << options.tolerance
                                   << " m of a point of " << full.path
                                   << " (raise --tolerance, or check units and axes)");
    result.mac = b_is_sensors ? mac_matrix(match.f_values, match.s_values)
                              : mac_matrix(match.s_values, match.f_values);
    result.n_dofs = static_cast<int>(match.s_channels.size());
    result.n_points_matched = match.n_points_matched;
    result.n_points_unmatched = match.n_points_unmatched;
    result.max_match_distance = match.max_distance;
    if (result.weighting_reason.empty()) result.weighting_reason = "plain MAC";
  }
  result.pairs =
      pair_modes(result.mac, a.shapes.frequency_hz, b.shapes.frequency_hz, options.pairing);
  return result;
}

void write_compare_outputs(const std::string& out_dir, const CompareInput& a, const CompareInput& b,
                           const CompareResult& result) {
  std::error_code error;
  fs::create_directories(out_dir, error);
  CARBODY_REQUIRE(!error,
                  out_dir << ": cannot create the output directory (" << error.message() << ")");
  const ModeShapeSet& sa = a.shapes;
  const ModeShapeSet& sb = b.shapes;
  write_file_atomically((fs::path(out_dir) / "compare.csv").string(), [&](std::ostream& out) {
    out << "mode_a,mode_b,frequency_a_hz,frequency_b_hz,mac,frequency_change_hz,"
           "frequency_change_percent,label_a,label_b,swapped,veering,cross_mac\n"
        << std::setprecision(10);
    for (const ModePair& p : result.pairs) {
      const double fa = sa.frequency_hz[p.mode_a], fb = sb.frequency_hz[p.mode_b];
      out << a.mode_numbers[p.mode_a] << "," << b.mode_numbers[p.mode_b] << "," << fa << "," << fb
          << "," << p.mac << "," << fb - fa << "," << (fa > 0.0 ? 100.0 * (fb - fa) / fa : NAN)
          << "," << csv_text(sa.labels[p.mode_a]) << "," << csv_text(sb.labels[p.mode_b]) << ","
          << (p.swapped ? 1 : 0) << "," << (p.veering ? 1 : 0) << "," << p.cross_mac << "\n";
    }
  });
  write_file_atomically((fs::path(out_dir) / "mac.csv").string(), [&](std::ostream& out) {
    out << "mode_a";
    for (int j = 0; j < sb.n_modes(); ++j) out << ",b" << b.mode_numbers[j];
    out << "\n" << std::setprecision(8);
    for (int i = 0; i < sa.n_modes(); ++i) {
      out << a.mode_numbers[i];
      for (int j = 0; j < sb.n_modes(); ++j) out << "," << result.mac(i, j);
      out << "\n";
    }
  });
  using nlohmann::json;
  json j;
  auto side = [](const CompareInput& input) {
    json modes = json::array();
    for (int m = 0; m < input.shapes.n_modes(); ++m) {
      modes.push_back({{"mode", input.mode_numbers[m]},
                       {"frequency_hz", input.shapes.frequency_hz[m]},
                       {"label", input.shapes.labels[m]}});
    }
    return json{{"path", input.path},
                {"model_file", input.model_file},
                {"n_points", input.shapes.n_points()},
                {"modes", modes}};
  };
  j["a"] = side(a);
  j["b"] = side(b);
  j["mac_weighting"] = result.weighting;
  j["weighting_reason"] = result.weighting_reason;
  j["n_compared_dofs"] = result.n_dofs;
  j["points_matched"] = result.n_points_matched;
  j["points_unmatched"] = result.n_points_unmatched;
  j["max_match_distance_m"] = result.max_match_distance;
  json pairs = json::array();
  std::vector<char> paired_a(sa.n_modes(), 0), paired_b(sb.n_modes(), 0);
  for (const ModePair& p : result.pairs) {
    paired_a[p.mode_a] = paired_b[p.mode_b] = 1;
    const double fa = sa.frequency_hz[p.mode_a], fb = sb.frequency_hz[p.mode_b];
    json entry = {{"mode_a", a.mode_numbers[p.mode_a]},
                  {"mode_b", b.mode_numbers[p.mode_b]},
                  {"frequency_a_hz", fa},
                  {"frequency_b_hz", fb},
                  {"mac", p.mac},
                  {"frequency_change_percent", fa > 0.0 ? 100.0 * (fb - fa) / fa : 0.0},
                  {"label_a", sa.labels[p.mode_a]},
                  {"label_b", sb.labels[p.mode_b]},
                  {"swapped", p.swapped},
                  {"veering", p.veering},
                  {"cross_mac", p.cross_mac}};
    if (p.veering_with_a >= 0) entry["veering_with_mode_a"] = a.mode_numbers[p.veering_with_a];
    if (p.veering_with_b >= 0) entry["veering_with_mode_b"] = b.mode_numbers[p.veering_with_b];
    pairs.push_back(entry);
  }
  j["pairs"] = pairs;
  json unpaired_a = json::array(), unpaired_b = json::array();
  for (int m = 0; m < sa.n_modes(); ++m) {
    if (!paired_a[m]) unpaired_a.push_back(a.mode_numbers[m]);
  }
  for (int m = 0; m < sb.n_modes(); ++m) {
    if (!paired_b[m]) unpaired_b.push_back(b.mode_numbers[m]);
  }
  j["unpaired_a"] = unpaired_a;
  j["unpaired_b"] = unpaired_b;
  write_file_atomically((fs::path(out_dir) / "compare.json").string(),
                        [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

int run_compare(const CompareOptions& options) {
  const CompareInput a = read_compare_input(options.a, options.keep_rigid);
  const CompareInput b = read_compare_input(options.b, options.keep_rigid);
  const CompareResult result = compare_modes(a, b, options);
  if (!options.out_dir.empty()) write_compare_outputs(options.out_dir, a, b, result);
  if (!options.quiet) {
    std::cout << "MAC: " << result.weighting << " (" << result.weighting_reason << "), "
              << result.n_dofs << " DOFs\n"
              << "mode_a  f_a [Hz]  mode_b  f_b [Hz]  change     MAC  flags  label_a | label_b\n";
    for (const ModePair& p : result.pairs) {
      const double fa = a.shapes.frequency_hz[p.mode_a], fb = b.shapes.frequency_hz[p.mode_b];
      std::cout << std::setw(6) << a.mode_numbers[p.mode_a] << std::setw(10) << std::fixed
                << std::setprecision(3) << fa << std::setw(8) << b.mode_numbers[p.mode_b]
                << std::setw(10) << fb << std::setw(7) << std::setprecision(2)
                << (fa > 0.0 ? 100.0 * (fb - fa) / fa : 0.0) << " %" << std::setw(7)
                << std::setprecision(3) << p.mac << "  " << (p.swapped ? 'S' : '-')
                << (p.veering ? 'V' : '-') << "     " << a.shapes.labels[p.mode_a] << " | "
                << b.shapes.labels[p.mode_b] << "\n";
    }
  }
  return 0;
}

}  // namespace carbody
