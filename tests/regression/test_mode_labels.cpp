// Automatic mode labels on cases where the answer is known (post/mode_labels.hpp):
//  - a free-free rectangular bar (Iy < Iz): 6 rigid modes, then vertical bending (x–z) before
//    lateral bending (x–y), the 2nd vertical bending, and the beam's torsion modes;
//  - a beam carrying a mass on a soft spring: the mode at √(k/m)/2π is the equipment mode;
//  - a beam carrying a heavy mass on a stiff mount: the item rides with the 1st bending, which
//    stays "1st vertical bending" (equipment energy is the motion relative to the section);
//  - a free-free thin-walled square box tube of shells: bending pair, torsion at Bredt's value,
//    cross-section distortion and breathing modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <carbody/pipeline/solve_pipeline.hpp>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

SolveOutcome solve_text(const std::string& name, const std::string& yaml, const MshFile* msh,
                        const std::string& geo = "") {
  const std::string dir = fresh_directory(name);
  if (msh) msh->write(dir + "/mesh.msh");
  if (!geo.empty()) write_text(dir + "/mesh.geo", geo);
  write_text(dir + "/model.yaml", yaml);
  return solve_model(read_model(dir + "/model.yaml"), false);
}

int first_mode_with(const SolveOutcome& o, const std::string& label) {
  for (std::size_t i = 0; i < o.labels.size(); ++i) {
    if (o.labels[i].label == label) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

TEST(ModeLabels, FreeFreeBarRigidBendingAndTorsion) {
  // 20 m steel bar 0.06 (vertical) × 0.1 (lateral): vertical bending first.
  const MshFile msh = line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 40);
  const SolveOutcome o = solve_text("labels_bar", R"(mesh: mesh.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5.0e-6, J: 4.0e-6, orientation: [0, 1, 0]}
analysis: {fmax: 70}
)",
                                    &msh);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  ASSERT_GE(o.labels.size(), 10u);
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(o.labels[i].label.rfind("rigid: ", 0), 0u) << o.labels[i].label;
  EXPECT_EQ(o.labels[6].label, "1st vertical bending");
  EXPECT_EQ(o.labels[7].label, "1st lateral bending");
  EXPECT_GT(o.labels[6].fraction, 0.9);
  const int second = first_mode_with(o, "2nd vertical bending");
  ASSERT_GT(second, 7);
  // βL ratio (7.8532 / 4.7300)² = 2.7565 between the 2nd and 1st vertical bending.
  EXPECT_NEAR(o.modal.omega2(second) / o.modal.omega2(6), std::pow(7.8532046241 / 4.7300407449, 4),
              0.01 * 7.6);
  const int torsion = first_mode_with(o, "1st torsion");
  ASSERT_GT(torsion, 0);
  // Free-free torsion of the bar: f = 1/(2L) √(GJ/(ρ I_p)).
  const double G = 2.1e11 / 2.6;
  EXPECT_NEAR(frequency_hz(o.modal.omega2(torsion)),
              1.0 / 40.0 * std::sqrt(G * 4.0e-6 / (7850 * 6.8e-6)),
              0.005 * 1.0 / 40.0 * std::sqrt(G * 4.0e-6 / (7850 * 6.8e-6)));
}

TEST(ModeLabels, MassOnASoftSpringIsTheEquipmentMode) {
  // 300 kg on k = 300·(2π·2)² N/m vertically under the centre of a stiff bar: f ≈ 2 Hz.
  MshFile msh = line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 20);
  const double k = 300.0 * std::pow(2 * kPi * 2.0, 2);
  std::ostringstream yaml;
  yaml << R"(mesh: mesh.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.05, Iy: 4.0e-3, Iz: 4.0e-3, J: 8.0e-3, orientation: [0, 1, 0]}
point_masses:
  - {name: box, position: [10, 0, -0.5], mass: 300, inertia: [20, 20, 20, 0, 0, 0]}
springs:
  - {name: mount, from: box, to: [10, 0, 0], stiffness: [)"
       << k << ", " << k << ", " << k << R"(, 1e5, 1e5, 1e5]}
analysis: {fmax: 3}
)";
  const SolveOutcome o = solve_text("labels_equipment", yaml.str(), &msh);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  const int equipment = first_mode_with(o, "equipment: box");
  ASSERT_GE(equipment, 6);
  EXPECT_GT(o.labels[equipment].fraction, 0.8);
  EXPECT_NEAR(frequency_hz(o.modal.omega2(equipment)), 2.0, 0.1);
}

TEST(ModeLabels, HeavyItemOnAStiffMountRidesWithTheBending) {
  // 20 m beam, 942 kg (ρA L); an item of the same mass 0.3 m under the centre on a stiff mount:
  // √(k/m)/2π = 60 Hz ≫ the 1st bending (0.80 Hz without the item, lower with it).
  // The item carries about a fifth of the kinetic energy of the bending mode (it sits at the
  // antinode), yet it only rides along: the bending share counts it, the equipment share not.
  MshFile msh = line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 40);
  const double m = 7850.0 * 0.006 * 20.0, k = m * std::pow(2 * kPi * 60.0, 2);
  std::ostringstream yaml;
  yaml << R"(mesh: mesh.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5.0e-6, J: 4.0e-6, orientation: [0, 1, 0]}
point_masses:
  - {name: item, position: [10, 0, -0.3], mass: )"
       << m << R"(, inertia: [10, 10, 10, 0, 0, 0]}
springs:
  - {name: mount, from: item, to: [10, 0, 0], stiffness: [)"
       << k << ", " << k << ", " << k << R"(, 1e7, 1e7, 1e7]}
analysis: {fmax: 3}
)";
  const std::string dir = fresh_directory("labels_riding_item");
  msh.write(dir + "/mesh.msh");
  write_text(dir + "/model.yaml", yaml.str());
  const Model model = read_model(dir + "/model.yaml");
  const SolveOutcome o = solve_model(model, false);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  ASSERT_GE(o.labels.size(), 7u);
  const ModeLabel& bending = o.labels[6];
  EXPECT_EQ(bending.label, "1st vertical bending") << bending.text();
  EXPECT_GT(bending.fraction, 0.9);
  EXPECT_LT(bending.equipment_fraction, 0.05);
  // The item's absolute share m |φ|² (φᵀMφ = 1) is above 0.15: an absolute-energy criterion would
  // put the bending share below 0.85 and the equipment share above 0.15.
  const Eigen::VectorXd phi = o.nodal_modes.col(6);
  const int node = model.point_masses.at(0).node;
  EXPECT_GT(m * phi.segment<3>(kDofsPerNode * node).squaredNorm(), 0.15);
  // The shares partition the elastic energy.
  double sum = 0.0;
  for (double c : bending.components) sum += c;
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(ModeLabels, BoxTubeBendingTorsionDistortionAndBreathing) {
  // Free-free steel box tube 20 × 2 × 2 m, walls 50 mm, 0.5 m quads.
  // Bredt torsion: J = 4 A_m² t / s = 0.4 m⁴, I_p = 2 I = 0.5333 m⁴ → f = 1/(2L) √(GJ/(ρ I_p))
  // = 69.4 Hz (thin-wall theory, error O(t/b) = 2.5 %).
  const std::string geo = R"(L = 20; b = 2; h = 0.5;
Point(1) = {0, -b/2, -b/2}; Point(2) = {0, b/2, -b/2}; Point(3) = {0, b/2, b/2}; Point(4) = {0, -b/2, b/2};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Transfinite Curve{1:4} = b/h + 1;
out[] = Extrude {L, 0, 0} { Line{1:4}; Layers{L/h}; Recombine; };
Physical Surface("walls") = {out[1], out[5], out[9], out[13]};
)";
  const SolveOutcome o = solve_text("labels_box", R"(mesh: mesh.geo
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
shells:
  - {group: walls, material: steel, thickness: 0.05}
analysis: {fmax: 75}
)",
                                    nullptr, geo);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  EXPECT_EQ(o.rigid.found, 6);
  for (const char* label : {"1st vertical bending", "1st lateral bending", "1st torsion",
                            "diagonal distortion", "breathing"}) {
    EXPECT_GE(first_mode_with(o, label), 6) << label;
  }
  const int torsion = first_mode_with(o, "1st torsion");
  ASSERT_GE(torsion, 0);
  EXPECT_NEAR(frequency_hz(o.modal.omega2(torsion)), 69.4, 0.04 * 69.4);
  // The lowest flexible mode of an undiaphragmed box is the cross-section distortion.
  EXPECT_EQ(o.labels[6].label, "diagonal distortion");
  EXPECT_GT(o.labels[6].fraction, 0.5) << o.labels[6].text();
  const int breathing = first_mode_with(o, "breathing");
  ASSERT_GE(breathing, 6);
  EXPECT_GT(o.labels[breathing].fraction, 0.5) << o.labels[breathing].text();
  for (int i = 6; i < static_cast<int>(o.labels.size()); ++i) {
    double sum = 0.0;
    for (double c : o.labels[i].components) {
      EXPECT_GE(c, -1e-12);
      sum += c;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << "mode " << i + 1 << ": " << o.labels[i].text();
  }
}
