/// `carbody export` (see export_pipeline.hpp).
#include <carbody/assembly/assembler.hpp>
#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/error.hpp>
#include <carbody/dof/dof_map.hpp>
#include <carbody/io/inp_reader.hpp>
#include <carbody/io/inp_writer.hpp>
#include <carbody/pipeline/export_pipeline.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <iostream>
#include <optional>

namespace carbody {

int run_export(const ExportOptions& options) {
  CARBODY_REQUIRE(options.format == "inp",
                  "export: --format " << options.format << " is not supported (inp)");
  CARBODY_REQUIRE(!options.out_path.empty(), "export: --out FILE is required");
  CARBODY_REQUIRE(!options.n_modes || *options.n_modes > 0, "export: --modes must be > 0");
  CARBODY_REQUIRE(!options.fmax_hz || *options.fmax_hz > 0.0, "export: --fmax must be > 0");
  const Model model = read_model(options.model_path, options.units);
  // The deck asks what the model asks (core/modal_request.hpp), so that `carbody solve` on it
  // reproduces the model's modes: a count stays a count; a band becomes the number of modes in it,
  // counted on the exported model (*FREQUENCY has no upper frequency, see inp_writer.hpp), with
  // its lower end. --modes and --fmax replace the model's request.
  const ModalRequest request = model.analysis.request.resolved();
  InpExportOptions deck;
  deck.command = options.command;
  std::optional<double> band_top, band_bottom;
  std::optional<int> count_cap;
  if (options.n_modes) {
    deck.n_modes = *options.n_modes;
    deck.fmax_hz = options.fmax_hz.value_or(0.0);
  } else if (options.fmax_hz) {
    band_top = options.fmax_hz;
  } else {
    band_top = request.f_high_hz;
    band_bottom = request.f_low_hz;
    count_cap = request.n_modes ? *request.n_modes : request.max_modes;
    deck.n_modes = request.n_modes.value_or(request.max_modes);
    deck.fmin_hz = request.f_low_hz.value_or(0.0);
  }
  std::vector<std::string> notes = write_inp_file(model, options.out_path, deck);
  if (band_top) {
    // The modes of the deck as written, in the band: counts on the model carbody reads back.
    const Model exported = read_inp(options.out_path);
    const DofMap dofs(exported, active_dofs(exported));
    const AssembledSystem system = assemble(exported, dofs, exported.analysis.mass);
    auto count_below = [&](double f_hz, int& count) {
      const double omega = 2.0 * kPi * f_hz;
      const SturmCountResult result = sturm_count(system.K, system.M, omega * omega);
      if (!result.ok) {
        std::cerr << "carbody export: Sturm count at " << f_hz << " Hz failed: " << result.message
                  << "\n";
        return false;
      }
      count = result.negative_pivots;
      return true;
    };
    int top = 0, bottom = 0;
    if (!count_below(*band_top, top) || (band_bottom && !count_below(*band_bottom, bottom)))
      return 3;
    int in_band = top - bottom;
    if (count_cap) in_band = std::min(in_band, *count_cap);
    deck.n_modes = std::max(1, in_band);
    deck.fmax_hz = *band_top;
    notes = write_inp_file(model, options.out_path, deck);
  }
  for (const std::string& note : notes)
    std::cerr << "carbody export: approximation: " << note << "\n";
  if (!options.quiet) {
    std::cerr << "carbody export: wrote " << options.out_path << " (" << model.mesh.n_nodes()
              << " nodes, " << model.mesh.n_cells() << " shell/beam elements, *FREQUENCY "
              << deck.n_modes << " modes"
              << (band_top ? " = Sturm count of the exported model in the band" : "") << "; "
              << (notes.empty() ? "exact" : std::to_string(notes.size()) + " approximation(s)")
              << ")\n";
  }
  return 0;
}

}  // namespace carbody
