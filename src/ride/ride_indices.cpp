// Track spectra, Sperling and EN 12299 indices, the speed sweep and `carbody ride`
// (docs/reference/RIDE.md).
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/limits.hpp>
#include <carbody/core/types.hpp>
#include <carbody/ride/ride_indices.hpp>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace carbody::ride {
namespace {

constexpr double kBandLow = 0.5;         // [Hz] lower integration limit (Sperling band)
constexpr double kBandHigh = 40.0;       // [Hz] upper limit (above the car-body modes of interest)
constexpr double kFrequencyStep = 0.01;  // [Hz]
constexpr double kWavelengthMin = 1.0;   // [m] docs/reference/RIDE.md usual range
constexpr double kWavelengthMax = 80.0;  // [m]

using Complex = std::complex<double>;

Complex second_order(Complex s, double omega0, double quality) {
  return s * s + omega0 * s / quality + omega0 * omega0;
}

}  // namespace

double german_vertical_psd(const std::string& spectrum, double spatial_omega) {
  // docs/reference/RIDE.md table: A_v [m·rad], Ωc, Ωr [rad/m].
  CARBODY_REQUIRE(spectrum == "german_low" || spectrum == "german_high",
                  "ride: unknown track spectrum '" << spectrum << "' (german_low, german_high)");
  const double a_v = spectrum == "german_low" ? 4.032e-7 : 1.080e-6;
  const double omega_c = 0.8246;
  const double omega_r = 0.0206;
  const double w2 = spatial_omega * spatial_omega;
  return a_v * omega_c * omega_c / ((w2 + omega_r * omega_r) * (w2 + omega_c * omega_c));
}

double track_psd_hz(const std::string& spectrum, double speed, double frequency_hz) {
  const double wavelength = speed / frequency_hz;
  if (wavelength < kWavelengthMin || wavelength > kWavelengthMax) return 0.0;
  // f = vΩ/2π: G(f) df = S(Ω) dΩ with dΩ = 2π df / v.
  return 2.0 * kPi * german_vertical_psd(spectrum, 2.0 * kPi * frequency_hz / speed) / speed;
}

double sperling_weight_vertical(double f) {
  const double f2 = f * f;
  const double numerator = 1.911 * f2 + std::pow(0.25 * f2, 2);
  const double denominator =
      std::pow(1.0 - 0.277 * f2, 2) + std::pow(1.563 * f - 0.0368 * f2 * f, 2);
  return 0.588 * std::sqrt(numerator / denominator);
}

double sperling_factor_vertical(double f) {
  if (f < 5.9) return 0.325 * f * f;
  if (f <= 20.0) return 400.0 / (f * f);
  return 1.0;
}

double sperling_harmonic(double peak_acceleration, double frequency_hz) {
  const double a_cm = 100.0 * peak_acceleration;
  return 0.896 *
         std::pow(a_cm * a_cm * a_cm * sperling_factor_vertical(frequency_hz) / frequency_hz, 0.1);
}

double sperling_spectral(const std::vector<double>& f, const std::vector<double>& psd) {
  std::vector<double> weighted(psd.size());
  for (std::size_t i = 0; i < psd.size(); ++i) {
    const double b = 100.0 * sperling_weight_vertical(f[i]);
    weighted[i] = 2.0 * b * b * psd[i];  // one-sided PSD → peak-amplitude convention (see header)
  }
  const double integral = std::pow(rms_from_psd(f, weighted), 2);
  return std::pow(integral, 0.15);
}

double en12299_wb(double frequency_hz) {
  const Complex s(0.0, 2.0 * kPi * frequency_hz);
  const double w1 = 2.0 * kPi * 0.4, w2 = 2.0 * kPi * 100.0, w3 = 2.0 * kPi * 16.0, w4 = w3;
  const double w5 = 2.0 * kPi * 2.5, w6 = 2.0 * kPi * 4.0;
  const double q1 = 1.0 / std::sqrt(2.0), q2 = 0.63, q3 = 0.8, q4 = 0.8, gain = 0.4;
  const Complex high_pass = s * s / second_order(s, w1, q1);
  const Complex low_pass = w2 * w2 / second_order(s, w2, q1);
  const Complex transition = (1.0 + s / w3) * w4 * w4 / second_order(s, w4, q2);
  const Complex step =
      gain * (w6 * w6) / (w5 * w5) * second_order(s, w5, q3) / second_order(s, w6, q4);
  return std::abs(high_pass * low_pass * transition * step);
}

double rms_from_psd(const std::vector<double>& f, const std::vector<double>& psd) {
  CARBODY_ASSERT(f.size() == psd.size());
  double integral = 0.0;
  for (std::size_t i = 1; i < f.size(); ++i)
    integral += 0.5 * (psd[i] + psd[i - 1]) * (f[i] - f[i - 1]);
  return std::sqrt(integral);
}

RideSweep ride_sweep(const RideModel& model, const std::string& spectrum,
                     const std::vector<double>& speeds_kmh) {
  RideSweep sweep;
  const int n_steps = static_cast<int>(std::lround((kBandHigh - kBandLow) / kFrequencyStep));
  for (int i = 0; i <= n_steps; ++i) sweep.frequencies.push_back(kBandLow + i * kFrequencyStep);
  const double half_distance =
      0.5 * (model.wheelset_x[2] + model.wheelset_x[3]) - 0.5 * model.length;
  const std::vector<std::pair<std::string, double>> positions = {
      {"centre", 0.5 * model.length},
      {"bogie1", 0.5 * model.length - half_distance},
      {"bogie2", 0.5 * model.length + half_distance}};

  // Receptances o(x) H(ω) per output and input, once for all speeds.
  const std::size_t n_f = sweep.frequencies.size();
  std::vector<Eigen::MatrixXcd> receptance(n_f);
  Eigen::MatrixXd outputs(positions.size(), model.system.M.rows());
  for (std::size_t p = 0; p < positions.size(); ++p)
    outputs.row(p) = model.floor_row(positions[p].second);
  for (std::size_t i = 0; i < n_f; ++i) {
    const double omega = 2.0 * kPi * sweep.frequencies[i];
    receptance[i] = outputs.cast<Complex>() * frequency_response(model.system, omega);
  }

  for (double speed_kmh : speeds_kmh) {
    const double speed = speed_kmh / 3.6;
    std::vector<double> delays;
    for (double x : model.wheelset_x) delays.push_back((x - model.wheelset_x.front()) / speed);
    for (std::size_t p = 0; p < positions.size(); ++p) {
      RidePoint point;
      point.speed_kmh = speed_kmh;
      point.position = positions[p].first;
      point.x = positions[p].second;
      point.psd.resize(n_f);
      std::vector<double> weighted(n_f);
      for (std::size_t i = 0; i < n_f; ++i) {
        const double f = sweep.frequencies[i];
        const double omega = 2.0 * kPi * f;
        Complex transfer = 0.0;
        for (std::size_t j = 0; j < delays.size(); ++j)
          transfer += receptance[i](p, j) * std::exp(Complex(0.0, -omega * delays[j]));
        point.psd[i] = std::pow(omega, 4) * std::norm(transfer) * track_psd_hz(spectrum, speed, f);
        weighted[i] = std::pow(en12299_wb(f), 2) * point.psd[i];
      }
      point.rms_acceleration = rms_from_psd(sweep.frequencies, point.psd);
      point.wz = sperling_spectral(sweep.frequencies, point.psd);
      point.n_mv = 6.0 * rms_from_psd(sweep.frequencies, weighted);
      sweep.points.push_back(std::move(point));
    }
  }
  return sweep;
}

std::vector<double> parse_speed_range(const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ':')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(part, &used));
      CARBODY_REQUIRE(used == part.size(),
                      "ride: --speeds '" << text << "': '" << part << "' is not a number");
    } catch (const std::logic_error&) {
      CARBODY_REQUIRE(false,
                      "ride: --speeds '" << text << "': expected FROM:TO:STEP or one value [km/h]");
    }
  }
  CARBODY_REQUIRE(values.size() == 1 || values.size() == 3,
                  "ride: --speeds '" << text << "': expected FROM:TO:STEP or one value [km/h]");
  for (double v : values) {
    const auto reason = out_of_range(Quantity::Speed, v);
    CARBODY_REQUIRE(!reason, "ride: --speeds '" << text << "': " << *reason);
  }
  if (values.size() == 1) return values;
  CARBODY_REQUIRE(values[1] >= values[0], "ride: --speeds '" << text << "': TO must be >= FROM");
  const double count = std::floor((values[1] - values[0]) / values[2] + 1e-9) + 1.0;
  CARBODY_REQUIRE(count <= kMaxSpeeds, "ride: --speeds '" << text << "' gives " << count
                                                          << " speeds, at most " << kMaxSpeeds
                                                          << " are computed (increase STEP)");
  std::vector<double> speeds;
  for (int i = 0; i < static_cast<int>(count); ++i) speeds.push_back(values[0] + i * values[2]);
  return speeds;
}

int run_ride(const RideOptions& options) {
  check_output_directory(options.out_dir);
  const RideVehicle vehicle = read_ride_vehicle(options.input_path);
  const RideModel model = assemble_ride_model(vehicle, options.bending_modes);
  const std::vector<double> speeds = options.speeds.empty()
                                         ? std::vector<double>{vehicle.track.speed_kmh}
                                         : parse_speed_range(options.speeds);
  const RideSweep sweep = ride_sweep(model, vehicle.track.spectrum, speeds);

  prepare_output_directory(options.out_dir);
  const std::string csv_path = (std::filesystem::path(options.out_dir) / "ride.csv").string();
  write_file_atomically(csv_path, [&](std::ostream& csv) {
    csv << "speed_kmh,position,rms_acceleration,wz,n_mv\n" << std::setprecision(8);
    for (const auto& point : sweep.points)
      csv << point.speed_kmh << ',' << point.position << ',' << point.rms_acceleration << ','
          << point.wz << ',' << point.n_mv << '\n';
  });
  const std::string psd_path = (std::filesystem::path(options.out_dir) / "ride_psd.csv").string();
  write_file_atomically(psd_path, [&](std::ostream& psd) {
    psd << "frequency_hz";
    for (const auto& point : sweep.points)
      psd << ',' << point.position << '_' << point.speed_kmh << "kmh";
    psd << '\n' << std::setprecision(8);
    for (std::size_t i = 0; i < sweep.frequencies.size(); ++i) {
      psd << sweep.frequencies[i];
      for (const auto& point : sweep.points) psd << ',' << point.psd[i];
      psd << '\n';
    }
  });

  if (!options.quiet) {
    std::cout << "ride: " << vehicle.path << ", track " << vehicle.track.spectrum << ", car body "
              << (vehicle.reduced_basis ? "reduced FE basis " + model.body_source
                                        : std::string("free-free beam"))
              << ", " << model.n_bending << " flexible mode(s), f_1 = " << std::fixed
              << std::setprecision(2) << model.first_flexible_hz << " Hz, "
              << vehicle.equipment.size() << " equipment item(s)\n";
    std::cout << "  speed_kmh  position   rms [m/s2]     Wz    n_mv(Wb, vertical)\n";
    for (const auto& point : sweep.points)
      std::cout << std::setw(11) << std::setprecision(1) << point.speed_kmh << "  " << std::left
                << std::setw(8) << point.position << std::right << std::setw(13)
                << std::setprecision(4) << point.rms_acceleration << std::setw(8)
                << std::setprecision(3) << point.wz << std::setw(10) << point.n_mv << '\n';
    std::cout << "written: " << csv_path << ", " << psd_path << '\n';
  }
  return 0;
}

}  // namespace carbody::ride
