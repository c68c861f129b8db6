// Vertical ride model (seed Eqs. 1–15): reader, assembly, frequency response.
#include <carbody/core/error.hpp>
#include <carbody/core/file_system.hpp>
#include <carbody/core/types.hpp>
#include <carbody/core/yaml_reader.hpp>
#include <carbody/ride/ride_model.hpp>
#include <cmath>
#include <filesystem>
#include <set>

namespace carbody::ride {
namespace {

using Reader = YamlReader;

SuspensionInput read_suspension(const Reader& reader, const YAML::Node& node,
                                const std::string& what, SuspensionInput fallback) {
  if (!node) return fallback;
  reader.check_keys(node, what, {"stiffness", "damping"});
  SuspensionInput result;
  result.stiffness = reader.positive(node, "stiffness", what, Quantity::Stiffness);
  result.damping = reader.nonnegative(node, "damping", what, 0.0, Quantity::Damping);
  return result;
}

/// Adds a two-point spring–damper between the points a·p and b·p (+ a ground input column).
void add_link(LinearSystem& system, const Eigen::VectorXd& difference, double stiffness,
              double damping) {
  system.K += stiffness * difference * difference.transpose();
  system.C += damping * difference * difference.transpose();
}

/// The car body of the FE route: mass, inertia and flexibility from the reduced body.
void read_reduced_carbody(const Reader& reader, const YAML::Node& body, const std::string& path,
                          RideVehicle& vehicle) {
  reader.check_keys(body, "carbody", {"length", "reduced_basis", "x_centre"});
  vehicle.length = reader.positive(body, "length", "carbody", Quantity::Length);
  const std::filesystem::path basis = std::filesystem::path(path).parent_path() /
                                      reader.text(body["reduced_basis"], "carbody.reduced_basis");
  CARBODY_REQUIRE(regular_file_exists(basis.string()),
                  reader.where(body["reduced_basis"])
                      << ": carbody.reduced_basis " << basis.string()
                      << " is not a file (write it with `carbody reduce MODEL --out DIR`)");
  vehicle.reduced_basis = read_reduced_body_json(basis.string());
  CARBODY_REQUIRE(vehicle.reduced_basis->floating_frame,
                  reader.where(body["reduced_basis"])
                      << ": " << basis.string() << " has modes with rigid-body content "
                      << "(raw Craig-Bampton); the ride model carries bounce and pitch itself: "
                         "export a floating-frame "
                      << "basis (carbody reduce --method free, or craig-bampton without "
                         "--no-orthonormalize)");
  vehicle.fe_x_centre = reader.has(body, "x_centre")
                            ? reader.number(body, "x_centre", "carbody", 0.0, Quantity::Coordinate)
                            : 0.0;
  vehicle.body_mass = vehicle.reduced_basis->mass;
  vehicle.pitch_inertia = vehicle.reduced_basis->inertia_about_center(1, 1);
}

/// The car body as a uniform free-free beam: mass, pitch inertia, bending stiffness, damping.
void read_beam_carbody(const Reader& reader, const YAML::Node& body, RideVehicle& vehicle) {
  reader.check_keys(
      body, "carbody",
      {"length", "mass", "pitch_inertia", "bending_frequency_hz", "EI", "damping_ratio"});
  vehicle.length = reader.positive(body, "length", "carbody", Quantity::Length);
  vehicle.body_mass = reader.positive(body, "mass", "carbody", Quantity::Mass);
  vehicle.pitch_inertia = reader.has(body, "pitch_inertia")
                              ? reader.positive(body, "pitch_inertia", "carbody", Quantity::Inertia)
                              : vehicle.body_mass * vehicle.length * vehicle.length / 12.0;
  const bool has_frequency = reader.has(body, "bending_frequency_hz");
  CARBODY_REQUIRE(has_frequency != reader.has(body, "EI"),
                  reader.where(body)
                      << ": 'carbody' needs exactly one of bending_frequency_hz and EI");
  if (has_frequency) {
    vehicle.bending_stiffness =
        dva::FreeFreeBeam::from_bending_frequency(
            vehicle.length, vehicle.body_mass,
            reader.positive(body, "bending_frequency_hz", "carbody", Quantity::Frequency))
            .bending_stiffness();
  } else {
    vehicle.bending_stiffness = reader.positive(body, "EI", "carbody", Quantity::BendingStiffness);
  }
  vehicle.damping_ratio =
      reader.nonnegative(body, "damping_ratio", "carbody", 0.02, Quantity::Fraction);
}

void read_bogies(const Reader& reader, const YAML::Node& bogies, RideVehicle& vehicle) {
  reader.check_keys(bogies, "bogies", {"mass", "pitch_inertia", "half_distance", "half_wheelbase"});
  vehicle.bogies.mass = reader.positive(bogies, "mass", "bogies", Quantity::Mass);
  vehicle.bogies.pitch_inertia =
      reader.positive(bogies, "pitch_inertia", "bogies", Quantity::Inertia);
  vehicle.bogies.half_distance =
      reader.positive(bogies, "half_distance", "bogies", Quantity::Length);
  vehicle.bogies.half_wheelbase =
      reader.positive(bogies, "half_wheelbase", "bogies", Quantity::Length);
}

void read_track(const Reader& reader, const YAML::Node& track, RideVehicle& vehicle) {
  reader.check_keys(track, "track", {"spectrum", "speed_kmh"});
  if (reader.has(track, "spectrum"))
    vehicle.track.spectrum = reader.text(track["spectrum"], "track.spectrum");
  CARBODY_REQUIRE(vehicle.track.spectrum == "german_low" || vehicle.track.spectrum == "german_high",
                  reader.where(track) << ": track.spectrum must be german_low or german_high, got '"
                                      << vehicle.track.spectrum << "'");
  if (reader.has(track, "speed_kmh"))
    vehicle.track.speed_kmh = reader.positive(track, "speed_kmh", "track", Quantity::Speed);
}

/// One equipment item on a body of `length`: rigid, or on its suspension (stiffness or
/// frequency, damping or damping ratio).
dva::Absorber read_equipment_item(const Reader& reader, const YAML::Node& node, double length) {
  reader.check_keys(node, "equipment item",
                    {"name", "mass", "position", "suspension_frequency_hz", "stiffness", "rigid",
                     "damping_ratio", "damping", "mounts"});
  CARBODY_REQUIRE(reader.has(node, "name"), reader.where(node) << ": equipment item needs 'name'");
  const std::string name = reader.text(node["name"], "equipment item name");
  const double mass = reader.positive(node, "mass", name, Quantity::Mass);
  CARBODY_REQUIRE(reader.has(node, "position"), reader.where(node)
                                                    << ": item '" << name << "' needs 'position'");
  const double position = reader.required_number(node, "position", name);
  CARBODY_REQUIRE(position >= 0.0 && position <= length,
                  reader.where(node) << ": item '" << name << "' position " << position
                                     << " outside [0, " << length << "] m");
  const bool rigid = reader.flag(node, "rigid", name, false);
  const int choices = int(rigid) + int(reader.has(node, "suspension_frequency_hz")) +
                      int(reader.has(node, "stiffness"));
  CARBODY_REQUIRE(choices == 1,
                  reader.where(node)
                      << ": item '" << name
                      << "' needs exactly one of suspension_frequency_hz, stiffness, rigid");
  if (rigid) return dva::rigid_absorber(name, mass, position);
  const double stiffness =
      reader.has(node, "stiffness")
          ? reader.positive(node, "stiffness", name, Quantity::Stiffness)
          : mass * std::pow(2.0 * kPi *
                                reader.positive(node, "suspension_frequency_hz", name,
                                                Quantity::Frequency),
                            2);
  double damping = reader.nonnegative(node, "damping", name, 0.0, Quantity::Damping);
  if (reader.has(node, "damping_ratio"))
    damping = 2.0 * reader.nonnegative(node, "damping_ratio", name, 0.0, Quantity::Fraction) *
              std::sqrt(stiffness * mass);
  dva::Absorber item;
  item.name = name;
  item.mass = mass;
  item.position = position;
  item.stiffness = stiffness;
  item.damping = damping;
  return item;
}

/// read_ride_vehicle without the net for yaml-cpp exceptions.
RideVehicle read_vehicle(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "ride vehicle file");
  const Reader reader(path);
  RideVehicle vehicle;
  vehicle.path = path;
  CARBODY_REQUIRE(root.IsMap() && root["carbody"],
                  path << ": a ride vehicle file needs a top-level 'carbody:'");

  const YAML::Node body = root["carbody"];
  if (reader.has(body, "reduced_basis"))
    read_reduced_carbody(reader, body, path, vehicle);
  else
    read_beam_carbody(reader, body, vehicle);
  if (const YAML::Node bogies = root["bogies"]) read_bogies(reader, bogies, vehicle);
  const double half_length = 0.5 * vehicle.length;
  CARBODY_REQUIRE(vehicle.bogies.half_distance < half_length,
                  path << ": bogies.half_distance " << vehicle.bogies.half_distance
                       << " m must be below half the body length " << half_length << " m");
  vehicle.primary = read_suspension(reader, root["primary"], "primary", vehicle.primary);
  vehicle.secondary = read_suspension(reader, root["secondary"], "secondary", vehicle.secondary);
  if (const YAML::Node track = root["track"]) read_track(reader, track, vehicle);
  if (const YAML::Node list = root["equipment"]) {
    CARBODY_REQUIRE(list.IsSequence(), reader.where(list) << ": 'equipment' must be a list");
    for (const auto& node : list)
      vehicle.equipment.push_back(read_equipment_item(reader, node, vehicle.length));
  }
  return vehicle;
}

}  // namespace

RideVehicle read_ride_vehicle(const std::string& path) {
  try {
    return read_vehicle(path);
  } catch (const YAML::Exception& error) {
    throw_yaml_input_error(path, error);
  }
}

Eigen::RowVectorXd RideModel::floor_row(double x) const {
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(system.M.rows());
  row(0) = 1.0;
  row(1) = x - 0.5 * length;
  if (n_bending > 0) row.segment(2, n_bending) = flexible_shape(x).transpose();
  return row;
}

RideModel assemble_ride_model(const RideVehicle& vehicle, int n_bending) {
  RideModel model;
  model.length = vehicle.length;
  const double centre = 0.5 * vehicle.length;
  // Body: rigid bounce and pitch about x = L/2, then the flexible coordinates. Rigid block about
  // the reference point at L/2 with the CG at offset e: [[m, m e], [m e, J_cg + m e²]].
  Eigen::Matrix2d rigid_mass;
  Eigen::MatrixXd flexible_mass, flexible_stiffness, flexible_damping;
  if (vehicle.reduced_basis) {
    const ReducedBodyFile& basis = *vehicle.reduced_basis;
    model.n_bending = basis.n_modes();
    model.body_source = basis.path;
    flexible_mass = basis.generalized_mass;
    flexible_stiffness = basis.generalized_stiffness;
    flexible_damping = basis.modal_damping;
    for (const double f : basis.frequency_hz) {
      if (f > 0.0) {
        model.first_flexible_hz =
            model.first_flexible_hz > 0.0 ? std::min(model.first_flexible_hz, f) : f;
      }
    }
    const double x_centre = vehicle.fe_x_centre, max_distance = 0.05 * vehicle.length;
    model.flexible_shape = [basis, x_centre, centre, max_distance](double x) {
      return vertical_shape_at(basis, x_centre + (x - centre), max_distance,
                               "ride x = " + std::to_string(x) + " m");
    };
    const double e = basis.center_of_mass.x() - x_centre;
    rigid_mass << basis.mass, basis.mass * e, basis.mass * e,
        vehicle.pitch_inertia + basis.mass * e * e;
  } else {
    CARBODY_REQUIRE(n_bending >= 0 && n_bending <= 10,
                    "ride: bending modes must be in 0..10, got " << n_bending);
    model.n_bending = n_bending;
    model.beam = dva::FreeFreeBeam(vehicle.length, vehicle.body_mass, vehicle.bending_stiffness);
    model.first_flexible_hz = model.beam.frequency_hz(1);
    const dva::FreeFreeBeam beam = model.beam;
    model.flexible_shape = [beam, n_bending](double x) {
      Eigen::VectorXd values(n_bending);
      for (int i = 1; i <= n_bending; ++i) values(i - 1) = beam.bending_shape(i, x);
      return values;
    };
    // Eqs. 6–8: modal mass ρAL, stiffness EI β⁴ L, Kelvin–Voigt damping (Eq. 1).
    flexible_mass = flexible_stiffness = flexible_damping =
        Eigen::MatrixXd::Zero(n_bending, n_bending);
    for (int i = 1; i <= n_bending; ++i) {
      const double omega = beam.omega(i);
      const double zeta = vehicle.damping_ratio * omega / beam.omega(1);
      flexible_mass(i - 1, i - 1) = beam.modal_mass();
      flexible_stiffness(i - 1, i - 1) = beam.modal_stiffness(i);
      flexible_damping(i - 1, i - 1) = 2.0 * zeta * omega * beam.modal_mass();
    }
    rigid_mass << vehicle.body_mass, 0.0, 0.0, vehicle.pitch_inertia;
  }
  const int n_flexible = model.n_bending;

  int n_elastic_items = 0;
  for (const auto& item : vehicle.equipment) n_elastic_items += item.rigid ? 0 : 1;
  const int body_end = 2 + n_flexible;
  const int bogie_first = body_end;  // z_b1, φ_b1, z_b2, φ_b2
  const int n = body_end + 4 + n_elastic_items;
  LinearSystem& system = model.system;
  system.M = Eigen::MatrixXd::Zero(n, n);
  system.C = Eigen::MatrixXd::Zero(n, n);
  system.K = Eigen::MatrixXd::Zero(n, n);
  system.P = Eigen::MatrixXd::Zero(n, 4);
  system.R = Eigen::MatrixXd::Zero(n, 4);
  system.dof_names = {"body_bounce", "body_pitch"};
  for (int i = 1; i <= n_flexible; ++i)
    system.dof_names.push_back((vehicle.reduced_basis ? "mode" : "bending") + std::to_string(i));
  for (const char* name : {"bogie1_bounce", "bogie1_pitch", "bogie2_bounce", "bogie2_pitch"})
    system.dof_names.push_back(name);
  system.M.topLeftCorner<2, 2>() = rigid_mass;
  system.M.block(2, 2, n_flexible, n_flexible) = flexible_mass;
  system.K.block(2, 2, n_flexible, n_flexible) = flexible_stiffness;
  system.C.block(2, 2, n_flexible, n_flexible) = flexible_damping;

  const double half_wheelbase = vehicle.bogies.half_wheelbase;
  for (int bogie = 0; bogie < 2; ++bogie) {
    const int z_b = bogie_first + 2 * bogie;
    const int phi_b = z_b + 1;
    const double x_bogie = centre + (bogie == 0 ? -1.0 : 1.0) * vehicle.bogies.half_distance;
    system.M(z_b, z_b) = vehicle.bogies.mass;
    system.M(phi_b, phi_b) = vehicle.bogies.pitch_inertia;
    // Secondary, 2 sides (Eq. 2): body point w(x_bogie) minus bogie bounce.
    const Eigen::VectorXd secondary =
        model.floor_row(x_bogie).transpose() - Eigen::VectorXd::Unit(n, z_b);
    add_link(system, secondary, 2.0 * vehicle.secondary.stiffness, 2.0 * vehicle.secondary.damping);
    // Primary, 2 sides per axle (Eqs. 12–13): bogie point z_b + s h φ_b minus the track η_j.
    for (int axle = 0; axle < 2; ++axle) {
      const double offset = (axle == 0 ? -1.0 : 1.0) * half_wheelbase;
      const int input = 2 * bogie + axle;
      model.wheelset_x.push_back(x_bogie + offset);
      Eigen::VectorXd point =
          Eigen::VectorXd::Unit(n, z_b) + offset * Eigen::VectorXd::Unit(n, phi_b);
      const double k_p = 2.0 * vehicle.primary.stiffness;
      const double c_p = 2.0 * vehicle.primary.damping;
      add_link(system, point, k_p, c_p);
      system.R.col(input) += k_p * point;
      system.P.col(input) += c_p * point;
    }
  }

  // Equipment (Eqs. 3, 14): elastic items get their own bounce; rigid items add mass to the body.
  int next = body_end + 4;
  for (const auto& item : vehicle.equipment) {
    const Eigen::VectorXd body_point = model.floor_row(item.position).transpose();
    if (item.rigid) {
      system.M += item.mass * body_point * body_point.transpose();
      continue;
    }
    system.dof_names.push_back("item_" + item.name);
    system.M(next, next) = item.mass;
    add_link(system, body_point - Eigen::VectorXd::Unit(n, next), item.stiffness, item.damping);
    ++next;
  }
  return model;
}

Eigen::MatrixXcd frequency_response(const LinearSystem& system, double omega) {
  using Complex = std::complex<double>;
  const Eigen::MatrixXcd dynamic = system.K.cast<Complex>() -
                                   omega * omega * system.M.cast<Complex>() +
                                   Complex(0.0, omega) * system.C.cast<Complex>();
  const Eigen::MatrixXcd input =
      system.R.cast<Complex>() + Complex(0.0, omega) * system.P.cast<Complex>();
  return dynamic.partialPivLu().solve(input);
}

std::complex<double> geometric_filter(double omega, const std::vector<double>& delays) {
  std::complex<double> sum = 0.0;
  for (double tau : delays) sum += std::exp(std::complex<double>(0.0, -omega * tau));
  return sum;
}

}  // namespace carbody::ride
