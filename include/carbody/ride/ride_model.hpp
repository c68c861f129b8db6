#pragma once
/// Vertical rigid-flexible ride model of a railway vehicle (seed paper §2, Eqs. 1–15;
/// docs/reference/SEED.md).
///
/// Coordinates p (order): car body bounce z_c [m], pitch θ_c [rad] (about the body centre x = L/2),
/// bending modal coordinates T_1..T_N [m] (free-free beam modes Y_i, ∫Y² dx = L, Eq. 31–33), bogie
/// 1 bounce and pitch, bogie 2 bounce and pitch, then one bounce z_ek per elastically mounted item.
/// Body displacement (Eq. 4 with N modes): w(x) = z_c + (x − L/2) θ_c + Σ Y_i(x) T_i.
/// Bogie centres at x = L/2 ∓ half_distance (bogie 1 at the smaller x); wheelsets at the bogie
/// centre ∓ half_wheelbase, numbered 1..4 with increasing x. Wheelsets follow the track: z_wj =
/// η_j. Primary: 2 sides × (k_p, c_p) per axle between wheelset and bogie (Eqs. 12–13); secondary:
/// 2 sides × (k_s, c_s) per bogie between bogie centre and body (Eq. 2); equipment: total mount
/// (k, c) between item and body (Eq. 3); rigid items add m Y(x)Y(x)ᵀ to the body mass.
/// Body mass matrix diag(m_c, J_c, m_c, …, m_c) (uniform beam: rigid and bending modes orthogonal;
/// J_c may differ from m_c L²/12, the body is then not uniform in pitch: an accepted
/// approximation). Bending damping Kelvin–Voigt (Eq. 1): ζ_i = ζ_1 ω_i / ω_1. Assembled (Eq. 15): M
/// p̈ + C ṗ + K p = P η̇ + R η, η = (η_1..η_4) the track under the wheelsets. FE route (`carbody:
/// {reduced_basis: FILE.json, length: L, x_centre: X}`): the car body's flexible coordinates are
/// the modes of a reduced FE body written by `carbody reduce` (reduced_body_file.hpp): generalised
/// mass, stiffness and modal damping from the file, shape values uz at the exported node(s) nearest
/// to each point (ride x ↔ FE x = X + (x − L/2)), rigid mass and pitch inertia about the CG from
/// the file's rigid-body properties (the CG offset from L/2 couples bounce and pitch exactly). The
/// FE modes are M-orthogonal to the rigid motions, so the rigid and flexible blocks of the body
/// mass stay uncoupled, as for the beam. Units SI. Limitations: vertical plane only, linear,
/// wheel–rail contact rigid (no Hertz spring).
#include <Eigen/Dense>
#include <carbody/dva/beam_absorber_system.hpp>
#include <carbody/dva/free_free_beam.hpp>
#include <carbody/ride/reduced_body_file.hpp>
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace carbody::ride {

struct BogieInput {
  double mass = 2615.0;           ///< [kg]
  double pitch_inertia = 1476.0;  ///< [kg·m²]
  double half_distance = 9.5;     ///< bogie centre to body centre [m]
  double half_wheelbase = 1.28;   ///< [m]
};

struct SuspensionInput {
  double stiffness = 0.0;  ///< per side [N/m]
  double damping = 0.0;    ///< per side [N·s/m]
};

struct TrackInput {
  std::string spectrum = "german_low";  ///< german_low | german_high
  double speed_kmh = 160.0;
};

/// A ride vehicle: the car body as a free-free beam, bogies, suspensions, equipment and track.
struct RideVehicle {
  std::string path;
  double length = 0.0;             ///< L [m]
  double body_mass = 0.0;          ///< m_c [kg], without the equipment
  double pitch_inertia = 0.0;      ///< J_c [kg·m²] (default m_c L²/12)
  double bending_stiffness = 0.0;  ///< EI [N·m²]
  double damping_ratio = 0.02;     ///< ζ_1 of bending 1
  BogieInput bogies;
  SuspensionInput primary{1.2e6, 4.0e3};
  SuspensionInput secondary{0.43e6, 20.0e3};
  TrackInput track;
  std::vector<dva::Absorber> equipment;
  /// FE route: the reduced body (body_mass, pitch_inertia, bending_stiffness are then unused).
  std::optional<ReducedBodyFile> reduced_basis;
  double fe_x_centre = 0.0;  ///< FE x of the car-body centre (ride x = L/2) [m]
};

/// Reads the vehicle file (carbody, equipment, bogies, primary, secondary, track).
/// carbody: length, mass, pitch_inertia (optional), bending_frequency_hz or EI, damping_ratio;
/// or (FE route) length, reduced_basis (path relative to the vehicle file), x_centre (default 0).
/// equipment items as in dva/vehicle_file.hpp (suspension_frequency_hz | stiffness | rigid,
/// damping_ratio | damping). Throws InputError("file:line: ...") on a missing or invalid key.
RideVehicle read_ride_vehicle(const std::string& path);

/// Linear system M p̈ + C ṗ + K p = P η̇ + R η (Eq. 15) plus output rows.
struct LinearSystem {
  Eigen::MatrixXd M, C, K;  ///< n × n
  Eigen::MatrixXd P, R;     ///< n × n_inputs
  std::vector<std::string> dof_names;
};

/// The assembled vertical model with N flexible body coordinates (beam bending modes, or the modes
/// of a reduced FE body), plus the geometry used for the inputs.
struct RideModel {
  LinearSystem system;
  std::vector<double> wheelset_x;  ///< x of wheelsets 1..4 [m]
  double length = 0.0;
  dva::FreeFreeBeam beam{1.0, 1.0, 1.0};  ///< analytic route only
  int n_bending = 0;                      ///< flexible body coordinates (beam or FE modes)
  std::string body_source = "beam";       ///< "beam" or the reduced body's JSON path
  double first_flexible_hz = 0.0;  ///< frequency of the first flexible body coordinate (free body)
  /// Values of the flexible shapes at body x (beam: Y_i(x); FE: uz at the nearest exported nodes).
  std::function<Eigen::VectorXd(double)> flexible_shape;
  /// Row vector o with w(x) = o · p (body floor displacement at x).
  Eigen::RowVectorXd floor_row(double x) const;
};

/// `n_bending` beam modes (analytic route; ignored by the FE route, which takes every mode of the
/// file).
RideModel assemble_ride_model(const RideVehicle& vehicle, int n_bending);

/// H(ω) = (K − ω² M + iω C)⁻¹ (R + iω P): displacement of every coordinate per unit input [n ×
/// n_in].
Eigen::MatrixXcd frequency_response(const LinearSystem& system, double omega);

/// Σ_j w_j e^{−iω τ_j}: the time-delay (geometric) filter of inputs j with delays τ_j [s].
std::complex<double> geometric_filter(double omega, const std::vector<double>& delays);

}  // namespace carbody::ride
