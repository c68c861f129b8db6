#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/core/types.hpp>
#include <carbody/dva/absorber_tuning.hpp>
#include <carbody/dva/dva_study.hpp>
#include <cmath>
#include <cstdio>
#include <limits>

namespace carbody::dva {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The bare body plus one item, sharing the body data of a study.
class StudyContext {
 public:
  StudyContext(const FreeFreeBeam& beam, double body_damping_ratio, const StudySettings& settings)
      : m_beam(beam),
        m_body_damping(body_damping_ratio),
        m_basis(beam_modes(settings.rigid_modes, settings.n_bending)) {}

  BeamAbsorberSystem system(const std::vector<Absorber>& items) const {
    return BeamAbsorberSystem(m_beam, m_body_damping, m_basis, items);
  }

  const FreeFreeBeam& beam() const { return m_beam; }

  /// µ = (m/M) Y_1(x)² (Eqs. 46–47).
  double effective_ratio(double mass, double position) const {
    const double shape = m_beam.bending_shape(1, position);
    return mass / m_beam.mass() * shape * shape;
  }

  /// Eq. 47 tuning and Den Hartog damping of an item at x.
  Absorber tuned(const std::string& name, double mass, double position) const {
    const double mu = effective_ratio(mass, position);
    return elastic_absorber(name, mass, position, optimum_tuning_ratio(mu) * m_beam.frequency_hz(1),
                            optimum_damping_ratio(mu));
  }

  double rigid_frequency(const std::string& name, double mass, double position) const {
    return body_bending_frequency(system({rigid_absorber(name, mass, position)}));
  }

  std::pair<double, double> branches(const Absorber& item) const {
    return coupled_branches(system({item}), 0);
  }

 private:
  FreeFreeBeam m_beam;
  double m_body_damping;
  std::vector<BeamMode> m_basis;
};

std::string ratio_column(const char* prefix, double ratio) {
  char text[32];
  std::snprintf(text, sizeof text, "%s%.2f", prefix, ratio);
  return text;
}

/// What the sweeps of a parameter study share.
struct StudySweep {
  const StudyContext& context;
  const FreeFreeBeam& beam;
  const StudyItem& item;
  const StudySettings& settings;
  double length;             ///< of the car body [m]
  double f1;                 ///< its first bending frequency [Hz]
  double bare;               ///< the bare body's bending frequency in the study's basis [Hz]
  bool elastic;              ///< the item has a specified suspension
  double force_position;     ///< FRF force point [m]
  double response_position;  ///< FRF response point [m]
  double band_low;           ///< FRF band [Hz]
  double band_high;

  /// The item on its specified suspension, with `mass` at `position`.
  Absorber specified(double mass, double position) const {
    return elastic_absorber(item.name, mass, position, *item.suspension_frequency_hz,
                            item.damping_ratio);
  }
  /// |receptance| between the FRF points, times the reference stiffness.
  double amplification(const BeamAbsorberSystem& system, double frequency_hz) const {
    return std::abs(
               system.receptance(2.0 * kPi * frequency_hz, force_position, response_position)) *
           system.reference_stiffness();
  }
  /// Eq. 46 generalised: bending-1 modal response to a bending-1 modal force, times EIβ₁⁴L.
  double modal_amplification(const BeamAbsorberSystem& system, double frequency_hz) const {
    const int bending = system.bending_dof(1);
    Eigen::VectorXd load = Eigen::VectorXd::Zero(system.n_dofs());
    load(bending) = 1.0;
    return std::abs(system.response(2.0 * kPi * frequency_hz, load)(bending)) *
           system.reference_stiffness();
  }
};

void mass_sweep(const StudySweep& s, DvaStudy& study) {
  // Mass: m from 0.005 M to 0.2 M (u = m/M), at the item's position.
  study.mass.columns = {"mass",          "mass_ratio",       "effective_ratio",   "bare_hz",
                        "rigid_hz",      "specified_low_hz", "specified_high_hz", "tuned_low_hz",
                        "tuned_high_hz", "f_opt_hz"};
  for (int i = 1; i <= 40; ++i) {
    const double mass = 0.2 * s.beam.mass() * i / 40.0;
    const double mu = s.context.effective_ratio(mass, s.item.position);
    const auto tuned = s.context.branches(s.context.tuned(s.item.name, mass, s.item.position));
    const auto as_specified =
        s.elastic ? s.context.branches(s.specified(mass, s.item.position)) : std::pair{kNaN, kNaN};
    study.mass.rows.push_back({mass, mass / s.beam.mass(), mu, s.bare,
                               s.context.rigid_frequency(s.item.name, mass, s.item.position),
                               as_specified.first, as_specified.second, tuned.first, tuned.second,
                               optimum_tuning_ratio(mu) * s.f1});
  }
}

void suspension_sweep(const StudySweep& s, double rigid, double damping_ratio, DvaStudy& study) {
  // Suspension frequency: f_s / f_1 from 0.1 to 2.5 (below bending 2, λ₂²/λ₁² = 2.76).
  study.suspension.columns = {"fs_ratio", "fs_hz", "bare_hz", "rigid_hz", "low_hz", "high_hz"};
  for (int i = 10; i <= 250; ++i) {
    const double ratio = i / 100.0;
    const auto branches = s.context.branches(
        elastic_absorber(s.item.name, s.item.mass, s.item.position, ratio * s.f1, damping_ratio));
    study.suspension.rows.push_back(
        {ratio, ratio * s.f1, s.bare, rigid, branches.first, branches.second});
  }
}

void damping_sweep(const StudySweep& s, DvaStudy& study) {
  // Damping: ζ from 0 to 0.5 at the optimum tuning f_opt (Eq. 47).
  const double mu_item = s.context.effective_ratio(s.item.mass, s.item.position);
  const double f_opt_hz = optimum_tuning_ratio(mu_item) * s.f1;
  const double zeta_opt = optimum_damping_ratio(mu_item);
  study.damping.columns = {"zeta",
                           "zeta_opt",
                           "f_opt_hz",
                           "peak_amplification",
                           "low_peak_hz",
                           "low_peak_amplification",
                           "high_peak_hz",
                           "high_peak_amplification",
                           "mode1_hz",
                           "mode1_zeta",
                           "mode2_hz",
                           "mode2_zeta",
                           "modal_peak_amplification",
                           "modal_low_peak_amplification",
                           "modal_high_peak_amplification"};
  for (int i = 0; i <= 100; ++i) {
    const double zeta = 0.005 * i;
    const BeamAbsorberSystem system = s.context.system(
        {elastic_absorber(s.item.name, s.item.mass, s.item.position, f_opt_hz, zeta)});
    const auto peaks = find_peaks([&](double f) { return s.amplification(system, f); }, s.band_low,
                                  s.band_high, s.settings.frf_points);
    double highest = kNaN;
    for (const auto& peak : peaks)
      highest = std::isnan(highest) ? peak.second : std::max(highest, peak.second);
    const auto modal_peaks = find_peaks([&](double f) { return s.modal_amplification(system, f); },
                                        s.band_low, s.band_high, s.settings.frf_points);
    double modal_highest = kNaN;
    for (const auto& peak : modal_peaks)
      modal_highest =
          std::isnan(modal_highest) ? peak.second : std::max(modal_highest, peak.second);
    const std::vector<DampedMode> damped = system.damped_modes();
    const DampedMode none{kNaN, kNaN};
    const DampedMode first = damped.size() > 0 ? damped[0] : none;
    const DampedMode second = damped.size() > 1 ? damped[1] : none;
    study.damping.rows.push_back(
        {zeta, zeta_opt, f_opt_hz, highest, peaks.empty() ? kNaN : peaks.front().first,
         peaks.empty() ? kNaN : peaks.front().second, peaks.empty() ? kNaN : peaks.back().first,
         peaks.empty() ? kNaN : peaks.back().second, first.frequency_hz, first.damping_ratio,
         second.frequency_hz, second.damping_ratio, modal_highest,
         modal_peaks.empty() ? kNaN : modal_peaks.front().second,
         modal_peaks.empty() ? kNaN : modal_peaks.back().second});
  }
}

void position_sweep(const StudySweep& s, DvaStudy& study) {
  // Position: x from 0 to L.
  study.position.columns = {"x",
                            "x_over_L",
                            "shape_value",
                            "effective_ratio",
                            "f_opt_hz",
                            "zeta_opt",
                            "rigid_hz",
                            "specified_low_hz",
                            "specified_high_hz",
                            "tuned_low_hz",
                            "tuned_high_hz"};
  for (int i = 0; i <= 100; ++i) {
    const double x = s.length * i / 100.0;
    const double mu = s.context.effective_ratio(s.item.mass, x);
    const auto tuned = s.context.branches(s.context.tuned(s.item.name, s.item.mass, x));
    const auto as_specified =
        s.elastic ? s.context.branches(s.specified(s.item.mass, x)) : std::pair{kNaN, kNaN};
    study.position.rows.push_back(
        {x, x / s.length, s.beam.bending_shape(1, x), mu, optimum_tuning_ratio(mu) * s.f1,
         optimum_damping_ratio(mu), s.context.rigid_frequency(s.item.name, s.item.mass, x),
         as_specified.first, as_specified.second, tuned.first, tuned.second});
  }
}

void frf_table(const StudySweep& s, double damping_ratio, DvaStudy& study) {
  // FRF (transmissibility analogue of Fig. 11a): bare, rigid, as specified, tuned, and several f_s.
  std::vector<BeamAbsorberSystem> cases;
  study.frf.columns = {"frequency_hz", "g", "bare", "rigid"};
  cases.push_back(s.context.system({}));
  cases.push_back(s.context.system({rigid_absorber(s.item.name, s.item.mass, s.item.position)}));
  if (s.elastic) {
    study.frf.columns.push_back("specified");
    cases.push_back(s.context.system({s.specified(s.item.mass, s.item.position)}));
  }
  study.frf.columns.push_back("tuned");
  cases.push_back(s.context.system({s.context.tuned(s.item.name, s.item.mass, s.item.position)}));
  for (const double ratio : {0.6, 0.8, 1.2, 1.5}) {
    study.frf.columns.push_back(ratio_column("fs_", ratio));
    cases.push_back(s.context.system({elastic_absorber(s.item.name, s.item.mass, s.item.position,
                                                       ratio * s.f1, damping_ratio)}));
  }
  study.frf.columns.push_back("bare_modal");
  study.frf.columns.push_back("tuned_modal");
  const BeamAbsorberSystem& bare_system = cases.front();
  const BeamAbsorberSystem tuned_system =
      s.context.system({s.context.tuned(s.item.name, s.item.mass, s.item.position)});
  for (int i = 0; i < s.settings.frf_points; ++i) {
    const double frequency =
        s.band_low + (s.band_high - s.band_low) * i / (s.settings.frf_points - 1);
    std::vector<double> row = {frequency, frequency / s.f1};
    for (const auto& system : cases) row.push_back(s.amplification(system, frequency));
    row.push_back(s.modal_amplification(bare_system, frequency));
    row.push_back(s.modal_amplification(tuned_system, frequency));
    study.frf.rows.push_back(std::move(row));
  }
}

}  // namespace

std::pair<double, double> coupled_branches(const BeamAbsorberSystem& system, int absorber_index) {
  const int bending = system.bending_dof(1);
  const int item = system.absorber_dof(absorber_index);
  CARBODY_REQUIRE(bending >= 0, "DVA: the car-body basis has no bending mode 1");
  CARBODY_REQUIRE(item >= 0,
                  "DVA: item " << absorber_index << " is rigid: it has no branches of its own");
  const CoupledModes modes = system.undamped_modes();
  std::vector<std::pair<double, int>> scored;  // (share, mode)
  for (int i = modes.n_rigid; i < static_cast<int>(modes.frequency_hz.size()); ++i) {
    scored.emplace_back(modes.energy_share(bending, i) + modes.energy_share(item, i), i);
  }
  CARBODY_REQUIRE(scored.size() >= 2, "DVA: fewer than two flexible coupled modes");
  std::partial_sort(scored.begin(), scored.begin() + 2, scored.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  const double first = modes.frequency_hz[scored[0].second];
  const double second = modes.frequency_hz[scored[1].second];
  return {std::min(first, second), std::max(first, second)};
}

double body_bending_frequency(const BeamAbsorberSystem& system) {
  const int bending = system.bending_dof(1);
  CARBODY_REQUIRE(bending >= 0, "DVA: the car-body basis has no bending mode 1");
  const CoupledModes modes = system.undamped_modes();
  double best_share = -1.0;
  double frequency = kNaN;
  for (int i = modes.n_rigid; i < static_cast<int>(modes.frequency_hz.size()); ++i) {
    if (modes.energy_share(bending, i) > best_share) {
      best_share = modes.energy_share(bending, i);
      frequency = modes.frequency_hz[i];
    }
  }
  return frequency;
}

std::vector<std::pair<double, double>> find_peaks(const std::function<double(double)>& curve,
                                                  double low, double high, int n_samples) {
  CARBODY_REQUIRE(n_samples >= 3 && high > low, "DVA: peak search needs a band with >= 3 samples");
  std::vector<double> x(n_samples), y(n_samples);
  for (int i = 0; i < n_samples; ++i) {
    x[i] = low + (high - low) * i / (n_samples - 1);
    y[i] = curve(x[i]);
  }
  std::vector<std::pair<double, double>> peaks;
  const double inverse_golden = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 1; i + 1 < n_samples; ++i) {
    if (!(y[i] > y[i - 1] && y[i] >= y[i + 1])) continue;
    // Golden-section search on the bracket [x_{i−1}, x_{i+1}] that contains the sampled maximum.
    double a = x[i - 1], b = x[i + 1];
    double c = b - inverse_golden * (b - a), d = a + inverse_golden * (b - a);
    double fc = curve(c), fd = curve(d);
    while (b - a > 1e-10 * std::abs(x[i])) {
      if (fc > fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - inverse_golden * (b - a);
        fc = curve(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + inverse_golden * (b - a);
        fd = curve(d);
      }
    }
    const double at = 0.5 * (a + b);
    peaks.emplace_back(at, std::max(curve(at), y[i]));
  }
  return peaks;
}

DvaStudy run_parameter_study(const FreeFreeBeam& beam, double body_damping_ratio,
                             const StudyItem& item, const StudySettings& settings) {
  CARBODY_REQUIRE(item.mass > 0.0, "DVA study: item '" << item.name << "' needs a mass > 0 kg");
  CARBODY_REQUIRE(item.position >= 0.0 && item.position <= beam.length(),
                  "DVA study: item '" << item.name << "' position is outside the car body");
  CARBODY_REQUIRE(settings.frf_points >= 3 && settings.frf_max_ratio > settings.frf_min_ratio &&
                      settings.frf_min_ratio > 0.0,
                  "DVA study: FRF band must be 0 < min < max with >= 3 points");
  const StudyContext context(beam, body_damping_ratio, settings);
  const double length = beam.length();
  const double f1 = beam.frequency_hz(1);
  const double bare = body_bending_frequency(context.system({}));
  DvaStudy study;
  study.item_name = item.name;
  study.force_position = settings.force_position < 0.0 ? 0.5 * length : settings.force_position;
  study.response_position =
      settings.response_position < 0.0 ? 0.5 * length : settings.response_position;
  CARBODY_REQUIRE(
      study.force_position <= length && study.response_position <= length,
      "DVA study: FRF force/response points must lie on the car body [0, " << length << "] m");
  const bool elastic = item.suspension_frequency_hz.has_value();
  const StudySweep sweep{context,
                         beam,
                         item,
                         settings,
                         length,
                         f1,
                         bare,
                         elastic,
                         study.force_position,
                         study.response_position,
                         settings.frf_min_ratio * f1,
                         settings.frf_max_ratio * f1};
  mass_sweep(sweep, study);
  const double rigid = context.rigid_frequency(item.name, item.mass, item.position);
  const double damping_ratio =
      elastic ? item.damping_ratio
              : optimum_damping_ratio(context.effective_ratio(item.mass, item.position));
  suspension_sweep(sweep, rigid, damping_ratio, study);
  damping_sweep(sweep, study);
  position_sweep(sweep, study);
  frf_table(sweep, damping_ratio, study);
  return study;
}

}  // namespace carbody::dva
