// Newmark time integration of the ride model on a generated irregularity sample.
#include <carbody/core/error.hpp>
#include <carbody/core/types.hpp>
#include <carbody/ride/ride_indices.hpp>
#include <carbody/ride/time_domain.hpp>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

namespace carbody::ride {

TimeDomainResult time_domain_run(const RideModel& model, const std::string& spectrum, double x,
                                 const TimeDomainSettings& settings) {
  constexpr double kBandLow = 0.5, kBandHigh = 40.0;  // as ride_indices.cpp
  CARBODY_REQUIRE(
      settings.time_step > 0.0 && settings.frequency_step > 0.0 && settings.periods >= 1,
      "ride: time-domain settings must be positive");
  const double speed = settings.speed_kmh / 3.6;
  const LinearSystem& system = model.system;
  const Eigen::RowVectorXd output = model.floor_row(x);

  std::vector<double> omegas, amplitudes, phases;
  std::mt19937 generator(settings.seed);
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * kPi);
  TimeDomainResult result;
  double line_sum = 0.0, sample_sum = 0.0;
  std::vector<double> delays;
  for (double xw : model.wheelset_x) delays.push_back((xw - model.wheelset_x.front()) / speed);
  const int first = static_cast<int>(std::ceil(kBandLow / settings.frequency_step));
  const int last = static_cast<int>(std::floor(kBandHigh / settings.frequency_step));
  for (int k = first; k <= last; ++k) {
    const double f = k * settings.frequency_step;
    const double g = track_psd_hz(spectrum, speed, f);
    if (g <= 0.0) continue;
    const double omega = 2.0 * kPi * f;
    omegas.push_back(omega);
    amplitudes.push_back(std::sqrt(2.0 * g * settings.frequency_step));
    phases.push_back(uniform(generator));
    const Eigen::MatrixXcd response = frequency_response(system, omega);
    std::complex<double> transfer = 0.0;
    for (std::size_t j = 0; j < delays.size(); ++j)
      transfer += (output.cast<std::complex<double>>() * response.col(j))(0) *
                  std::exp(std::complex<double>(0.0, -omega * delays[j]));
    line_sum += std::pow(omega, 4) * std::norm(transfer) * g * settings.frequency_step;
    sample_sum += g * settings.frequency_step;
  }
  result.rms_lines = std::sqrt(line_sum);
  result.sample_rms_lines = std::sqrt(sample_sum);

  const Eigen::Index n = system.M.rows();
  const Eigen::Index n_inputs = system.R.cols();
  auto inputs = [&](double t, Eigen::VectorXd& eta, Eigen::VectorXd& eta_dot) {
    eta.setZero(n_inputs);
    eta_dot.setZero(n_inputs);
    for (Eigen::Index j = 0; j < n_inputs; ++j) {
      const double tj = t - delays[j];
      for (std::size_t k = 0; k < omegas.size(); ++k) {
        const double argument = omegas[k] * tj + phases[k];
        eta(j) += amplitudes[k] * std::cos(argument);
        eta_dot(j) -= amplitudes[k] * omegas[k] * std::sin(argument);
      }
    }
  };

  // Newmark, γ = 1/2, β = 1/4 (trapezoidal rule).
  const double dt = settings.time_step, beta = 0.25, gamma = 0.5;
  const Eigen::MatrixXd effective =
      system.K + gamma / (beta * dt) * system.C + 1.0 / (beta * dt * dt) * system.M;
  const Eigen::LDLT<Eigen::MatrixXd> solver(effective);
  Eigen::VectorXd eta, eta_dot;
  inputs(0.0, eta, eta_dot);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd a =
      system.M.ldlt().solve(system.P * eta_dot + system.R * eta - system.K * u - system.C * v);
  const long n_transient = std::lround(settings.transient / dt);
  const long n_measure = std::lround(settings.periods / settings.frequency_step / dt);
  double sum_acceleration = 0.0, sum_sample = 0.0;
  for (long step = 1; step <= n_transient + n_measure; ++step) {
    inputs(step * dt, eta, eta_dot);
    const Eigen::VectorXd force = system.P * eta_dot + system.R * eta;
    const Eigen::VectorXd rhs =
        force + system.M * (u / (beta * dt * dt) + v / (beta * dt) + (0.5 / beta - 1.0) * a) +
        system.C * (gamma / (beta * dt) * u + (gamma / beta - 1.0) * v +
                    dt * (0.5 * gamma / beta - 1.0) * a);
    const Eigen::VectorXd u_next = solver.solve(rhs);
    const Eigen::VectorXd a_next =
        (u_next - u) / (beta * dt * dt) - v / (beta * dt) - (0.5 / beta - 1.0) * a;
    v += dt * ((1.0 - gamma) * a + gamma * a_next);
    u = u_next;
    a = a_next;
    if (step > n_transient) {
      const double acceleration = output.dot(a);
      sum_acceleration += acceleration * acceleration;
      sum_sample += eta(0) * eta(0);
    }
  }
  result.rms_time = std::sqrt(sum_acceleration / static_cast<double>(n_measure));
  result.sample_rms = std::sqrt(sum_sample / static_cast<double>(n_measure));
  return result;
}

}  // namespace carbody::ride
