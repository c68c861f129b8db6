// FE route of the DVA design (pipeline/fe_dva.hpp) against the analytic beam route (dva/): a
// uniform free-free beam built from beam elements carries equipment items on vertical springs. The
// references are the Euler-Bernoulli free-free beam (λ_1 = 4.730041, Y_1 from cos λ cosh λ = 1),
// Eq. 47, Den Hartog, and the coupled beam + absorber system of Eq. 44 (dva/beam_absorber_system).
#include <gtest/gtest.h>

#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/dva/dva_pipeline.hpp>
#include <carbody/pipeline/fe_dva.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::dva;
using carbody::testing::fresh_directory;
using carbody::testing::line_mesh;
using carbody::testing::write_text;

namespace {

// The car body: L = 25 m, M = 32 t, f_1 = 10 Hz → EI = M L³ (2π f_1)² / λ_1⁴. The mass is
// carried as nonstructural mass on a light section so that the section's rotary inertia (ρI) is
// negligible and Euler-Bernoulli is the reference.
constexpr double kLength = 25.0, kMass = 32000.0, kF1 = 10.0, kLambda1 = 4.730040744862704;
constexpr int kElements = 50;  // node i+1 at x = 0.5 i
const double kEI =
    kMass * kLength * kLength * kLength * std::pow(2.0 * kPi * kF1, 2) / std::pow(kLambda1, 4);
constexpr double kE = 2.1e11, kRho = 100.0, kArea = 0.01;
constexpr double kStiff = 1.0e9;  // the mounts' other directions: rigid for the band

std::string beam_yaml(const std::string& equipment) {
  std::ostringstream yaml;
  yaml.precision(17);
  const double iy = kEI / kE;
  yaml << "mesh: beam.msh\nmaterials:\n  steel: {E: " << kE << ", nu: 0.3, rho: " << kRho << "}\n"
       << "beams:\n  - {group: beam, material: steel, area: " << kArea << ", Iy: " << iy
       << ", Iz: " << 2.0 * iy << ", J: " << iy
       << ", orientation: [0, 1, 0], nonstructural_mass: " << kMass / kLength - kRho * kArea
       << "}\n"
       << equipment << "analysis: {fmax: 30, max_modes: 100}\n";
  return yaml.str();
}

/// A vertical mount spring of stiffness kz (other directions rigid) from `from` to `to`.
std::string mount(const std::string& name, const std::string& from, const std::string& to,
                  double kz) {
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "  - {name: " << name << ", from: " << from << ", to: " << to << ", stiffness: ["
       << kStiff << ", " << kStiff << ", " << kz << ", " << kStiff << ", " << kStiff << ", "
       << kStiff << "]}\n";
  return yaml.str();
}

Model write_and_read(const std::string& name, const std::string& equipment) {
  const std::string dir = fresh_directory(name);
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kLength, 0, 0), kElements)
      .write(dir + "/beam.msh");
  write_text(dir + "/model.yaml", beam_yaml(equipment));
  return read_model(dir + "/model.yaml");
}

// E3 (2 t) under the centre and E1 (600 kg) at x = 4 m, each on one vertical mount to the beam
// node above it (node id = 2x + 1), with an 8 Hz suspension frequency.
std::string two_items() {
  const double k3 = 2000.0 * std::pow(2.0 * kPi * 8.0, 2),
               k1 = 600.0 * std::pow(2.0 * kPi * 8.0, 2);
  return "point_masses:\n"
         "  - {name: E3, position: [12.5, 0, -0.5], mass: 2000, inertia: [300, 250, 350, 0, 0, "
         "0]}\n"
         "  - {name: E1, position: [4.0, 0, -0.4], mass: 600, inertia: [60, 60, 80, 0, 0, 0]}\n"
         "springs:\n" +
         mount("E3_mount", "E3", "{node: 26}", k3) + mount("E1_mount", "E1", "{node: 9}", k1);
}

VehicleFile analytic_vehicle() {
  VehicleFile vehicle;
  vehicle.path = "analytic";
  vehicle.carbody.length = kLength;
  vehicle.carbody.mass = kMass;
  vehicle.carbody.bending_stiffness = kEI;
  vehicle.carbody.damping_ratio = 0.0;
  for (const auto& [name, mass, x] :
       {std::tuple<const char*, double, double>{"E3", 2000.0, 12.5}, {"E1", 600.0, 4.0}}) {
    EquipmentInput item;
    item.name = name;
    item.mass = mass;
    item.position = x;
    item.suspension_frequency_hz = 8.0;
    item.mounts = 1;
    vehicle.equipment.push_back(item);
  }
  return vehicle;
}

/// Frequencies in [lo, hi] of the modes in the vertical plane (no lateral translation of the beam):
/// the modes the analytic vertical beam + absorber model has.
std::vector<double> vertical_modes(const FeConfiguration& config, double lo, double hi) {
  std::vector<double> result;
  for (int j = 0; j < config.outcome.modal.n_modes(); ++j) {
    const double f = frequency_hz(config.outcome.modal.omega2[j]);
    const Eigen::VectorXd u = config.outcome.nodal_modes.col(j);
    double lateral = 0.0, vertical = 0.0;
    for (Eigen::Index n = 0; n < u.size() / 6; ++n) {
      lateral += u[6 * n + 1] * u[6 * n + 1];
      vertical += u[6 * n + 2] * u[6 * n + 2];
    }
    if (f >= lo && f <= hi && lateral < 1e-6 * vertical) result.push_back(f);
  }
  return result;
}

}  // namespace

TEST(FeDva, UniformBeamAgreesWithTheAnalyticBeamRoute) {
  const Model model = write_and_read("fe_dva_beam", two_items());
  const FeDvaReport fe = analyse_fe_dva(model, {});
  const DvaReport analytic = analyse_vehicle(analytic_vehicle(), true, 3);

  // The bare body is the beam alone: 32 t, first vertical bending at the Euler-Bernoulli 10 Hz.
  EXPECT_NEAR(fe.bare_mass, kMass, 1e-9 * kMass);
  EXPECT_EQ(fe.target_label, "1st vertical bending");
  EXPECT_NEAR(fe.target_frequency_hz, kF1,
              1e-3 * kF1);  // 50 elements: discretisation well below 0.1 %
  EXPECT_DOUBLE_EQ(fe.body_origin_x, 0.0);
  ASSERT_EQ(fe.items.size(), 2u);
  ASSERT_EQ(analytic.designs.size(), 2u);
  EXPECT_TRUE(fe.rigid_items.empty());

  for (std::size_t k = 0; k < 2; ++k) {
    const AbsorberDesign& d = fe.designs[k].design;
    const AbsorberDesign& a = analytic.designs[k];
    ASSERT_EQ(d.name, a.name);
    EXPECT_EQ(d.n_mounts, 1);
    EXPECT_NEAR(fe.items[k].position.x(), analytic.positions[k], 1e-12);
    // The DVA issue's criterion: same µ, f_opt within 1 %. φ = Y_1/√(ρAL), so φ²·m = u·Y_1².
    EXPECT_NEAR(d.effective_ratio, a.effective_ratio, 5e-3 * a.effective_ratio) << d.name;
    EXPECT_NEAR(d.frequency_hz, a.frequency_hz, 1e-2 * a.frequency_hz) << d.name;
    EXPECT_NEAR(d.damping_ratio, a.damping_ratio, 5e-3 * a.damping_ratio) << d.name;
    EXPECT_NEAR(std::abs(d.shape_value) * std::sqrt(kMass), std::abs(a.shape_value),
                3e-3 * std::abs(a.shape_value));
    // One-mode branches bracket f_opt and the bare frequency (the absorber splits the mode).
    EXPECT_LT(fe.branches[k].first, d.frequency_hz);
    EXPECT_GT(fe.branches[k].second, fe.target_frequency_hz);
  }
  // Y_1(L/2) = −1.2163 (VALIDATION), so E3 at the centre: µ = (2000/32000)·1.2163² = 0.0925.
  EXPECT_NEAR(fe.designs[0].design.effective_ratio, 2000.0 / kMass * 1.21633 * 1.21633, 2e-4);

  // The tuned FE model re-solved: its vertical-plane modes in 5–15 Hz (E3 low branch, E1 near its
  // own f_opt, E3 high branch) match the analytic tuned beam + absorber system (3 bending modes,
  // rigid bounce and pitch) mode for mode; the E3 branches share the target's shape (MAC).
  ASSERT_EQ(fe.configurations.size(), 3u);
  const FeConfiguration& tuned = fe.configurations[2];
  ASSERT_EQ(tuned.name, "tuned");
  EXPECT_TRUE(tuned.outcome.ok()) << tuned.outcome.status << ": " << tuned.outcome.message;
  const std::vector<double> fe_branches = vertical_modes(tuned, 5.0, 15.0);
  std::vector<double> analytic_branches;
  for (const auto& config : analytic.configurations) {
    if (config.configuration != "tuned") continue;
    for (const double f : config.modes.frequency_hz) {
      if (f >= 5.0 && f <= 15.0) analytic_branches.push_back(f);
    }
  }
  ASSERT_EQ(fe_branches.size(), analytic_branches.size());
  ASSERT_EQ(fe_branches.size(), 3u);
  for (std::size_t i = 0; i < fe_branches.size(); ++i) {
    EXPECT_NEAR(fe_branches[i], analytic_branches[i], 1e-2 * analytic_branches[i])
        << "branch " << i;
  }
  int correlated = 0;
  for (int j = 0; j < tuned.outcome.modal.n_modes(); ++j) correlated += tuned.mac[j] > 0.5;
  EXPECT_EQ(correlated, 2);  // the two E3 branches; E1's mode moves the body little
  // The tuned mounts carry k_opt along z, the other directions as given.
  const Spring& e3 = fe.tuned.springs[fe.items[0].mounts[0].spring];
  EXPECT_NEAR(e3.stiffness[2], fe.designs[0].design.stiffness, 1e-9 * e3.stiffness[2]);
  EXPECT_NEAR(e3.damping[2], fe.designs[0].design.damping, 1e-9 * e3.damping[2]);
  EXPECT_DOUBLE_EQ(e3.stiffness[0], kStiff);
}

TEST(FeDva, ItemOnFourLegsFindsItsMountsAndAveragesTheModeOverThem) {
  // E3 rigid over four legs (RBE2) at x = 11.5, 12.0, 13.0, 13.5 m; each leg on a vertical mount to
  // the beam node above it. µ = m · mean(Y_1(x_j)²)/M (fe_absorber.hpp).
  std::string yaml =
      "point_masses:\n  - {name: E3, position: [12.5, 0, -0.5], mass: 2000, inertia: [300, 250, "
      "350, 0, 0, 0]}\n"
      "  - {name: ballast, node: 3, mass: 10}\n"
      "springs:\n";
  const double xs[4] = {11.5, 12.0, 13.0, 13.5};
  for (int j = 0; j < 4; ++j) {
    const int beam_node = static_cast<int>(std::lround(2.0 * xs[j])) + 1;
    yaml += mount("E3_mount_" + std::to_string(j + 1), "[" + std::to_string(xs[j]) + ", 0, -0.3]",
                  "{node: " + std::to_string(beam_node) + "}", 2.0e6);
  }
  yaml += "rigid_links:\n  - {type: rbe2, name: E3_legs, master: E3, slaves: [";
  for (int j = 0; j < 4; ++j)
    yaml += std::string(j ? ", " : "") + "[" + std::to_string(xs[j]) + ", 0, -0.3]";
  yaml += "]}\n";
  // The legs are points off the beam: add them as mesh nodes through a second mesh group.
  const std::string dir = fresh_directory("fe_dva_legs");
  auto msh = line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kLength, 0, 0), kElements);
  for (int j = 0; j < 4; ++j) {
    msh.nodes.emplace_back(100 + j, Eigen::Vector3d(xs[j], 0, -0.3));
    msh.elements.push_back({15, 4, {100 + j}});
  }
  msh.physical_names.emplace_back(0, 4, "legs");
  msh.write(dir + "/beam.msh");
  write_text(dir + "/model.yaml", beam_yaml(yaml));
  const Model model = read_model(dir + "/model.yaml");

  std::vector<std::string> rigid;
  const std::vector<EquipmentItem> items = find_equipment(model, &rigid);
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].name, "E3");
  EXPECT_EQ(items[0].mounts.size(), 4u);
  EXPECT_EQ(items[0].leg_links.size(), 1u);
  EXPECT_EQ(items[0].item_nodes.size(), 5u);
  ASSERT_EQ(rigid.size(), 1u);
  EXPECT_EQ(rigid[0], "ballast");  // a point mass on a beam node: part of the body

  const Model bare = bare_body(model, items);
  EXPECT_EQ(bare.point_masses.size(), 1u);
  EXPECT_TRUE(bare.springs.empty());
  EXPECT_TRUE(bare.rigid_links.empty());

  const FeDvaReport fe = analyse_fe_dva(model, {});
  const FreeFreeBeam beam(kLength, kMass, kEI);
  double mean_square = 0.0;
  for (const double x : xs) mean_square += std::pow(beam.bending_shape(1, x), 2) / 4.0;
  const double mu =
      2000.0 / (kMass + 10.0) * mean_square;  // the 10 kg ballast sits near the end: ~1e-3 effect
  EXPECT_NEAR(fe.designs[0].design.effective_ratio, mu, 5e-3 * mu);
  EXPECT_EQ(fe.designs[0].design.n_mounts, 4);
  EXPECT_NEAR(fe.designs[0].design.stiffness_per_mount, fe.designs[0].design.stiffness / 4.0, 1e-6);
}

TEST(FeDva, CliWritesTablesAndATunedModelThatReadsBack) {
  const std::string dir = fresh_directory("fe_dva_cli");
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kLength, 0, 0), kElements)
      .write(dir + "/beam.msh");
  write_text(dir + "/model.yaml", beam_yaml(two_items()));
  DvaOptions options;
  options.input_path = dir + "/model.yaml";
  options.out_dir = dir + "/out";
  options.quiet = true;
  ASSERT_EQ(run_dva_job(options), 0);
  std::ifstream csv(dir + "/out/dva.csv");
  std::string header, e3_row;
  std::getline(csv, header);
  std::getline(csv, e3_row);
  EXPECT_EQ(
      header.rfind(
          "name,mass,position,mass_ratio,shape_value,effective_ratio,f_opt_hz,zeta_opt,k_opt,c_opt",
          0),
      0u);
  EXPECT_EQ(e3_row.rfind("E3,2000,12.5,0.0625,", 0), 0u) << e3_row;

  // The tuned model file solves as a model of its own and carries the optimum mounts.
  const Model tuned = read_model(dir + "/out/model_tuned.yaml");
  const FeDvaReport fe = analyse_fe_dva(read_model(dir + "/model.yaml"), {});
  ASSERT_EQ(tuned.springs.size(), 2u);
  EXPECT_NEAR(tuned.springs[0].stiffness[2], fe.designs[0].design.stiffness,
              1e-8 * fe.designs[0].design.stiffness);
  EXPECT_NEAR(tuned.springs[1].stiffness[2], fe.designs[1].design.stiffness,
              1e-8 * fe.designs[1].design.stiffness);
  EXPECT_NEAR(tuned.springs[0].damping[2], fe.designs[0].design.damping,
              1e-8 * fe.designs[0].design.damping);

  // Input errors: a mode beyond the band, a model without mounted items.
  options.mode = 500;
  EXPECT_THROW(run_dva_job(options), InputError);
  write_text(dir + "/bare.yaml", beam_yaml(""));
  options.mode = 0;
  options.input_path = dir + "/bare.yaml";
  EXPECT_THROW(run_dva_job(options), InputError);
}
