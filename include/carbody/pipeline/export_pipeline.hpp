#pragma once
/// The `export` job: read a model, write it as a solver deck (today: CalculiX .inp,
/// io/inp_writer.hpp), print every approximation to stderr. The deck's *FREQUENCY asks what the
/// model's request asks (core/modal_request.hpp): N lowest → N; a band → the Sturm count of the
/// EXPORTED model (read back with io/inp_reader.hpp) in the band, one MUMPS factorisation of
/// K − (2πf)²M per band end (solver/sturm_count.hpp), with the lower end as *FREQUENCY's lower
/// frequency. --modes N or --fmax F (no --modes: the count below F) replace the model's request.
#include <optional>
#include <string>

namespace carbody {

struct ExportOptions {
  std::string model_path;
  std::string units = "SI";       ///< unit system of a .inp/.bdf input deck
  std::string format = "inp";     ///< only "inp"
  std::string out_path;           ///< the deck to write
  std::optional<double> fmax_hz;  ///< band [Hz]: gives the default number of modes
  std::optional<int> n_modes;     ///< *FREQUENCY number of modes (default: from the request)
  std::string command;            ///< command line, written as a comment
  bool quiet = false;
};

/// Returns the exit code (0; 3 when the Sturm count fails); throws InputError for bad input.
int run_export(const ExportOptions& options);

}  // namespace carbody
