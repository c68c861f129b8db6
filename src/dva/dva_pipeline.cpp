#include <algorithm>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/json_file.hpp>
#include <carbody/core/types.hpp>
#include <carbody/dva/dva_pipeline.hpp>
#include <carbody/dva/dva_study.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace carbody::dva {

std::string csv_number(double value) {
  if (std::isnan(value)) return "nan";
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

std::string format_number(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

namespace {

void write_table(const std::string& path, const NumericTable& table) {
  write_file_atomically(path, [&](std::ostream& out) {
    for (std::size_t c = 0; c < table.columns.size(); ++c)
      out << (c ? "," : "") << table.columns[c];
    out << "\n";
    for (const auto& row : table.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csv_number(row[c]);
      out << "\n";
    }
  });
}

ConfigurationModes configuration(const std::string& name, const BeamAbsorberSystem& system) {
  return {name, system.undamped_modes(), system.dof_names(), system.n_body_dofs()};
}

double body_share(const ConfigurationModes& config, int mode) {
  return config.modes.energy_share.col(mode).head(config.n_body_dofs).sum();
}

void print_report(const VehicleFile& vehicle, const DvaReport& report, std::ostream& out) {
  const FreeFreeBeam& beam = report.beam;
  std::string basis;
  for (const auto& mode : report.basis) basis += (basis.empty() ? "" : ", ") + mode.name();
  out << "carbody dva: " << vehicle.path << " (analytic: uniform free-free Euler-Bernoulli beam)\n";
  out << "  car body: L = " << format_number("%.3f", beam.length())
      << " m, M = " << format_number("%.0f", beam.mass())
      << " kg, EI = " << format_number("%.4e", beam.bending_stiffness())
      << " N*m^2, zeta_b = " << format_number("%.3f", report.body_damping_ratio) << "\n";
  out << "  bare bending frequencies:";
  for (const auto& mode : report.basis) {
    if (mode.kind == BeamModeKind::Bending)
      out << " f" << mode.bending_index << " = "
          << format_number("%.3f", beam.frequency_hz(mode.bending_index)) << " Hz";
  }
  out << "\n  basis: " << basis << "\n";
  if (!vehicle.other_sections.empty()) {
    std::string list;
    for (const auto& name : vehicle.other_sections) list += (list.empty() ? "" : ", ") + name;
    out << "  sections not used by the DVA model: " << list << "\n";
  }
  if (report.designs.empty()) {
    out << "  no equipment items\n";
  } else {
    out << "\n  optimum mounts (tuned to bending 1 of the bare body; Eq. 47 and Den Hartog):\n";
    char line[256];
    std::snprintf(line, sizeof line, "  %-10s %9s %7s %7s %7s %7s %9s %6s %10s %10s %8s %8s\n",
                  "item", "mass[kg]", "x[m]", "m/M", "Y1(x)", "mu", "f_opt[Hz]", "z_opt",
                  "k_opt[N/m]", "c_opt[Ns/m]", "low[Hz]", "high[Hz]");
    out << line;
    for (std::size_t k = 0; k < report.designs.size(); ++k) {
      const AbsorberDesign& d = report.designs[k];
      std::snprintf(line, sizeof line,
                    "  %-10s %9.1f %7.3f %7.4f %7.4f %7.4f %9.4f %6.4f %10.4e %10.4e %8.3f %8.3f\n",
                    d.name.c_str(), d.mass, report.positions[k], d.mass / beam.mass(),
                    d.shape_value, d.effective_ratio, d.frequency_hz, d.damping_ratio, d.stiffness,
                    d.damping, report.item_branches[k].first, report.item_branches[k].second);
      out << line;
    }
    out << "  (low/high: the coupled branches with that item alone on its optimum mount, "
           "undamped)\n";
  }
  out << "\n  coupled frequencies [Hz] of the whole system (undamped; dominant coordinate):\n";
  std::size_t n_rows = 0;
  for (const auto& config : report.configurations) {
    n_rows = std::max(n_rows, config.modes.frequency_hz.size() - config.modes.n_rigid);
  }
  std::ostringstream header;
  header << "  " << std::string(4, ' ');
  for (const auto& config : report.configurations) {
    char cell[40];
    std::snprintf(cell, sizeof cell, " %-22s", config.configuration.c_str());
    header << cell;
  }
  out << header.str() << "\n";
  for (std::size_t row = 0; row < n_rows; ++row) {
    char index[32];
    std::snprintf(index, sizeof index, "  %4zu", row + 1);
    out << index;
    for (const auto& config : report.configurations) {
      const std::size_t mode = row + config.modes.n_rigid;
      char cell[64];
      if (mode < config.modes.frequency_hz.size()) {
        std::snprintf(cell, sizeof cell, " %9.3f %-12s", config.modes.frequency_hz[mode],
                      config.modes.dominant[mode].c_str());
      } else {
        std::snprintf(cell, sizeof cell, " %-22s", "");
      }
      out << cell;
    }
    out << "\n";
  }
  out << "  (plus " << report.configurations.front().modes.n_rigid
      << " zero-frequency rigid modes of the free body)\n";
}

void write_outputs(const std::string& dir, const VehicleFile& vehicle, const DvaReport& report) {
  const FreeFreeBeam& beam = report.beam;
  write_file_atomically(dir + "/dva.csv", [&](std::ostream& out) {
    out << "name,mass,position,mass_ratio,shape_value,effective_ratio,f_opt_hz,zeta_opt,k_opt,c_"
           "opt,"
           "n_mounts,k_opt_per_mount,c_opt_per_mount,f_low_hz,f_high_hz\n";
    for (std::size_t k = 0; k < report.designs.size(); ++k) {
      const AbsorberDesign& d = report.designs[k];
      out << d.name << "," << csv_number(d.mass) << "," << csv_number(report.positions[k]) << ","
          << csv_number(d.mass / beam.mass()) << "," << csv_number(d.shape_value) << ","
          << csv_number(d.effective_ratio) << "," << csv_number(d.frequency_hz) << ","
          << csv_number(d.damping_ratio) << "," << csv_number(d.stiffness) << ","
          << csv_number(d.damping) << "," << d.n_mounts << "," << csv_number(d.stiffness_per_mount)
          << "," << csv_number(d.damping_per_mount) << ","
          << csv_number(report.item_branches[k].first) << ","
          << csv_number(report.item_branches[k].second) << "\n";
    }
  });
  write_file_atomically(dir + "/dva_modes.csv", [&](std::ostream& out) {
    out << "configuration,mode,frequency_hz,dominant,body_share\n";
    for (const auto& config : report.configurations) {
      for (std::size_t i = 0; i < config.modes.frequency_hz.size(); ++i) {
        out << config.configuration << "," << i + 1 << ","
            << csv_number(config.modes.frequency_hz[i]) << "," << config.modes.dominant[i] << ","
            << csv_number(body_share(config, static_cast<int>(i))) << "\n";
      }
    }
  });
  nlohmann::json summary;
  summary["input"] = vehicle.path;
  summary["model"] =
      "uniform free-free Euler-Bernoulli beam with equipment on vertical spring-dampers";
  summary["carbody"] = {{"length", beam.length()},
                        {"mass", beam.mass()},
                        {"EI", beam.bending_stiffness()},
                        {"damping_ratio", report.body_damping_ratio}};
  nlohmann::json basis = nlohmann::json::array();
  for (const auto& mode : report.basis) {
    nlohmann::json entry = {{"name", mode.name()}};
    if (mode.kind == BeamModeKind::Bending) {
      entry["lambda"] = beam.lambda(mode.bending_index);
      entry["frequency_hz"] = beam.frequency_hz(mode.bending_index);
    } else {
      entry["frequency_hz"] = 0.0;
    }
    basis.push_back(entry);
  }
  summary["basis"] = basis;
  summary["ignored_sections"] = vehicle.other_sections;
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t k = 0; k < report.designs.size(); ++k) {
    const AbsorberDesign& d = report.designs[k];
    items.push_back({{"name", d.name},
                     {"mass", d.mass},
                     {"position", report.positions[k]},
                     {"shape_value", d.shape_value},
                     {"effective_ratio", d.effective_ratio},
                     {"f_opt_hz", d.frequency_hz},
                     {"zeta_opt", d.damping_ratio},
                     {"k_opt", d.stiffness},
                     {"c_opt", d.damping},
                     {"n_mounts", d.n_mounts},
                     {"f_low_hz", report.item_branches[k].first},
                     {"f_high_hz", report.item_branches[k].second}});
  }
  summary["equipment"] = items;
  nlohmann::json configurations = nlohmann::json::object();
  for (const auto& config : report.configurations)
    configurations[config.configuration] = config.modes.frequency_hz;
  summary["coupled_frequencies_hz"] = configurations;
  write_json_file(dir + "/dva.json", summary);
}

const EquipmentInput& study_item(const VehicleFile& vehicle, const std::string& name) {
  CARBODY_REQUIRE(!vehicle.equipment.empty(),
                  vehicle.path << ": --study needs at least one equipment item");
  if (name.empty()) {
    return *std::max_element(
        vehicle.equipment.begin(), vehicle.equipment.end(),
        [](const EquipmentInput& a, const EquipmentInput& b) { return a.mass < b.mass; });
  }
  std::string known;
  for (const auto& item : vehicle.equipment) {
    if (item.name == name) return item;
    known += (known.empty() ? "" : ", ") + item.name;
  }
  CARBODY_REQUIRE(false, vehicle.path << ": --study-item '" << name
                                      << "' is not in equipment (items: " << known << ")");
  return vehicle.equipment.front();
}

}  // namespace

DvaReport analyse_vehicle(const VehicleFile& vehicle, bool rigid_modes, int bending_modes) {
  DvaReport report{vehicle_beam(vehicle.carbody),
                   vehicle.carbody.damping_ratio,
                   beam_modes(rigid_modes, bending_modes),
                   {},
                   {},
                   {},
                   {}};
  const FreeFreeBeam& beam = report.beam;
  std::vector<Absorber> rigid, specified, tuned;
  for (const auto& item : vehicle.equipment) {
    const double shape = beam.bending_shape(1, item.position);
    const double mu = item.mass / beam.mass() * shape * shape;  // u Y_1²(x), Eq. 46
    AbsorberDesign design =
        design_absorber(item.name, item.mass, shape, mu, beam.frequency_hz(1), item.mounts);
    const Absorber optimum = elastic_absorber(item.name, item.mass, item.position,
                                              design.frequency_hz, design.damping_ratio);
    const BeamAbsorberSystem alone(beam, report.body_damping_ratio, report.basis, {optimum});
    report.item_branches.push_back(coupled_branches(alone, 0));
    report.designs.push_back(design);
    report.positions.push_back(item.position);
    rigid.push_back(rigid_absorber(item.name, item.mass, item.position));
    specified.push_back(specified_absorber(item));
    tuned.push_back(optimum);
  }
  auto system = [&](const std::vector<Absorber>& items) {
    return BeamAbsorberSystem(beam, report.body_damping_ratio, report.basis, items);
  };
  report.configurations.push_back(configuration("bare", system({})));
  report.configurations.push_back(configuration("rigid", system(rigid)));
  report.configurations.push_back(configuration("specified", system(specified)));
  report.configurations.push_back(configuration("tuned", system(tuned)));
  return report;
}

int run_dva(const DvaOptions& options) {
  const DvaInputKind kind = classify_dva_input(options.input_path);
  CARBODY_REQUIRE(
      kind != DvaInputKind::Model,
      options.input_path
          << ": a carbody model file: the FE route is run_fe_dva (pipeline/fe_dva.hpp)");
  CARBODY_REQUIRE(
      kind == DvaInputKind::Vehicle,
      options.input_path
          << ":1: neither a vehicle file (top-level carbody:) nor a model file (mesh:)");
  CARBODY_REQUIRE(options.bending_modes >= 1 && options.bending_modes <= 50,
                  "--bending-modes must be 1..50, got " << options.bending_modes);
  CARBODY_REQUIRE(!options.study || !options.out_dir.empty(),
                  "--study writes CSV files: give --out DIR");
  if (!options.out_dir.empty()) check_output_directory(options.out_dir);
  const VehicleFile vehicle = read_vehicle_file(options.input_path);
  const DvaReport report = analyse_vehicle(vehicle, options.rigid_modes, options.bending_modes);
  const double length = report.beam.length();
  for (const double x : {options.force_position, options.response_position}) {
    CARBODY_REQUIRE(std::isfinite(x) && x <= length, "--force-at/--response-at "
                                                         << x << " m is beyond the car body length "
                                                         << length << " m");
  }
  // Every input is checked before the first file is written: a bad --study-item leaves DIR as it
  // was.
  const EquipmentInput* studied =
      options.study ? &study_item(vehicle, options.study_item) : nullptr;
  if (!options.quiet) print_report(vehicle, report, std::cout);
  if (options.out_dir.empty()) return 0;
  prepare_output_directory(options.out_dir);
  write_outputs(options.out_dir, vehicle, report);
  if (studied) {
    const EquipmentInput& item = *studied;
    StudyItem varied{item.name, item.mass, item.position, std::nullopt, 0.0};
    if (!item.rigid) {
      const Absorber absorber = specified_absorber(item);
      varied.suspension_frequency_hz = std::sqrt(absorber.stiffness / absorber.mass) / (2.0 * kPi);
      varied.damping_ratio = specified_damping_ratio(item);
    }
    StudySettings settings;
    settings.rigid_modes = options.rigid_modes;
    settings.n_bending = options.bending_modes;
    settings.force_position = options.force_position;
    settings.response_position = options.response_position;
    const DvaStudy study =
        run_parameter_study(report.beam, report.body_damping_ratio, varied, settings);
    write_table(options.out_dir + "/study_mass.csv", study.mass);
    write_table(options.out_dir + "/study_suspension.csv", study.suspension);
    write_table(options.out_dir + "/study_damping.csv", study.damping);
    write_table(options.out_dir + "/study_position.csv", study.position);
    write_table(options.out_dir + "/study_frf.csv", study.frf);
    const nlohmann::json about = {
        {"item", item.name},
        {"mass", item.mass},
        {"position", item.position},
        {"rigid", item.rigid},
        {"suspension_frequency_hz", varied.suspension_frequency_hz.value_or(0.0)},
        {"damping_ratio", varied.damping_ratio},
        {"shape_value", report.beam.bending_shape(1, item.position)},
        {"effective_ratio",
         item.mass / report.beam.mass() * std::pow(report.beam.bending_shape(1, item.position), 2)},
        {"carbody_mass", report.beam.mass()},
        {"carbody_length", report.beam.length()},
        {"bending_frequency_hz", report.beam.frequency_hz(1)},
        {"carbody_damping_ratio", report.body_damping_ratio},
        {"force_position", study.force_position},
        {"response_position", study.response_position},
        {"amplification", "|w(x_response)/F(x_force)| * EI*beta1^4*L (dimensionless)"}};
    write_json_file(options.out_dir + "/study.json", about);
    if (!options.quiet) {
      std::cout << "\n  parameter studies for item " << study.item_name
                << " alone on the bare body (FRF: force at x = "
                << format_number("%.3f", study.force_position)
                << " m, response at x = " << format_number("%.3f", study.response_position)
                << " m)\n  wrote " << options.out_dir
                << "/study_{mass,suspension,damping,position,frf}.csv, study.json; plot with "
                << "tools/plot_dva.py " << options.out_dir << "\n";
    }
  }
  if (!options.quiet)
    std::cout << "\n  wrote " << options.out_dir << "/dva.csv, dva_modes.csv, dva.json\n";
  return 0;
}

}  // namespace carbody::dva
