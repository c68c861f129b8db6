#include <carbody/io/modal_writers.hpp>
#include <carbody/io/uff.hpp>
#include <carbody/io/vtk_writer.hpp>
#include <carbody/quality/quality_output.hpp>

namespace carbody {

const OutputRegistry<SolveResults>& solve_writers() {
  static const OutputRegistry<SolveResults> registry = {
      {"csv", ".csv", "modes.csv (frequencies, participation, effective masses, shape labels)",
       [](const SolveResults& results, OutputDirectory& directory) {
         directory.write("modes.csv",
                         [&](std::ostream& out) { write_modes_csv(out, results.outcome); });
       }},
      {"quality", ".json", "quality.json (the mesh-quality report)",
       [](const SolveResults& results, OutputDirectory& directory) {
         const std::string text = quality::quality_json_string(results.quality, 2);
         directory.write("quality.json", [&](std::ostream& out) { out << text << "\n"; });
       }},
      {"vtk", ".vtu", "modes.vtu, modes_anim/, modes.pvd and open_in_paraview.py (ParaView)",
       [](const SolveResults& results, OutputDirectory& directory) {
         // The VTK library writes by file name, each file through write_path_atomically.
         write_mode_files(directory.directory(), results.model, results.outcome, &results.quality);
         directory.record("modes.vtu");
       }},
      {"unv", ".unv", "modes.unv (Universal File Format datasets 164, 2411 and 55)",
       [](const SolveResults& results, OutputDirectory& directory) {
         write_uff_modes(directory.path("modes.unv"), results.model, results.outcome);
         directory.record("modes.unv");
       }},
  };
  return registry;
}

}  // namespace carbody
