#pragma once
/// Outputs of `carbody solve`: DIR/modes.csv, DIR/summary.json and the table on stdout, from the
/// plain result SolveOutcome (core/modal_outcome.hpp).
/// Files are written atomically (core/atomic_file.hpp).
#include <carbody/core/modal_outcome.hpp>
#include <ostream>
#include <string>

namespace carbody {

// The writers below read only the plain result (core/modal_outcome.hpp, SolveOutcome).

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
