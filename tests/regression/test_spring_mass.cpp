// Two-DOF mass–spring chains, exact (docs/reference/VALIDATION.md "Two-degree-of-freedom
// checks"): m₂ on k₂ carried by m₁ on k₁ to ground has the eigenvalues of
// [[k₁+k₂, −k₂], [−k₂, k₂]] against diag(m₁, m₂):
//   ω² = ( (k₁+k₂)/m₁ + k₂/m₂ ∓ √(((k₁+k₂)/m₁ + k₂/m₂)² − 4 k₁k₂/(m₁m₂)) ) / 2.
// Run end to end through YAML, Gmsh (a mesh holding just two coincident points: zero-length
// springs, as equipment mounts are modelled), assembly and the solver.
#include <gtest/gtest.h>

#include <carbody/pipeline/solve_pipeline.hpp>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

std::pair<double, double> two_dof_omega2(double k1, double k2, double m1, double m2) {
  const double a = (k1 + k2) / m1 + k2 / m2;
  const double root = std::sqrt(a * a - 4.0 * k1 * k2 / (m1 * m2));
  return {(a - root) / 2.0, (a + root) / 2.0};
}

SolveOutcome solve_yaml(const std::string& name, const std::string& yaml) {
  const std::string dir = fresh_directory(name);
  MshFile msh;
  msh.nodes = {{1, Eigen::Vector3d(0, 0, 0)}, {2, Eigen::Vector3d(0, 0, 0)}};
  msh.elements = {{15, 1, {1}}, {15, 2, {2}}};
  msh.physical_names = {{0, 1, "lower"}, {0, 2, "upper"}};
  msh.write(dir + "/points.msh");
  write_text(dir + "/model.yaml", yaml);
  return solve_model(read_model(dir + "/model.yaml"), false);
}

}  // namespace

TEST(SpringMass, TwoDofChainInTranslationIsExact) {
  // m₁ = 500 kg, m₂ = 200 kg, k₁ = 2e6 N/m, k₂ = 8e5 N/m in all three translations.
  const SolveOutcome o = solve_yaml("chain_translation", R"(mesh: points.msh
point_masses:
  - {name: m1, node: 1, mass: 500}
  - {name: m2, node: 2, mass: 200}
springs:
  - {name: k1, from: m1, to: ground, stiffness: [2e6, 2e6, 2e6, 0, 0, 0]}
  - {name: k2, from: m1, to: m2, stiffness: [8e5, 8e5, 8e5, 0, 0, 0]}
analysis: {fmax: 50}
)");
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  const auto [low, high] = two_dof_omega2(2e6, 8e5, 500, 200);
  ASSERT_EQ(o.modal.n_modes(), 6);  // each eigenvalue three times (x, y, z)
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(o.modal.omega2(i), low, 1e-9 * low);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(o.modal.omega2(i), high, 1e-9 * high);
  EXPECT_EQ(o.modal.sturm_count, 6);
  EXPECT_EQ(o.rigid.expected, 0);
  EXPECT_NEAR(o.mass.mass, 700.0, 1e-9);
  // The cumulative effective mass in z reaches the total mass (both modes of a grounded chain).
  EXPECT_NEAR(o.participation.cumulative_fraction(5, 2), 1.0, 1e-9);
}

TEST(SpringMass, TwoDofChainInRotationIsExact) {
  // Rotary inertias J₁ = 30, J₂ = 12 kg·m² about z, torsional springs 5e4 and 2e4 N·m/rad.
  const SolveOutcome o = solve_yaml("chain_rotation", R"(mesh: points.msh
point_masses:
  - {name: m1, node: 1, mass: 0, inertia: [0, 0, 30, 0, 0, 0]}
  - {name: m2, node: 2, mass: 0, inertia: [0, 0, 12, 0, 0, 0]}
springs:
  - {name: k1, from: m1, to: ground, stiffness: [0, 0, 0, 0, 0, 5e4]}
  - {name: k2, from: m1, to: m2, stiffness: [0, 0, 0, 0, 0, 2e4]}
analysis: {fmax: 20}
)");
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  const auto [low, high] = two_dof_omega2(5e4, 2e4, 30, 12);
  ASSERT_EQ(o.modal.n_modes(), 2);
  EXPECT_NEAR(o.modal.omega2(0), low, 1e-9 * low);
  EXPECT_NEAR(o.modal.omega2(1), high, 1e-9 * high);
  EXPECT_EQ(o.n_equations, 2);  // everything without mass or stiffness removed
}

TEST(SpringMass, FloatingMassIsReportedAsAMechanism) {
  // m1 is held to ground, m2 (at the same point) is attached to nothing: its three translations
  // are zero-frequency modes, but no rigid-body motion of the whole model is free (every one moves
  // m1 against its spring): a mechanism at m2's node.
  const SolveOutcome o = solve_yaml("mechanism", R"(mesh: points.msh
point_masses:
  - {name: m1, node: 1, mass: 10}
  - {name: m2, node: 2, mass: 10}
springs:
  - {name: k, from: m1, to: ground, stiffness: [1e4, 1e4, 1e4, 0, 0, 0]}
analysis: {fmax: 20}
)");
  EXPECT_EQ(o.status, SolveStatus::RigidModeMismatch);
  EXPECT_EQ(o.rigid.found, 3);
  EXPECT_EQ(o.rigid.expected, 0);
  EXPECT_NE(o.rigid.diagnosis.find("node 2"), std::string::npos) << o.rigid.diagnosis;
}
