#include <carbody/core/atomic_file.hpp>
#include <carbody/core/json_file.hpp>
#include <carbody/core/process_memory.hpp>
#include <carbody/io/modal_output.hpp>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace carbody {

namespace {
const char* kDirections[6] = {"x", "y", "z", "rx", "ry", "rz"};
}

void write_modes_csv(std::ostream& out, const SolveOutcome& outcome) {
  out << "mode,frequency_hz,omega2,generalized_mass";
  for (const char* prefix : {"participation_", "effective_mass_", "cumulative_fraction_"}) {
    for (const char* d : kDirections) out << "," << prefix << d;
  }
  out << ",relative_residual,label,label_fraction,rigid_fraction,beam_fraction,equipment_"
         "fraction,secondary_label,"
         "secondary_fraction";
  for (const char* name : shape_component_names()) out << ",fraction_" << name;
  out << "\n";
  out << std::setprecision(10);
  const ModalResult& r = outcome.modal;
  const ParticipationTable& p = outcome.participation;
  for (int i = 0; i < r.n_modes(); ++i) {
    out << i + 1 << "," << frequency_hz(r.omega2(i)) << "," << r.omega2(i) << ","
        << p.generalized_mass(i);
    for (const Eigen::MatrixXd* table : {&p.factors, &p.effective_mass, &p.cumulative_fraction}) {
      for (int j = 0; j < 6; ++j) out << "," << (*table)(i, j);
    }
    out << "," << (i < r.relative_residual.size() ? r.relative_residual(i) : NAN);
    if (i < static_cast<int>(outcome.labels.size())) {
      const ModeLabel& l = outcome.labels[i];
      out << ",\"" << l.label << "\"," << l.fraction << "," << l.rigid_fraction << ","
          << l.beam_fraction << "," << l.equipment_fraction << ",\"" << l.secondary_label << "\","
          << l.secondary_fraction;
      for (double c : l.components) out << "," << c;
    } else {
      out << ",,,,,,,";
      for (int j = 0; j < kNumShapeComponents; ++j) out << ",";
    }
    out << "\n";
  }
}

void write_modes_csv(const std::string& path, const SolveOutcome& outcome) {
  write_file_atomically(path, [&](std::ostream& out) { write_modes_csv(out, outcome); });
}

namespace {

nlohmann::json summary_json(const SolveOutcome& o) {
  using nlohmann::json;
  json j;
  j["model_file"] = o.model_file;
  j["units"] = {{"input", o.input_units}, {"results", "SI"}};
  j["status"] = to_string(o.status);
  j["message"] = o.message;
  j["modes_found"] = o.modal.n_modes();
  j["sturm_count"] = o.modal.sturm_count;
  j["sturm_shift_hz"] = frequency_hz(o.modal.sturm_shift_omega2);
  j["band_capped"] = o.modal.capped;
  // The request as read (before the default band applies) and the certificate's Sturm counts.
  const ModalRequest& solved = o.modal.request;
  auto optional_number = [](const auto& value) { return value ? json(*value) : json(nullptr); };
  j["request"] = {{"asked", o.request.asks() ? describe(o.request) : "nothing"},
                  {"solved", describe(solved)},
                  {"n_modes", optional_number(solved.n_modes)},
                  {"f_low_hz", optional_number(solved.f_low_hz)},
                  {"f_high_hz", optional_number(solved.f_high_hz)},
                  {"max_modes", solved.max_modes},
                  {"source", {{"kind", solved.source.kind}, {"where", solved.source.where}}}};
  json certificate = json::array();
  for (const CertificatePoint& point : o.modal.certificate) {
    certificate.push_back({{"at", point.what},
                           {"frequency_hz", frequency_hz(point.omega2)},
                           {"omega2", point.omega2},
                           {"sturm_count", point.count}});
  }
  j["certificate"] = certificate;
  j["fmax_hz"] = optional_number(solved.f_high_hz);
  j["max_modes"] = solved.n_modes.value_or(solved.max_modes);
  j["max_residual"] = o.modal.max_residual;
  j["max_orthogonality_error"] = o.modal.max_orthogonality_error;
  j["max_shift_invert_residual"] = o.modal.max_shift_invert_residual;
  j["solver_status"] = to_string(o.modal.status);
  j["solver_message"] = o.modal.message;
  j["shift_hz"] = -frequency_hz(-o.modal.shift_omega2);
  j["n_attempts"] = o.modal.n_attempts;
  j["n_operator_applications"] = o.modal.n_operator_applications;
  j["eigensolver"] = o.modal.eigensolver;
  // Spectrum slices (one entry for a single shift): boundaries, shift, counts, runs and timings.
  json slices = json::array();
  for (const ModalSlice& slice : o.modal.slices) {
    auto signed_hz = [](double omega2) {
      return omega2 < 0.0 ? -frequency_hz(-omega2) : frequency_hz(omega2);
    };
    slices.push_back({{"lower_hz", signed_hz(slice.lower_omega2)},
                      {"upper_hz", signed_hz(slice.upper_omega2)},
                      {"shift_hz", signed_hz(slice.shift_omega2)},
                      {"factorization", slice.factorization},
                      {"sturm_lower", slice.sturm_lower},
                      {"sturm_upper", slice.sturm_upper},
                      {"modes", slice.n_modes},
                      {"runs", slice.n_runs},
                      {"requested", slice.n_requested},
                      {"solves", slice.n_solves},
                      {"factorize_s", slice.factorize_seconds},
                      {"lanczos_s", slice.lanczos_seconds}});
  }
  j["slices"] = slices;
  j["peak_rss_gb"] = peak_rss_gb();
  j["backend"] = o.backend;
  if (!o.ranks.empty()) {
    json ranks = json::array();
    double total_rss = 0.0, total_factor = 0.0;
    for (std::size_t r = 0; r < o.ranks.size(); ++r) {
      json rank_timings = json::object();
      for (const auto& [phase, seconds] : o.ranks[r].timings) rank_timings[phase] = seconds;
      ranks.push_back({{"rank", r},
                       {"rows", o.ranks[r].rows},
                       {"factor_entries", o.ranks[r].factor.entries},
                       {"factor_estimated_mb", o.ranks[r].factor.estimated_mb},
                       {"factor_used_mb", o.ranks[r].factor.used_mb},
                       {"peak_rss_gb", o.ranks[r].peak_rss_gb},
                       {"timings", rank_timings}});
      total_rss += o.ranks[r].peak_rss_gb;
      total_factor += o.ranks[r].factor.entries;
    }
    j["ranks"] = ranks;
    j["total_peak_rss_gb"] = total_rss;
    j["total_factor_entries"] = total_factor;
  }
  j["rigid_modes"] = {{"expected", o.rigid.expected},
                      {"found", o.rigid.found},
                      {"ok", o.rigid.ok},
                      {"threshold_hz", o.rigid.threshold_hz},
                      {"diagnosis", o.rigid.diagnosis}};
  j["total_mass"] = o.mass.mass;
  j["center_of_mass"] = {o.mass.center_of_mass.x(), o.mass.center_of_mass.y(),
                         o.mass.center_of_mass.z()};
  json inertia = json::array();
  for (int r = 0; r < 3; ++r)
    inertia.push_back({o.mass.inertia(r, 0), o.mass.inertia(r, 1), o.mass.inertia(r, 2)});
  j["inertia_tensor"] = inertia;
  j["mass_scheme"] = mass_scheme_name(o.mass_scheme);
  j["n_nodes"] = o.n_nodes;
  j["n_dofs"] = o.n_equations;
  j["n_fixed_dofs"] = o.n_fixed_dofs;
  j["n_dependent_dofs"] = o.n_dependent_dofs;
  j["n_inactive_dofs"] = o.n_inactive_dofs;
  j["n_mass_floor_dofs"] = o.n_mass_floor_dofs;
  json labels = json::array();
  for (const auto& l : o.labels) {
    json entry = {{"label", l.label}, {"fraction", l.fraction}};
    if (!l.secondary_label.empty())
      entry["secondary"] = {{"label", l.secondary_label}, {"fraction", l.secondary_fraction}};
    labels.push_back(entry);
  }
  j["labels"] = labels;
  json frequencies = json::array();
  for (int i = 0; i < o.modal.n_modes(); ++i)
    frequencies.push_back(frequency_hz(o.modal.omega2(i)));
  j["frequencies_hz"] = frequencies;
  json timings = json::object();
  for (const auto& [phase, seconds] : o.timings) timings[phase] = seconds;
  j["timings"] = timings;
  j["warnings"] = o.warnings;
  j["reader_notes"] = o.reader_notes;
  return j;
}

}  // namespace

void write_summary_json(const std::string& path, const SolveOutcome& outcome) {
  write_json_file(path, summary_json(outcome));
}

std::string summary_json_text(const SolveOutcome& outcome) {
  return json_text(summary_json(outcome));
}

void print_mode_table(std::ostream& out, const SolveOutcome& o) {
  constexpr int kShapeWidth = 56;  // "local: end_wall_front (0.25) + diagonal distortion (0.22)"
  const ModalResult& r = o.modal;
  const MassProperties& m = o.mass;
  out << "carbody normal modes: " << o.model_file << " (input units " << o.input_units
      << ", results in SI)\n";
  out << "  nodes " << o.n_nodes << ", equations " << o.n_equations << ", total mass " << std::fixed
      << std::setprecision(3) << m.mass << " kg, centre of mass (" << m.center_of_mass.x() << ", "
      << m.center_of_mass.y() << ", " << m.center_of_mass.z() << ") m\n";
  out << "  " << r.n_modes() << " modes: " << describe(r.request) << " (" << r.request.source.where
      << ")" << (r.capped ? ", capped by max_modes" : "") << "; Sturm count " << r.sturm_count
      << "; rigid modes " << o.rigid.found << " (expected " << o.rigid.expected << ")\n\n";
  out << "  mode  frequency [Hz]  " << std::left << std::setw(kShapeWidth)
      << "shape (energy fraction)" << std::right
      << "  eff. mass fraction x      y      z   residual\n";
  for (int i = 0; i < r.n_modes(); ++i) {
    const double fraction_x =
        o.participation.reference(0) > 0
            ? o.participation.effective_mass(i, 0) / o.participation.reference(0)
            : 0;
    const double fraction_y =
        o.participation.reference(1) > 0
            ? o.participation.effective_mass(i, 1) / o.participation.reference(1)
            : 0;
    const double fraction_z =
        o.participation.reference(2) > 0
            ? o.participation.effective_mass(i, 2) / o.participation.reference(2)
            : 0;
    const std::string shape =
        i < static_cast<int>(o.labels.size()) ? o.labels[i].text() : std::string();
    out << "  " << std::setw(4) << i + 1 << "  " << std::setw(14) << std::setprecision(4)
        << frequency_hz(r.omega2(i)) << "  " << std::left << std::setw(kShapeWidth) << shape
        << std::right << " " << std::setw(20) << std::setprecision(4) << fraction_x << " "
        << std::setw(6) << fraction_y << " " << std::setw(6) << fraction_z << "   "
        << std::scientific << std::setprecision(1)
        << (i < r.relative_residual.size() ? r.relative_residual(i) : NAN) << std::fixed << "\n";
  }
  out << "\n  status: " << to_string(o.status) << (o.message.empty() ? "" : " - " + o.message)
      << "\n";
  out.unsetf(std::ios::floatfield);
}

}  // namespace carbody
