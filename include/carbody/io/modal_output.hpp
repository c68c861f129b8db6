#pragma once
/// Outputs of `carbody solve`: DIR/modes.csv, DIR/summary.json and the table on stdout.
/// Files are written atomically (core/atomic_file.hpp).
#include <carbody/core/modal_result.hpp>
#include <carbody/dof/dof_map.hpp>
#include <carbody/post/mass_properties.hpp>
#include <carbody/post/modal_quantities.hpp>
#include <carbody/post/mode_labels.hpp>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace carbody {

/// What one MPI rank of a distributed solve held (summary.json "ranks").
struct RankUsage {
  long rows = 0;                   ///< equations (PETSc rows) the rank owns
  ModalResult::RankFactor factor;  ///< the eigensolver's MUMPS factor on the rank
  double peak_rss_gb = 0.0;        ///< the rank's peak resident memory
  /// The rank's own phases [s] up to the end of post-processing (SolveOutcome::timings' names;
  /// the output is rank 0's).
  std::vector<std::pair<std::string, double>> timings;
};

/// Everything a solve produced, for the writers.
struct SolveOutcome {
  std::string model_file;
  std::string input_units = "SI";         ///< unit system of the input file (results are SI)
  std::vector<std::string> reader_notes;  ///< the reader's notes (Model::notes)
  std::string status;   ///< "ok" or the failing check (solver status, rigid_mode_mismatch)
  std::string message;  ///< diagnosis for a failing status
  ModalResult modal;    ///< modes in the reduced equations of `dofs`
  std::shared_ptr<const DofMap> dofs;  ///< expands reduced modes to nodes (DofMap::expand)
  ParticipationTable participation;
  std::vector<ModeLabel> labels;  ///< one per mode (post/mode_labels.hpp)
  RigidModeCheck rigid;
  MassProperties mass;
  MassScheme mass_scheme = MassScheme::Consistent;
  ModalRequest request;  ///< the request as read (source: card, key or CLI); modal.request resolved
  int n_nodes = 0;
  int n_equations = 0;
  int n_fixed_dofs = 0;
  int n_dependent_dofs = 0;
  int n_inactive_dofs = 0;
  int n_mass_floor_dofs = 0;
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, double>> timings;  ///< phase → seconds, in order
  std::string backend = "serial";  ///< "serial" or "slepc" (pipeline/solve_pipeline.hpp)
  std::vector<RankUsage> ranks;    ///< per rank of a distributed solve (empty: serial)
  bool ok() const { return status == "ok"; }
};

/// modes.csv: per mode its frequency, ω², generalised mass, participation factors, effective masses
/// and their cumulative fractions (x y z rx ry rz), the relative residual and the shape label with
/// its energy fractions (post/mode_labels.hpp); 10 significant digits.
void write_modes_csv(std::ostream& out, const SolveOutcome& outcome);
/// The same into `path`, atomically.
void write_modes_csv(const std::string& path, const SolveOutcome& outcome);
/// DIR/summary.json: status, the request as read and as solved, the certificate (Sturm counts at
/// each certificate point), residuals, rigid-mode check, mass properties, labels, timings.
void write_summary_json(const std::string& path, const SolveOutcome& outcome);
/// The JSON text write_summary_json writes (for the Python bindings' certificate).
std::string summary_json_text(const SolveOutcome& outcome);
void print_mode_table(std::ostream& out, const SolveOutcome& outcome);

}  // namespace carbody
