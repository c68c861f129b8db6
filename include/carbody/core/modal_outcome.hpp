#pragma once
/// The result of `carbody solve` as plain data: what the writers (io/modal_output.hpp,
/// io/modal_writers.hpp), the Python bindings and the jobs built on a solve read. The pipeline
/// (pipeline/solve_pipeline.hpp, solve_model) fills it; nothing in it refers to the DOF map, the
/// matrices or the post-processing that produced it.
#include <carbody/core/modal_result.hpp>
#include <carbody/core/mode_quantities.hpp>
#include <carbody/core/types.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace carbody {

/// How a solve ended. Every status but Ok is a numerical failure (CLI exit code 3).
enum class SolveStatus {
  Ok,                   ///< modes certified, rigid-mode check passed
  SturmMismatch,        ///< ModalStatus::SturmMismatch
  NotConverged,         ///< ModalStatus::NotConverged
  FactorizationFailed,  ///< ModalStatus::FactorizationFailed
  RigidModeMismatch,    ///< more near-zero modes than rigid-body motions (a mechanism)
};
/// "ok", "sturm_mismatch", "not_converged", "factorization_failed", "rigid_mode_mismatch": the
/// spelling of summary.json's "status" and of the CLI's messages.
const char* to_string(SolveStatus status);
/// Writes to_string(status).
inline std::ostream& operator<<(std::ostream& out, SolveStatus status) {
  return out << to_string(status);
}
/// The solve status of a solver status that is not Converged; Ok for Converged.
SolveStatus solve_status(ModalStatus status);

/// What one MPI rank of a distributed solve held (summary.json "ranks").
struct RankUsage {
  long rows = 0;                   ///< equations (PETSc rows) the rank owns
  ModalResult::RankFactor factor;  ///< the eigensolver's MUMPS factor on the rank
  double peak_rss_gb = 0.0;        ///< the rank's peak resident memory [GB]
  /// The rank's own phases [s] up to the end of post-processing (SolveOutcome::timings' names;
  /// the output is rank 0's).
  std::vector<std::pair<std::string, double>> timings;
};

/// Everything a solve produced, for the writers.
struct SolveOutcome {
  std::string model_file;
  std::string input_units = "SI";         ///< unit system of the input file (results are SI)
  std::vector<std::string> reader_notes;  ///< the reader's notes (Model::notes)
  SolveStatus status = SolveStatus::Ok;
  std::string message;  ///< diagnosis for a failing status
  /// The solver's result: eigenvalues, residuals, certificate, slices, timings. Its reduced
  /// eigenvectors `modal.modes` are empty once the shapes are expanded into `nodal_modes` (both
  /// at once would double the memory of the modes: ~2 GB each at 3.7M equations).
  ModalResult modal;
  /// The mode shapes at every node, 6·n_nodes × n_modes: rows node-major (row 6·node + d, d = UX
  /// UY UZ RX RY RZ in global axes [m, rad]), one column per mode, mass-normalised (φᵀMφ = 1), as
  /// DofMap::expand gives them (constrained and dependent DOFs included).
  Eigen::MatrixXd nodal_modes;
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
  bool ok() const { return status == SolveStatus::Ok; }
  int n_modes() const { return modal.n_modes(); }
  /// Mode `mode`'s displacement [m] or rotation [rad] of DOF `dof` (0–5) at node `node`.
  double nodal(int node, int dof, int mode) const {
    return nodal_modes(kDofsPerNode * node + dof, mode);
  }
};

}  // namespace carbody
