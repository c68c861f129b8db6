// carbody command-line interface: parses arguments, calls the pipeline, maps errors to exit codes
// (0 ok, 2 bad input, 3 numerical failure).
#include <CLI/CLI.hpp>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/data_files.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/huge_pages.hpp>
#include <carbody/core/version.hpp>
#include <carbody/dva/dva_pipeline.hpp>
#include <carbody/generators/coach_generator.hpp>
#include <carbody/pipeline/compare_pipeline.hpp>
#include <carbody/pipeline/export_pipeline.hpp>
#include <carbody/pipeline/fe_dva.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <carbody/pipeline/update_pipeline.hpp>
#include <carbody/reduction/reduce_pipeline.hpp>
#include <carbody/ride/ride_indices.hpp>
#include <iostream>

int main(int argc, char** argv) {
  carbody::restart_with_huge_pages(argv);  // large arrays on 2 MiB pages (core/huge_pages.hpp)
  CLI::App app{"carbody: finite-element modal solver for railway car bodies"};
  app.require_subcommand(1);
  app.set_version_flag("--version", carbody::version_line(), "version and git revision, then exit");

  carbody::SolveOptions solve;
  double fmax = 0.0, fmin = 0.0;
  int max_modes = 0, modes = 0;
  CLI::App* solve_command = app.add_subcommand(
      "solve", "the modes the model asks for (N lowest and/or a band), certified by Sturm counts");
  solve_command->add_option("model", solve.model_path, "model file (.yaml, .inp, .bdf/.nas/.dat)")
      ->required();
  solve_command
      ->add_option("--units", solve.units,
                   "unit system of a .inp/.bdf deck, converted to SI on reading")
      ->check(CLI::IsMember({"SI", "mm-t-s", "in-lbf-s"}, CLI::ignore_case))
      ->default_val("SI");
  solve_command->add_option("--out", solve.out_dir, "output directory (modes.csv, summary.json)");
  CLI::Option* modes_option = solve_command->add_option(
      "--modes", modes,
      "the N lowest modes (in the band, with --fmin/--fmax; overrides the model)");
  CLI::Option* fmin_option = solve_command->add_option(
      "--fmin", fmin, "band lower end [Hz] (overrides the model's; default -infinity)");
  CLI::Option* fmax_option = solve_command->add_option(
      "--fmax", fmax, "band upper end [Hz] (overrides the model's; default +infinity)");
  CLI::Option* max_modes_option = solve_command->add_option(
      "--max-modes", max_modes, "safety cap on the modes of a band without --modes");
  solve_command->add_flag("-q,--quiet", solve.quiet, "no progress and no table");

  carbody::ExportOptions export_options;
  double export_fmax = 0.0;
  int export_modes = 0;
  CLI::App* export_command =
      app.add_subcommand("export",
                         "write the model as a CalculiX deck (.inp) that ccx and carbody both "
                         "solve; approximations on stderr");
  export_command
      ->add_option("model", export_options.model_path, "model file (.yaml, .inp, .bdf/.nas/.dat)")
      ->required();
  export_command->add_option("--format", export_options.format, "deck format")
      ->check(CLI::IsMember({"inp"}))
      ->capture_default_str();
  export_command->add_option("--out", export_options.out_path, "deck to write (FILE.inp)")
      ->required();
  CLI::Option* export_fmax_option = export_command->add_option(
      "--fmax", export_fmax,
      "band [Hz]: without --modes the deck asks for the Sturm count below it");
  CLI::Option* export_modes_option = export_command->add_option(
      "--modes", export_modes,
      "*FREQUENCY number of modes (default: the count below --fmax, else the model's request)");
  export_command
      ->add_option("--units", export_options.units, "unit system of a .inp/.bdf input deck")
      ->check(CLI::IsMember({"SI", "mm-t-s", "in-lbf-s"}, CLI::ignore_case))
      ->default_val("SI");
  export_command->add_flag("-q,--quiet", export_options.quiet, "approximation notes only");

  carbody::QualityOptions quality;
  CLI::App* quality_command =
      app.add_subcommand("quality", "mesh-quality report (ANSYS, Verdict and Nastran metrics)");
  quality_command->add_option("input", quality.path, "mesh (.msh, .geo) or model file (.yaml)")
      ->required();
  quality_command->add_option("--out", quality.out_dir, "output directory (quality.json)");

  carbody::dva::DvaOptions dva;
  CLI::App* dva_command = app.add_subcommand(
      "dva", "equipment as dynamic vibration absorbers: optimum mounts, coupled modes, studies");
  dva_command
      ->add_option("input", dva.input_path,
                   "vehicle file (.yaml with carbody: the analytic beam) or model file (mesh:, or "
                   ".inp/.bdf: FE route)")
      ->required();
  dva_command->add_option("--out", dva.out_dir,
                          "output directory (dva.csv, dva_modes.csv, dva.json, study_*.csv)");
  dva_command->add_flag(
      "--study", dva.study,
      "parameter studies of one item: mass, suspension frequency, damping, position, FRF");
  dva_command->add_option("--study-item", dva.study_item,
                          "item the studies vary (default: the heaviest)");
  dva_command->add_option("--bending-modes", dva.bending_modes,
                          "car-body bending modes in the basis (default 3)");
  dva_command->add_flag_function(
      "--no-rigid-modes", [&dva](std::int64_t) { dva.rigid_modes = false; },
      "leave out body bounce and pitch");
  dva_command->add_option("--force-at", dva.force_position,
                          "FRF force point x from the car-body end [m] (default L/2)");
  dva_command->add_option("--response-at", dva.response_position,
                          "FRF response point x [m] (default L/2)");
  dva_command->add_flag("-q,--quiet", dva.quiet, "no table on stdout");
  dva_command->add_option(
      "--mode", dva.mode,
      "FE route: bare-body mode to tune to (1-based; default: the first vertical bending)");
  dva_command
      ->add_option("--direction", dva.direction, "FE route: mount axis x, y or z (default z)")
      ->check(CLI::IsMember({"x", "y", "z"}));

  carbody::ReduceOptions reduce;
  std::string reduce_model_path, reduce_method = "free", reduce_formats = "mbdyn,sid,json",
                                 reduce_units = "SI";
  double reduce_fmax = 0.0;
  CLI::App* reduce_command = app.add_subcommand(
      "reduce",
      "reduced flexible body for multibody codes: DIR/<stem>.fem + .mbd (MBDyn), "
      ".SID_FEM (SIMPACK), .json (docs/mbs-export.md)");
  reduce_command->add_option("model", reduce_model_path, "model file (.yaml, .inp, .bdf/.nas/.dat)")
      ->required();
  reduce_command->add_option("--out", reduce.out_dir, "output directory")->required();
  reduce_command->add_option(
      "--interface", reduce.interface_spec,
      "interface points, comma list of NAME (point mass, else group), node:ID, group:NAME, "
      "mass:NAME, X:Y:Z [m] (default: the model's interface: key)");
  reduce_command->add_option(
      "--output", reduce.output_spec,
      "output-only points, same syntax (exported, no attachment/constraint modes)");
  CLI::Option* reduce_fmax_option = reduce_command->add_option(
      "--fmax", reduce_fmax,
      "band [Hz] of the normal / fixed-interface modes (overrides analysis.fmax)");
  reduce_command
      ->add_option("--method", reduce_method,
                   "free (free-interface + residual attachment modes) or craig-bampton")
      ->check(CLI::IsMember({"free", "craig-bampton"}))
      ->capture_default_str();
  reduce_command->add_flag_function(
      "--no-orthonormalize", [&reduce](std::int64_t) { reduce.orthonormalize = false; },
      "Craig-Bampton: keep the raw constraint and fixed-interface modes");
  reduce_command->add_option("--format", reduce_formats, "comma list of mbdyn, sid, json")
      ->capture_default_str();
  reduce_command->add_option("--damping", reduce.damping_ratio, "modal damping ratio of every mode")
      ->capture_default_str();
  reduce_command->add_flag(
      "--all-nodes", reduce.export_all_nodes,
      "export every FE node (shapes only: no MBDyn group 11, docs/mbs-export.md)");
  reduce_command->add_flag(
      "--keep-grounded-springs", reduce.keep_grounded_springs,
      "reduce with the springs to ground (default: left out, used for the check on springs)");
  reduce_command
      ->add_option("--units", reduce_units,
                   "unit system of a .inp/.bdf deck, converted to SI on reading")
      ->check(CLI::IsMember({"SI", "mm-t-s", "in-lbf-s"}, CLI::ignore_case))
      ->default_val("SI");
  reduce_command->add_flag("-q,--quiet", reduce.quiet, "no progress and no report");

  carbody::CoachGeneratorOptions coach;
  std::string coach_params = "meshes/icf_coach/coach_params.yaml";
  double coach_size = 0.0;
  CLI::App* mesh_command = app.add_subcommand("mesh", "mesh generators");
  mesh_command->require_subcommand(1);
  CLI::App* coach_command = mesh_command->add_subcommand(
      "coach", "parametric ICF coach car body: DIR/coach.msh, coach.yaml, coach_suspended.yaml");
  CLI::Option* coach_params_option =
      coach_command
          ->add_option("--params", coach_params,
                       "parameter file (default: the bundled one, also found outside the "
                       "repository: core/data_files.hpp)")
          ->capture_default_str();
  CLI::Option* coach_size_option =
      coach_command->add_option("--size", coach_size, "element size h [m] (overrides mesh.size)");
  coach_command->add_option("--out", coach.out_dir, "output directory")->capture_default_str();
  coach_command->add_flag("--binary", coach.binary, "binary .msh (large meshes)");

  carbody::ride::RideOptions ride;
  CLI::App* ride_command = app.add_subcommand(
      "ride", "vertical ride model: floor PSD, Sperling Wz, EN 12299 comfort over speed");
  ride_command
      ->add_option("input", ride.input_path,
                   "vehicle file (.yaml: carbody, bogies, primary, secondary, track, equipment)")
      ->required();
  ride_command->add_option("--out", ride.out_dir, "output directory (ride.csv, ride_psd.csv)");
  ride_command->add_option("--speeds", ride.speeds,
                           "FROM:TO:STEP [km/h] (default: track.speed_kmh)");
  ride_command->add_option("--bending-modes", ride.bending_modes,
                           "car-body bending modes (default 3)");
  ride_command->add_flag("-q,--quiet", ride.quiet, "no table on stdout");

  carbody::CompareOptions compare;
  CLI::App* compare_command = app.add_subcommand(
      "compare", "MAC and mode pairing of two results (result folders or UFF files)");
  compare_command->add_option("a", compare.a, "result folder of `carbody solve`, or .unv/.uff")
      ->required();
  compare_command->add_option("b", compare.b, "result folder, or .unv/.uff")->required();
  compare_command->add_option("--out", compare.out_dir,
                              "output directory (compare.csv, mac.csv, compare.json)");
  compare_command->add_option("--tolerance", compare.tolerance, "node matching distance [m]")
      ->capture_default_str();
  compare_command->add_option("--node-set", compare.node_set, "match on this group of A's model");
  compare_command->add_option("--min-mac", compare.pairing.min_mac, "smallest MAC of a pair")
      ->capture_default_str();
  compare_command->add_flag("--keep-rigid", compare.keep_rigid, "also pair the rigid-body modes");
  compare_command->add_flag("-q,--quiet", compare.quiet, "no table on stdout");

  carbody::UpdateOptions update;
  CLI::App* update_command = app.add_subcommand(
      "update", "update model parameters to measured frequencies and mode shapes");
  update_command->add_option("model", update.model_path, "model file (.yaml)")->required();
  update_command->add_option("--targets", update.targets_path, "targets file (.yaml)")->required();
  update_command->add_option("--out", update.out_dir, "output directory (updated.yaml, ...)")
      ->required();
  update_command->add_flag("-q,--quiet", update.quiet, "no progress and no table");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*modes_option) solve.modes = modes;
    if (*fmin_option) solve.fmin_hz = fmin;
    // One policy for every subcommand's --out: checked before any work (`--out ""` included).
    for (const CLI::App* command : app.get_subcommands()) {
      const CLI::Option* out = command->get_option_no_throw("--out");
      if (out && out->count() > 0) carbody::check_output_directory(out->as<std::string>());
    }
    if (*fmax_option) solve.fmax_hz = fmax;
    if (*max_modes_option) solve.max_modes = max_modes;
    if (*solve_command) return carbody::run_solve(solve);
    if (*export_command) {
      if (*export_fmax_option) export_options.fmax_hz = export_fmax;
      if (*export_modes_option) export_options.n_modes = export_modes;
      for (int i = 0; i < argc; ++i)
        export_options.command += (i ? " " : "") + std::string(argv[i]);
      return carbody::run_export(export_options);
    }
    if (*quality_command) return carbody::run_quality(quality);
    if (*compare_command) return carbody::run_compare(compare);
    if (*update_command) return carbody::run_update(update);
    if (*dva_command) return carbody::dva::run_dva_job(dva);
    if (*ride_command) return carbody::ride::run_ride(ride);
    if (*reduce_command) {
      if (*reduce_fmax_option) reduce.fmax_hz = reduce_fmax;
      reduce.method = reduce_method == "craig-bampton" ? carbody::ReductionMethod::CraigBampton
                                                       : carbody::ReductionMethod::FreeInterface;
      reduce.formats = carbody::parse_formats(reduce_formats);
      return carbody::run_reduce(carbody::read_model(reduce_model_path, reduce_units), reduce);
    }
    if (*coach_command) {
      if (*coach_size_option) coach.element_size = coach_size;
      if (!*coach_params_option) {
        const std::string bundled = carbody::find_bundled_data_file(coach_params);
        std::string searched = "the working directory";
        for (const std::string& directory : carbody::bundled_data_directories())
          searched += ", " + directory;
        CARBODY_REQUIRE(!bundled.empty(), coach_params
                                              << ": bundled coach parameter file not found "
                                                 "(searched "
                                              << searched << "); pass --params FILE");
        coach_params = bundled;
      }
      coach.parameters_reference = coach_params;
      carbody::print_coach_summary(
          std::cout, carbody::generate_coach(carbody::read_coach_parameters(coach_params), coach));
      return 0;
    }
  } catch (const carbody::InputError& error) {
    std::cerr << "carbody: error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "carbody: failure: " << error.what() << "\n";
    return 3;
  }
  return 0;
}
