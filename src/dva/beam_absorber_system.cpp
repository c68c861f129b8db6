#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/core/types.hpp>
#include <carbody/dva/beam_absorber_system.hpp>
#include <cmath>

namespace carbody::dva {

Absorber elastic_absorber(const std::string& name, double mass, double position,
                          double frequency_hz, double damping_ratio) {
  CARBODY_REQUIRE(
      frequency_hz > 0.0 && std::isfinite(frequency_hz),
      "DVA: item '" << name << "': suspension frequency must be > 0 Hz, got " << frequency_hz);
  CARBODY_REQUIRE(damping_ratio >= 0.0 && std::isfinite(damping_ratio),
                  "DVA: item '" << name << "': damping ratio must be >= 0, got " << damping_ratio);
  const double omega = 2.0 * kPi * frequency_hz;
  Absorber item;
  item.name = name;
  item.mass = mass;
  item.position = position;
  item.stiffness = mass * omega * omega;
  item.damping = 2.0 * damping_ratio * mass * omega;
  return item;
}

Absorber rigid_absorber(const std::string& name, double mass, double position) {
  Absorber item;
  item.name = name;
  item.mass = mass;
  item.position = position;
  item.rigid = true;
  return item;
}

BeamAbsorberSystem::BeamAbsorberSystem(const FreeFreeBeam& beam, double body_damping_ratio,
                                       std::vector<BeamMode> modes, std::vector<Absorber> absorbers)
    : m_beam(beam), m_modes(std::move(modes)), m_absorbers(std::move(absorbers)) {
  CARBODY_REQUIRE(!m_modes.empty(), "DVA: the car-body basis has no modes");
  CARBODY_REQUIRE(body_damping_ratio >= 0.0 && std::isfinite(body_damping_ratio),
                  "DVA: car-body damping ratio must be >= 0, got " << body_damping_ratio);
  const int n_body = n_body_dofs();
  int n_total = n_body;
  for (const auto& item : m_absorbers) {
    CARBODY_REQUIRE(item.mass > 0.0 && std::isfinite(item.mass),
                    "DVA: item '" << item.name << "': mass must be > 0 kg, got " << item.mass);
    CARBODY_REQUIRE(item.position >= 0.0 && item.position <= beam.length(),
                    "DVA: item '" << item.name << "': position " << item.position
                                  << " m is outside the car body [0, " << beam.length()
                                  << "] m (position is measured from the car-body end)");
    if (!item.rigid) {
      CARBODY_REQUIRE(
          item.stiffness > 0.0 && std::isfinite(item.stiffness),
          "DVA: item '" << item.name << "': mount stiffness must be > 0 N/m (or make it rigid)");
      CARBODY_REQUIRE(item.damping >= 0.0 && std::isfinite(item.damping),
                      "DVA: item '" << item.name << "': mount damping must be >= 0 N·s/m");
    }
    m_absorber_dof.push_back(item.rigid ? -1 : n_total);
    if (!item.rigid) ++n_total;
  }
  for (const auto& mode : m_modes) m_dof_names.push_back(mode.name());
  for (const auto& item : m_absorbers) {
    if (!item.rigid) m_dof_names.push_back(item.name);
  }

  m_mass = Eigen::MatrixXd::Zero(n_total, n_total);
  m_stiffness = Eigen::MatrixXd::Zero(n_total, n_total);
  m_damping = Eigen::MatrixXd::Zero(n_total, n_total);
  // Body: modal mass ρAL, modal stiffness EI β⁴ L (Eqs. 32–33); Kelvin–Voigt damping ∝ stiffness
  // (Eq. 1).
  const double damping_factor = 2.0 * body_damping_ratio / beam.omega(1);
  for (int j = 0; j < n_body; ++j) {
    m_mass(j, j) = beam.modal_mass();
    m_stiffness(j, j) = mode_stiffness(beam, m_modes[j]);
    m_damping(j, j) = damping_factor * m_stiffness(j, j);
  }
  for (std::size_t k = 0; k < m_absorbers.size(); ++k) {
    const Absorber& item = m_absorbers[k];
    const Eigen::VectorXd shape = body_vector(item.position).head(n_body);
    if (item.rigid) {
      m_mass.topLeftCorner(n_body, n_body) += item.mass * shape * shape.transpose();
      continue;
    }
    const int dof = m_absorber_dof[k];
    m_mass(dof, dof) = item.mass;
    // Spring energy ½ k (yᵀq_body − z)² (Eq. 34), and the same pattern for the damper.
    auto add_mount = [&](Eigen::MatrixXd& matrix, double value) {
      matrix.topLeftCorner(n_body, n_body) += value * shape * shape.transpose();
      matrix.block(0, dof, n_body, 1) -= value * shape;
      matrix.block(dof, 0, 1, n_body) -= value * shape.transpose();
      matrix(dof, dof) += value;
    };
    add_mount(m_stiffness, item.stiffness);
    add_mount(m_damping, item.damping);
  }
}

int BeamAbsorberSystem::bending_dof(int bending_index) const {
  for (int j = 0; j < n_body_dofs(); ++j) {
    if (m_modes[j].kind == BeamModeKind::Bending && m_modes[j].bending_index == bending_index)
      return j;
  }
  return -1;
}

Eigen::VectorXd BeamAbsorberSystem::body_vector(double x) const {
  Eigen::VectorXd vector =
      Eigen::VectorXd::Zero(std::max<Eigen::Index>(m_mass.rows(), n_body_dofs()));
  for (int j = 0; j < n_body_dofs(); ++j) vector(j) = mode_shape(m_beam, m_modes[j], x);
  return vector;
}

CoupledModes BeamAbsorberSystem::undamped_modes() const {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(m_stiffness, m_mass);
  CARBODY_REQUIRE(solver.info() == Eigen::Success,
                  "DVA: the coupled eigenproblem failed (mass matrix not positive definite?)");
  CoupledModes modes;
  modes.shapes = solver.eigenvectors();
  const Eigen::VectorXd& omega2 = solver.eigenvalues();
  // Zero modes of the free body: |ω²| tiny against the bare first bending ω₁².
  const double zero_tolerance = 1e-8 * m_beam.omega(1) * m_beam.omega(1);
  for (Eigen::Index i = 0; i < omega2.size(); ++i) {
    const bool is_rigid = std::abs(omega2(i)) < zero_tolerance;
    if (is_rigid) ++modes.n_rigid;
    modes.frequency_hz.push_back(is_rigid ? 0.0 : frequency_hz(omega2(i)));
  }
  modes.energy_share = modes.shapes.cwiseProduct(m_mass * modes.shapes);
  for (Eigen::Index i = 0; i < omega2.size(); ++i) {
    Eigen::Index largest = 0;
    modes.energy_share.col(i).maxCoeff(&largest);
    modes.dominant.push_back(m_dof_names[largest]);
  }
  return modes;
}

std::vector<DampedMode> BeamAbsorberSystem::damped_modes() const {
  const int n = n_dofs();
  // First-order form ẋ = A x with x = [q; q̇], A = [0 I; −M⁻¹K −M⁻¹C].
  const Eigen::MatrixXd mass_inverse = m_mass.inverse();
  Eigen::MatrixXd state = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  state.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
  state.bottomLeftCorner(n, n) = -mass_inverse * m_stiffness;
  state.bottomRightCorner(n, n) = -mass_inverse * m_damping;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(state, false);
  CARBODY_REQUIRE(solver.info() == Eigen::Success,
                  "DVA: the damped (state-space) eigenproblem failed");
  const double zero_tolerance = 1e-4 * m_beam.omega(1);  // rigid modes: s ≈ 0 (defective pair)
  std::vector<DampedMode> modes;
  for (const std::complex<double>& root : solver.eigenvalues()) {
    const double magnitude = std::abs(root);
    if (magnitude < zero_tolerance) continue;
    const bool oscillating = root.imag() > 1e-12 * magnitude;
    const bool overdamped = std::abs(root.imag()) <= 1e-12 * magnitude;
    if (!oscillating && !overdamped) continue;  // the conjugate of an oscillating root
    modes.push_back({magnitude / (2.0 * kPi), overdamped ? 1.0 : -root.real() / magnitude});
  }
  std::sort(modes.begin(), modes.end(), [](const DampedMode& a, const DampedMode& b) {
    return a.frequency_hz < b.frequency_hz;
  });
  return modes;
}

Eigen::VectorXcd BeamAbsorberSystem::response(double omega, const Eigen::VectorXd& load) const {
  CARBODY_REQUIRE(omega > 0.0,
                  "DVA: FRF frequency must be > 0 (the free body has rigid modes at 0 Hz)");
  const std::complex<double> i_omega(0.0, omega);
  const Eigen::MatrixXcd dynamic_stiffness =
      (m_stiffness - omega * omega * m_mass).cast<std::complex<double>>() +
      i_omega * m_damping.cast<std::complex<double>>();
  return dynamic_stiffness.partialPivLu().solve(load.cast<std::complex<double>>());
}

std::complex<double> BeamAbsorberSystem::receptance(double omega, double x_force,
                                                    double x_response) const {
  const Eigen::VectorXcd q = response(omega, body_vector(x_force));
  return body_vector(x_response)
      .cast<std::complex<double>>()
      .dot(q);  // dot() conjugates the real left side only
}

}  // namespace carbody::dva
