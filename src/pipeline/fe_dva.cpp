#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/json_file.hpp>
#include <carbody/pipeline/fe_dva.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace carbody::dva {

namespace {

/// The YAML entry name of a model spring: a group expansion appends "[node id]".
std::string entry_name(const std::string& spring_name) {
  const auto bracket = spring_name.rfind('[');
  if (bracket == std::string::npos || spring_name.back() != ']') return spring_name;
  return spring_name.substr(0, bracket);
}

/// Translations (3 per node) of the car-body nodes in a nodal vector (6 per node).
Eigen::VectorXd body_translations(const Eigen::VectorXd& nodal,
                                  const std::vector<int>& body_nodes) {
  Eigen::VectorXd u(3 * static_cast<Eigen::Index>(body_nodes.size()));
  for (std::size_t k = 0; k < body_nodes.size(); ++k) {
    u.segment<3>(3 * static_cast<Eigen::Index>(k)) =
        nodal.segment<3>(6 * static_cast<Eigen::Index>(body_nodes[k]));
  }
  return u;
}

double mac(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double aa = a.squaredNorm(), bb = b.squaredNorm();
  if (aa <= 0.0 || bb <= 0.0) return 0.0;
  const double ab = a.dot(b);
  return ab * ab / (aa * bb);
}

SolveOutcome solve_or_fail(const Model& model, const std::string& what, bool verbose) {
  SolveOutcome outcome = solve_model(model, verbose);
  CARBODY_REQUIRE(outcome.ok() || outcome.status == SolveStatus::RigidModeMismatch,
                  model.source << ": DVA (FE): the " << what << " solve failed: "
                               << to_string(outcome.status) << ": " << outcome.message);
  return outcome;
}

FeConfiguration configuration(const std::string& name, SolveOutcome outcome,
                              const Eigen::VectorXd& target, const std::vector<int>& body_nodes) {
  FeConfiguration config{name, std::move(outcome), {}};
  const ModalResult& modal = config.outcome.modal;
  for (int j = 0; j < modal.n_modes(); ++j) {
    const Eigen::VectorXd nodal = config.outcome.nodal_modes.col(j);
    config.mac.push_back(mac(body_translations(nodal, body_nodes), target));
  }
  return config;
}

Vec3 parse_axis(const std::string& direction) {
  if (direction == "x") return Vec3::UnitX();
  if (direction == "y") return Vec3::UnitY();
  CARBODY_REQUIRE(direction == "z", "--direction must be x, y or z, got '" << direction << "'");
  return Vec3::UnitZ();
}

void print_report(const FeDvaReport& report, std::ostream& out) {
  out << "carbody dva: " << report.model_file << " (FE route)\n";
  out << "  bare body: " << format_number("%.0f", report.bare_mass) << " kg without the "
      << report.items.size() << " elastically mounted items; target mode " << report.target_mode + 1
      << " (" << report.target_label << ") " << format_number("%.3f", report.target_frequency_hz)
      << " Hz\n";
  if (!report.rigid_items.empty()) {
    std::string list;
    for (const auto& name : report.rigid_items) list += (list.empty() ? "" : ", ") + name;
    out << "  rigidly attached point masses (part of the body, not tuned): " << list << "\n";
  }
  out << "\n  optimum mounts (each item alone against the bare target mode; Eq. 47 and Den "
         "Hartog):\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-10s %9s %7s %7s %10s %8s %9s %6s %10s %10s %8s %8s\n",
                "item", "mass[kg]", "x[m]", "m/M", "phi[1/rkg]", "mu", "f_opt[Hz]", "z_opt",
                "k_opt[N/m]", "c_opt[Ns/m]", "low[Hz]", "high[Hz]");
  out << line;
  for (std::size_t k = 0; k < report.items.size(); ++k) {
    const AbsorberDesign& d = report.designs[k].design;
    std::snprintf(line, sizeof line,
                  "  %-10s %9.1f %7.3f %7.4f %10.3e %8.5f %9.4f %6.4f %10.4e %10.4e %8.3f %8.3f\n",
                  d.name.c_str(), d.mass, report.items[k].position.x() - report.body_origin_x,
                  d.mass / report.bare_mass, d.shape_value, d.effective_ratio, d.frequency_hz,
                  d.damping_ratio, d.stiffness, d.damping, report.branches[k].first,
                  report.branches[k].second);
    out << line;
  }
  out << "  (x from the car-body end; low/high: one-mode model, that item alone on its optimum "
         "mount)\n";
  out << "\n  modes [Hz] of the bare body, the model as given and with the tuned mounts (MAC vs "
         "the target mode):\n";
  std::size_t n_rows = 0;
  for (const auto& config : report.configurations)
    n_rows = std::max<std::size_t>(n_rows, config.outcome.modal.n_modes());
  out << "  mode";
  for (const auto& config : report.configurations) {
    std::snprintf(line, sizeof line, " | %-8s %-24s %5s", config.name.c_str(), "label", "MAC");
    out << line;
  }
  out << "\n";
  for (std::size_t row = 0; row < n_rows; ++row) {
    std::snprintf(line, sizeof line, "  %4zu", row + 1);
    out << line;
    for (const auto& config : report.configurations) {
      if (row < static_cast<std::size_t>(config.outcome.modal.n_modes())) {
        const std::string label =
            row < config.outcome.labels.size() ? config.outcome.labels[row].label : "";
        std::snprintf(line, sizeof line, " | %8.3f %-24.24s %5.2f",
                      frequency_hz(config.outcome.modal.omega2[row]), label.c_str(),
                      config.mac[row]);
      } else {
        std::snprintf(line, sizeof line, " | %-8s %-24s %5s", "", "", "");
      }
      out << line;
    }
    out << "\n";
  }
}

/// The model file with the tuned mounts: springs matched by entry name, mesh path made relative.
void write_tuned_yaml(const std::string& model_path, const std::string& out_path,
                      const FeDvaReport& report) {
  YAML::Node root = YAML::LoadFile(model_path);
  std::map<std::string, const Spring*> tuned_entries;
  for (const auto& item : report.items) {
    for (const auto& mount : item.mounts) {
      const Spring& spring = report.tuned.springs[mount.spring];
      tuned_entries[entry_name(spring.name)] = &spring;
    }
  }
  const std::filesystem::path out_dir =
      std::filesystem::absolute(std::filesystem::path(out_path).parent_path());
  if (root["mesh"]) {
    const auto mesh = std::filesystem::absolute(std::filesystem::path(model_path).parent_path() /
                                                root["mesh"].as<std::string>());
    root["mesh"] = std::filesystem::relative(mesh, out_dir).string();
  }
  std::size_t matched = 0;
  for (auto entry : root["springs"]) {
    if (!entry["name"]) continue;
    const auto found = tuned_entries.find(entry["name"].as<std::string>());
    if (found == tuned_entries.end()) continue;
    YAML::Node stiffness(YAML::NodeType::Sequence), damping(YAML::NodeType::Sequence);
    for (int d = 0; d < 6; ++d) {
      stiffness.push_back(found->second->stiffness[d]);
      damping.push_back(found->second->damping[d]);
    }
    stiffness.SetStyle(YAML::EmitterStyle::Flow);
    damping.SetStyle(YAML::EmitterStyle::Flow);
    entry["stiffness"] = stiffness;
    entry["damping"] = damping;
    ++matched;
  }
  CARBODY_REQUIRE(
      matched == tuned_entries.size(),
      model_path << ": DVA (FE): " << tuned_entries.size() - matched
                 << " mount spring entries have no name in the file: cannot write the tuned model");
  YAML::Emitter emitter;
  emitter.SetDoublePrecision(10);
  emitter << root;
  write_file_atomically(out_path, [&](std::ostream& out) {
    out << "# " << report.model_file << " with the equipment mounts tuned by `carbody dva` to mode "
        << report.target_mode + 1 << " (" << report.target_label << ", "
        << format_number("%.4f", report.target_frequency_hz) << " Hz of the bare body)\n"
        << emitter.c_str() << "\n";
  });
}

void write_outputs(const std::string& dir, const DvaOptions& options, const FeDvaReport& report) {
  write_file_atomically(dir + "/dva.csv", [&](std::ostream& out) {
    out << "name,mass,position,mass_ratio,shape_value,effective_ratio,f_opt_hz,zeta_opt,k_opt,c_"
           "opt,"
           "n_mounts,k_opt_per_mount,c_opt_per_mount,f_low_hz,f_high_hz\n";
    for (std::size_t k = 0; k < report.items.size(); ++k) {
      const AbsorberDesign& d = report.designs[k].design;
      out << d.name << "," << csv_number(d.mass) << ","
          << csv_number(report.items[k].position.x() - report.body_origin_x) << ","
          << csv_number(d.mass / report.bare_mass) << "," << csv_number(d.shape_value) << ","
          << csv_number(d.effective_ratio) << "," << csv_number(d.frequency_hz) << ","
          << csv_number(d.damping_ratio) << "," << csv_number(d.stiffness) << ","
          << csv_number(d.damping) << "," << d.n_mounts << "," << csv_number(d.stiffness_per_mount)
          << "," << csv_number(d.damping_per_mount) << "," << csv_number(report.branches[k].first)
          << "," << csv_number(report.branches[k].second) << "\n";
    }
  });
  write_file_atomically(dir + "/dva_modes.csv", [&](std::ostream& out) {
    out << "configuration,mode,frequency_hz,label,mac_target\n";
    for (const auto& config : report.configurations) {
      for (int j = 0; j < config.outcome.modal.n_modes(); ++j) {
        const std::string label = j < static_cast<int>(config.outcome.labels.size())
                                      ? config.outcome.labels[j].label
                                      : "";
        out << config.name << "," << j + 1 << ","
            << csv_number(frequency_hz(config.outcome.modal.omega2[j])) << ",\"" << label << "\","
            << csv_number(config.mac[j]) << "\n";
      }
    }
  });
  write_file_atomically(dir + "/dva.json", [&](std::ostream& out) {
    out << fe_dva_json_text(report, options.direction) << "\n";
  });
}

}  // namespace

std::string fe_dva_json_text(const FeDvaReport& report, const std::string& direction) {
  nlohmann::json summary;
  summary["input"] = report.model_file;
  summary["route"] = "FE";
  summary["bare_mass"] = report.bare_mass;
  summary["body_origin_x"] = report.body_origin_x;
  summary["target"] = {{"mode", report.target_mode + 1},
                       {"label", report.target_label},
                       {"frequency_hz", report.target_frequency_hz},
                       {"axis", direction}};
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t k = 0; k < report.items.size(); ++k) {
    const AbsorberDesign& d = report.designs[k].design;
    nlohmann::json mounts = nlohmann::json::array();
    for (const auto& mount : report.items[k].mounts)
      mounts.push_back(report.tuned.springs[mount.spring].name);
    items.push_back({{"name", d.name},
                     {"mass", d.mass},
                     {"position", report.items[k].position.x() - report.body_origin_x},
                     {"shape_value", d.shape_value},
                     {"mean_value", report.designs[k].mean_value},
                     {"mean_square", report.designs[k].mean_square},
                     {"effective_ratio", d.effective_ratio},
                     {"f_opt_hz", d.frequency_hz},
                     {"zeta_opt", d.damping_ratio},
                     {"k_opt", d.stiffness},
                     {"c_opt", d.damping},
                     {"mounts", mounts},
                     {"f_low_hz", report.branches[k].first},
                     {"f_high_hz", report.branches[k].second}});
  }
  summary["equipment"] = items;
  summary["rigid_items"] = report.rigid_items;
  nlohmann::json configurations = nlohmann::json::object();
  for (const auto& config : report.configurations) {
    nlohmann::json modes = nlohmann::json::array();
    for (int j = 0; j < config.outcome.modal.n_modes(); ++j) {
      modes.push_back({{"frequency_hz", frequency_hz(config.outcome.modal.omega2[j])},
                       {"label", j < static_cast<int>(config.outcome.labels.size())
                                     ? config.outcome.labels[j].label
                                     : ""},
                       {"mac_target", config.mac[j]}});
    }
    configurations[config.name] = {{"status", to_string(config.outcome.status)}, {"modes", modes}};
  }
  summary["configurations"] = configurations;
  return json_text(summary);
}

std::vector<EquipmentItem> find_equipment(const Model& model,
                                          std::vector<std::string>* rigid_names) {
  std::vector<EquipmentItem> items;
  for (std::size_t p = 0; p < model.point_masses.size(); ++p) {
    const PointMass& mass = model.point_masses[p];
    EquipmentItem item;
    item.point_mass = static_cast<int>(p);
    item.name = mass.name;
    item.mass = mass.mass;
    item.position = model.mesh.coordinates(mass.node) + mass.offset;
    item.item_nodes.push_back(mass.node);
    for (std::size_t l = 0; l < model.rigid_links.size(); ++l) {
      const RigidLink& link = model.rigid_links[l];
      if (link.type != RigidLinkType::Rbe2 || link.master != mass.node) continue;
      item.leg_links.push_back(static_cast<int>(l));
      item.item_nodes.insert(item.item_nodes.end(), link.nodes.begin(), link.nodes.end());
    }
    const std::set<int> rigid_set(item.item_nodes.begin(), item.item_nodes.end());
    for (std::size_t s = 0; s < model.springs.size(); ++s) {
      const Spring& spring = model.springs[s];
      if (spring.node_b == kGround) continue;
      const bool a_in = rigid_set.count(spring.node_a) > 0,
                 b_in = rigid_set.count(spring.node_b) > 0;
      if (a_in == b_in) continue;
      item.mounts.push_back({static_cast<int>(s), a_in ? spring.node_b : spring.node_a});
    }
    if (item.mounts.empty()) {
      if (rigid_names) rigid_names->push_back(mass.name);
      continue;
    }
    items.push_back(std::move(item));
  }
  return items;
}

Model bare_body(const Model& model, const std::vector<EquipmentItem>& items) {
  std::set<int> masses, springs, links;
  for (const auto& item : items) {
    masses.insert(item.point_mass);
    for (const auto& mount : item.mounts) springs.insert(mount.spring);
    links.insert(item.leg_links.begin(), item.leg_links.end());
  }
  Model bare = model;
  bare.point_masses.clear();
  bare.springs.clear();
  bare.rigid_links.clear();
  for (std::size_t i = 0; i < model.point_masses.size(); ++i) {
    if (!masses.count(static_cast<int>(i))) bare.point_masses.push_back(model.point_masses[i]);
  }
  for (std::size_t i = 0; i < model.springs.size(); ++i) {
    if (!springs.count(static_cast<int>(i))) bare.springs.push_back(model.springs[i]);
  }
  for (std::size_t i = 0; i < model.rigid_links.size(); ++i) {
    if (!links.count(static_cast<int>(i))) bare.rigid_links.push_back(model.rigid_links[i]);
  }
  return bare;
}

int mount_axis_index(const Spring& spring, const Vec3& axis) {
  int best = 0;
  for (int r = 1; r < 3; ++r) {
    if (std::abs(spring.axes.row(r).dot(axis)) > std::abs(spring.axes.row(best).dot(axis)))
      best = r;
  }
  return best;
}

Model tuned_model(const Model& model, const std::vector<EquipmentItem>& items,
                  const std::vector<AbsorberDesign>& designs, const Vec3& axis) {
  CARBODY_REQUIRE(items.size() == designs.size(),
                  "DVA (FE): " << items.size() << " items but " << designs.size() << " designs");
  Model tuned = model;
  for (std::size_t k = 0; k < items.size(); ++k) {
    for (const auto& mount : items[k].mounts) {
      Spring& spring = tuned.springs[mount.spring];
      const int d = mount_axis_index(spring, axis);
      spring.stiffness[d] = designs[k].stiffness_per_mount;
      spring.damping[d] = designs[k].damping_per_mount;
    }
  }
  return tuned;
}

std::pair<double, double> one_mode_branches(double primary_frequency_hz,
                                            double absorber_frequency_hz, double effective_ratio) {
  const double wp2 = std::pow(2.0 * kPi * primary_frequency_hz, 2);
  const double wa2 = std::pow(2.0 * kPi * absorber_frequency_hz, 2);
  const double b = wp2 + wa2 * (1.0 + effective_ratio);
  const double root = std::sqrt(std::max(0.0, b * b - 4.0 * wp2 * wa2));
  const double low = 0.5 * (b - root), high = 0.5 * (b + root);
  return {std::sqrt(low) / (2.0 * kPi), std::sqrt(high) / (2.0 * kPi)};
}

FeDvaReport analyse_fe_dva(const Model& model, const FeDvaSettings& settings) {
  FeDvaReport report;
  report.model_file = model.source;
  report.items = find_equipment(model, &report.rigid_items);
  CARBODY_REQUIRE(
      !report.items.empty(),
      model.source
          << ": DVA (FE): no equipment item found (a point mass joined to the body by springs, "
             "directly or through RBE2 legs mastered at its node)");
  CARBODY_REQUIRE(std::abs(settings.axis.norm() - 1.0) < 1e-9,
                  "DVA (FE): the mount axis must be a unit vector");

  std::set<int> item_nodes;
  for (const auto& item : report.items)
    item_nodes.insert(item.item_nodes.begin(), item.item_nodes.end());
  std::vector<int> body_nodes;
  report.body_origin_x = std::numeric_limits<double>::infinity();
  for (int n = 0; n < model.mesh.n_nodes(); ++n) {
    if (item_nodes.count(n)) continue;
    body_nodes.push_back(n);
    report.body_origin_x = std::min(report.body_origin_x, model.mesh.coordinates(n).x());
  }

  const Model bare = bare_body(model, report.items);
  SolveOutcome bare_outcome = solve_or_fail(bare, "bare-body", settings.verbose);
  report.bare_mass = bare_outcome.mass.mass;
  const int n_bare = bare_outcome.modal.n_modes();
  if (settings.mode > 0) {
    CARBODY_REQUIRE(settings.mode <= n_bare,
                    model.source << ": --mode " << settings.mode << ": the bare body has only "
                                 << n_bare << " modes (" << describe(bare_outcome.modal.request)
                                 << ")");
    report.target_mode = settings.mode - 1;
  } else {
    std::string labels;
    for (int j = 0; j < n_bare; ++j) {
      if (bare_outcome.labels[j].label == "1st vertical bending") {
        report.target_mode = j;
        break;
      }
      labels += (labels.empty() ? "" : "; ") + std::to_string(j + 1) + ": " +
                bare_outcome.labels[j].label;
    }
    CARBODY_REQUIRE(report.target_mode >= 0,
                    model.source << ": DVA (FE): no bare-body mode ("
                                 << describe(bare_outcome.modal.request)
                                 << ") is labelled '1st vertical bending' (modes: " << labels
                                 << "); choose one with --mode N");
  }
  report.target_label = bare_outcome.labels[report.target_mode].label;
  report.target_frequency_hz = frequency_hz(bare_outcome.modal.omega2[report.target_mode]);
  CARBODY_REQUIRE(report.target_frequency_hz > 0.0,
                  model.source << ": DVA (FE): mode " << report.target_mode + 1
                               << " is a rigid-body mode; choose a flexible one");
  const Eigen::VectorXd target_nodal = bare_outcome.nodal_modes.col(report.target_mode);

  std::vector<AbsorberDesign> designs;
  for (const auto& item : report.items) {
    FeAbsorberInput input{item.name, item.mass, {}};
    for (const auto& mount : item.mounts) {
      input.mode_values.push_back(settings.axis.dot(
          target_nodal.segment<3>(6 * static_cast<Eigen::Index>(mount.body_node))));
    }
    report.designs.push_back(design_fe_absorber(input, report.target_frequency_hz));
    const AbsorberDesign& design = report.designs.back().design;
    report.branches.push_back(
        one_mode_branches(report.target_frequency_hz, design.frequency_hz, design.effective_ratio));
    designs.push_back(design);
  }
  report.tuned = tuned_model(model, report.items, designs, settings.axis);

  const Eigen::VectorXd target = body_translations(target_nodal, body_nodes);
  report.configurations.push_back(
      configuration("bare", std::move(bare_outcome), target, body_nodes));
  report.configurations.push_back(configuration(
      "given", solve_or_fail(model, "given-model", settings.verbose), target, body_nodes));
  report.configurations.push_back(configuration(
      "tuned", solve_or_fail(report.tuned, "tuned-model", settings.verbose), target, body_nodes));
  return report;
}

FeDvaSettings fe_dva_settings(const DvaOptions& options) {
  CARBODY_REQUIRE(options.mode >= 0, "--mode must be >= 1, got " << options.mode);
  FeDvaSettings settings;
  settings.mode = options.mode;
  settings.axis = parse_axis(options.direction);
  settings.verbose = !options.quiet;
  return settings;
}

int run_fe_dva(const DvaOptions& options) {
  CARBODY_REQUIRE(!options.study,
                  options.input_path
                      << ": --study runs on a vehicle file (analytic beam); "
                         "the FE route re-solves the given and the tuned model instead");
  const FeDvaSettings settings = fe_dva_settings(options);
  if (!options.out_dir.empty()) check_output_directory(options.out_dir);
  const Model model = read_model(options.input_path);
  const FeDvaReport report = analyse_fe_dva(model, settings);
  if (!options.quiet) print_report(report, std::cout);
  if (options.out_dir.empty()) return 0;
  prepare_output_directory(options.out_dir);
  write_outputs(options.out_dir, options, report);
  const std::filesystem::path input(options.input_path);
  std::string tuned_file;
  if (input.extension() == ".yaml" || input.extension() == ".yml") {
    tuned_file = options.out_dir + "/" + input.stem().string() + "_tuned.yaml";
    write_tuned_yaml(options.input_path, tuned_file, report);
  }
  if (!options.quiet) {
    std::cout << "\n  wrote " << options.out_dir << "/dva.csv, dva_modes.csv, dva.json"
              << (tuned_file.empty() ? "" : ", " + tuned_file) << "\n";
  }
  return 0;
}

int run_dva_job(const DvaOptions& options) {
  const std::string extension = std::filesystem::path(options.input_path).extension().string();
  const bool deck =
      extension == ".inp" || extension == ".bdf" || extension == ".nas" || extension == ".dat";
  if (deck || classify_dva_input(options.input_path) == DvaInputKind::Model)
    return run_fe_dva(options);
  return run_dva(options);
}

}  // namespace carbody::dva
