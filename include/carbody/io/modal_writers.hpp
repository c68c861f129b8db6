#pragma once
/// The output formats of `carbody solve --out DIR` (`--format a,b,…`; every one by default), as a
/// registry (core/output_registry.hpp), in the order they are written:
///  - `csv`: modes.csv (io/modal_output.hpp, write_modes_csv);
///  - `quality`: quality.json, the mesh-quality report (quality/quality_output.hpp);
///  - `vtk`: modes.vtu, modes_anim/, modes.pvd and open_in_paraview.py (io/vtk_writer.hpp);
///  - `unv`: modes.unv, the modes as Universal File Format datasets (io/uff.hpp).
/// summary.json, the record of the run (status, certificate, timings), is not a format: the
/// pipeline writes it after the chosen ones (pipeline/solve_pipeline.hpp, write_solve_outputs).
#include <carbody/core/output_registry.hpp>
#include <carbody/io/modal_output.hpp>
#include <carbody/model/model.hpp>
#include <carbody/quality/quality_report.hpp>

namespace carbody {

/// What the writers of a solve read.
struct SolveResults {
  const Model& model;
  const SolveOutcome& outcome;
  /// The model's mesh quality (pipeline/solve_pipeline.hpp, check_model_quality): quality.json
  /// and the quality arrays of modes.vtu.
  const quality::QualityReport& quality;
};

/// The registry of the solve's writers, listed above.
const OutputRegistry<SolveResults>& solve_writers();

}  // namespace carbody
