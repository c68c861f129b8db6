#pragma once
/// Track spectra, ride indices and the speed sweep of `carbody ride` (docs/reference/RIDE.md, issue
/// 11).
///
/// Track: German vertical profile S_v(Ω) = A_v Ωc² / [(Ω² + Ωr²)(Ω² + Ωc²)] [m²/(rad/m)], taken as
/// one-sided in Ω; the temporal one-sided PSD in m²/Hz at speed v is G_η(f) = 2π S_v(2πf/v) / v.
/// Wavelengths 1–80 m only (outside: 0).
/// Floor acceleration PSD at x: G_a(f) = ω⁴ |o(x) H(ω) e(ω)|² G_η(f), e_j = e^{−iωτ_j},
/// τ_j = (x_j − x_1)/v (wheelset 1 leads; the sign does not change |·|).
/// Sperling (spectral form): Wz = [∫ (100 B_z)² · 2 G_a df]^0.15: the factor 2 turns the one-sided
/// PSD (∫G df = a_rms²) into the peak-amplitude convention of the single-harmonic form
/// Wz = 0.896 (a³ F(f)/f)^{1/10} (a peak [cm/s²]); checked in the unit test (agreement < 1 %).
/// Comfort: n_mv = 6 a_rms^{Wb}, vertical term of EN 12299 N_MV only, with P95 of the 5-s r.m.s.
/// replaced by the stationary r.m.s. of the Wb-weighted PSD (a Gaussian stationary response; the
/// lateral Wd terms are absent in a vertical model). This is an approximation of the standard.
/// Integration band: 0.5–40 Hz ∩ the wavelength band; trapezoidal rule on a 0.01 Hz grid.
#include <carbody/ride/ride_model.hpp>
#include <iosfwd>
#include <string>
#include <vector>

namespace carbody::ride {

/// German vertical profile spectrum (docs/reference/RIDE.md) at Ω [rad/m]; spectrum "german_low" |
/// "german_high".
double german_vertical_psd(const std::string& spectrum, double spatial_omega);

/// Temporal one-sided track PSD G_η(f) [m²/Hz] at speed v [m/s] (wavelengths 1–80 m).
double track_psd_hz(const std::string& spectrum, double speed, double frequency_hz);

/// DB/ORE Sperling weighting B_z(f) (docs/reference/RIDE.md).
double sperling_weight_vertical(double frequency_hz);
/// Vertical single-harmonic factor F(f) (docs/reference/RIDE.md).
double sperling_factor_vertical(double frequency_hz);
/// Single harmonic, peak a [m/s²] at f [Hz]: Wz = 0.896 (a_cm³ F(f)/f)^{1/10}.
double sperling_harmonic(double peak_acceleration, double frequency_hz);
/// Spectral Wz from a one-sided acceleration PSD G_a [(m/s²)²/Hz] sampled on frequencies f.
double sperling_spectral(const std::vector<double>& f, const std::vector<double>& psd);

/// |W_b(f)| of EN 12299 (band limits 0.4/100 Hz, transition 16 Hz, step 2.5/4 Hz, K = 0.4).
double en12299_wb(double frequency_hz);

/// √(∫ G df) by the trapezoidal rule, optionally weighted by |W(f)|².
double rms_from_psd(const std::vector<double>& f, const std::vector<double>& psd);

struct RidePoint {
  double speed_kmh = 0.0;
  std::string position;  ///< centre | bogie1 | bogie2
  double x = 0.0;
  double rms_acceleration = 0.0;  ///< unweighted, band [m/s²]
  double wz = 0.0;
  double n_mv = 0.0;
  std::vector<double> psd;  ///< G_a on `frequencies`
};

struct RideSweep {
  std::vector<double> frequencies;
  std::vector<RidePoint> points;
};

/// Floor PSDs and indices at centre and above the bogies for each speed [km/h].
RideSweep ride_sweep(const RideModel& model, const std::string& spectrum,
                     const std::vector<double>& speeds_kmh);

struct RideOptions {
  std::string input_path;
  std::string out_dir = ".";
  std::string speeds;  ///< "a:b:step" km/h; empty: the file's track.speed_kmh
  int bending_modes = 3;
  bool quiet = false;
};

/// The largest number of speeds one ride run computes.
inline constexpr int kMaxSpeeds = 1000;

/// Parses "110:180:10" (or a single value) into speeds [km/h]: every value finite and in the
/// speed range of core/limits.hpp, at most kMaxSpeeds speeds. Throws InputError.
std::vector<double> parse_speed_range(const std::string& text);

/// `carbody ride`: writes DIR/ride.csv and DIR/ride_psd.csv, prints a table. Returns the exit code.
int run_ride(const RideOptions& options);

}  // namespace carbody::ride
