// Ride model, FE route end to end: a uniform free-free beam car body built from beam
// elements → `carbody reduce` (free-interface basis, JSON) → the ride model on that reduced body,
// against the ride model on the analytic Euler-Bernoulli beam of the same length, mass and EI.
// Reference: the analytic route (Eqs 1–15 with free-free beam modes, docs/reference/RIDE.md track
// and indices).
#include <gtest/gtest.h>

#include <algorithm>
#include <carbody/core/types.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <carbody/reduction/mbs_writers.hpp>
#include <carbody/reduction/reduce_pipeline.hpp>
#include <carbody/ride/ride_indices.hpp>
#include <carbody/ride/ride_model.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody;
using carbody::testing::fresh_directory;
using carbody::testing::line_mesh;
using carbody::testing::write_text;

TEST(RideFeRoute, ReducedBeamBodyMatchesTheAnalyticBeamRoute) {
  // The car body: L = 25 m, 32 t, f_1 = 10 Hz; mass as nonstructural mass on a light
  // section so that Euler-Bernoulli without rotary inertia is the reference (as
  // tests/regression/test_dva_fe).
  constexpr double kLength = 25.0, kMass = 32000.0, kE = 2.1e11, kRho = 100.0, kArea = 0.01,
                   kLambda1 = 4.730040744862704;
  const double ei =
      kMass * kLength * kLength * kLength * std::pow(2.0 * kPi * 10.0, 2) / std::pow(kLambda1, 4);
  const std::string dir = fresh_directory("ride_fe_route");
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kLength, 0, 0), 50).write(dir + "/beam.msh");
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "mesh: beam.msh\nmaterials:\n  steel: {E: " << kE << ", nu: 0.3, rho: " << kRho << "}\n"
       << "beams:\n  - {group: beam, material: steel, area: " << kArea << ", Iy: " << ei / kE
       << ", Iz: " << 2.0 * ei / kE << ", J: " << ei / kE
       << ", orientation: [0, 1, 0], nonstructural_mass: " << kMass / kLength - kRho * kArea
       << "}\n"
       << "analysis: {fmax: 60, max_modes: 100}\n";
  write_text(dir + "/body.yaml", yaml.str());

  // Interface: the secondary seats above the bogie centres (x = 12.5 ∓ 9.5 m, nodes 7 and 45) and
  // the body centre (node 26), 6 attachment modes each; damping 2 % on every mode.
  ReduceOptions options;
  options.out_dir = dir;
  options.interface_spec = "node:7,node:26,node:45";
  options.formats = {"json"};
  options.quiet = true;
  const ReductionOutcome reduced = reduce_model(read_model(dir + "/body.yaml"), options, false);
  ASSERT_TRUE(reduced.ok()) << reduced.status << ": " << reduced.message;
  const std::vector<std::string> files = write_reduced_body(dir, reduced.body, {"json"});
  const auto json = std::find_if(files.begin(), files.end(), [](const std::string& f) {
    return f.size() > 5 && f.substr(f.size() - 5) == ".json";
  });
  ASSERT_NE(json, files.end());
  write_text(dir + "/vehicle.yaml",
             "carbody: {length: 25.0, reduced_basis: " + *json + ", x_centre: 12.5}\n");
  // reduced_basis is relative to the vehicle file; an absolute path stays absolute.
  const ride::RideVehicle fe_vehicle = ride::read_ride_vehicle(dir + "/vehicle.yaml");
  EXPECT_NEAR(fe_vehicle.body_mass, kMass, 1e-9 * kMass);
  // Pitch inertia of the uniform beam about its CG: m L²/12 plus the section's own ρ I_y L.
  const double pitch_inertia = kMass * kLength * kLength / 12.0 + kRho * (ei / kE) * kLength;
  EXPECT_NEAR(fe_vehicle.pitch_inertia, pitch_inertia, 1e-9 * pitch_inertia);

  ride::RideVehicle beam_vehicle;
  beam_vehicle.length = kLength;
  beam_vehicle.body_mass = kMass;
  beam_vehicle.pitch_inertia = pitch_inertia;  // the uniform FE beam's own
  beam_vehicle.bending_stiffness = ei;
  beam_vehicle.damping_ratio = 0.02;
  const ride::RideModel fe = ride::assemble_ride_model(fe_vehicle, 0);
  const ride::RideModel analytic = ride::assemble_ride_model(beam_vehicle, 3);
  EXPECT_NEAR(fe.first_flexible_hz, 10.0, 1e-2);
  const std::vector<double> speeds{110.0, 160.0};
  const ride::RideSweep a = ride::ride_sweep(analytic, "german_low", speeds);
  const ride::RideSweep b = ride::ride_sweep(fe, "german_low", speeds);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    // Differences: FE discretisation (< 0.1 % in f_1), 2 % modal damping on bending 2-3 where the
    // beam route has Kelvin-Voigt (ζ ∝ ω), and the attachment modes' static correction.
    std::printf("%s %.0f km/h: Wz beam %.4f FE %.4f (%+.3f %%), rms beam %.5f FE %.5f (%+.3f %%)\n",
                a.points[i].position.c_str(), a.points[i].speed_kmh, a.points[i].wz, b.points[i].wz,
                100.0 * (b.points[i].wz / a.points[i].wz - 1.0), a.points[i].rms_acceleration,
                b.points[i].rms_acceleration,
                100.0 * (b.points[i].rms_acceleration / a.points[i].rms_acceleration - 1.0));
    EXPECT_NEAR(b.points[i].wz, a.points[i].wz, 1e-2 * a.points[i].wz)
        << a.points[i].position << " " << a.points[i].speed_kmh;
    EXPECT_NEAR(b.points[i].rms_acceleration, a.points[i].rms_acceleration,
                3e-2 * a.points[i].rms_acceleration)
        << a.points[i].position << " " << a.points[i].speed_kmh;
  }
}
