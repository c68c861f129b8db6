// The parametric ICF coach (include/carbody/generators/coach_generator.hpp) end to end: a very
// coarse coach (h = 0.5 m) generated through the generator API from
// meshes/icf_coach/coach_params.yaml, read back from its model file and solved free-free (and on
// the secondary suspension).
//
// Expected values are computed here from the parameters, not replayed from a past run:
//  - rigid modes: a connected free-free body has exactly 6 (mesh and mounts share nodes);
//  - total mass (formula of the generator header):
//      m = Σ_regions A_r (ρ t_m,r + m_ns,r) + Σ_beams ℓ_g (ρ A_g + m_ns,g) + Σ_items m_k,
//    with the shell areas of the faceted geometry written out below (floor L·W; side walls
//    L·z_c minus windows and doors; roof L × chord length of the arc's n = ceil(arc/h) facets;
//    end walls W·z_c minus the gangway door plus the faceted gable R²/2 (n sin(θ/n) − sin θ));
//  - equipment bounce: an item of mass m on 4 mounts of vertical stiffness k_z each, hung under a
//    body that is rigid but free (mass M_b, inertia J_b about its centre of mass c_b): the mount
//    force is vertical through the item's centre of gravity, so
//      ω² = 4 k_z (1/m + 1/m_b),  1/m_b = 1/M_b + ((r − c_b) × e_z)ᵀ J_b⁻¹ ((r − c_b) × e_z),
//    r the mount centroid; the body's own flexibility lowers this slightly (measured 0.2–1.0 % at
//    h = 0.5 m, test frequencies 2.0–6.8 Hz, first flexible body modes at 9–12 Hz).
//    On a fixed rigid body (1/m_b = 0) it is √(4 k_z / m)/2π, the textbook value.
#include <gtest/gtest.h>

#include <carbody/core/error.hpp>
#include <carbody/generators/coach_generator.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cmath>

#include "../support/msh_writer.hpp"

using namespace carbody;

namespace {

constexpr double kTestElementSize = 0.5;  // [m]: ~2k nodes, solves in seconds

/// A fresh directory (per process: carbody::testing::fresh_directory).
std::string work_directory(const std::string& name) {
  return carbody::testing::fresh_directory(name);
}

/// The default parameters with soft mounts, spread so that no two items share a frequency.
CoachParameters test_parameters() {
  CoachParameters p = read_coach_parameters(std::string(CARBODY_SOURCE_DIR) +
                                            "/meshes/icf_coach/coach_params.yaml");
  const double frequencies[] = {2.0, 2.8, 3.6, 4.4, 5.2, 6.0, 6.8};
  for (std::size_t k = 0; k < p.equipment.size(); ++k) {
    p.equipment[k].suspension_frequency_hz = frequencies[k % 7];
    p.equipment[k].mount_stiffness.reset();
  }
  p.fmax_hz = 12.0;
  return p;
}

struct CoachCase {
  CoachParameters parameters;
  CoachMeshSummary summary;
  Model model;
  SolveOutcome outcome;
};

/// Generated and solved once for all tests of this file.
const CoachCase& coach_case() {
  static const CoachCase c = [] {
    CoachCase result;
    result.parameters = test_parameters();
    CoachGeneratorOptions options;
    options.out_dir = work_directory("coach");
    options.element_size = kTestElementSize;
    result.summary = generate_coach(result.parameters, options);
    result.model = read_model(result.summary.model_path);
    result.outcome = solve_model(result.model, false);
    return result;
  }();
  return c;
}

int ceil_cells(double length, double h) {
  return std::max(1, static_cast<int>(std::ceil(length / h - 1e-9)));
}

/// Shell areas of the faceted geometry, by group (see the header comment).
std::map<std::string, double> expected_shell_areas(const CoachParameters& p, double h) {
  const RoofArc arc = roof_arc(p);
  const int n_arc = ceil_cells(arc.length(), h);
  const double theta = 2.0 * arc.half_angle;
  const double chord_length = 2.0 * n_arc * arc.radius * std::sin(theta / (2.0 * n_arc));
  const double gable =
      0.5 * arc.radius * arc.radius * (n_arc * std::sin(theta / n_arc) - std::sin(theta));
  const int n_windows_per_side = p.window_count + 2 * static_cast<int>(p.extra_windows_x.size());
  const double window_area =
      (p.window_top - p.window_sill) *
      (p.window_count * p.window_width + 2.0 * p.extra_windows_x.size() * p.extra_window_width);
  EXPECT_GT(n_windows_per_side, 0);
  const double side =
      p.length * p.cantrail_height - window_area - 2.0 * p.door_width * p.door_height;
  const double end = p.width * p.cantrail_height - p.end_door_width * p.end_door_height + gable;
  return {{"floor", p.length * p.width},     {"side_wall_left", side}, {"side_wall_right", side},
          {"roof", p.length * chord_length}, {"end_wall_front", end},  {"end_wall_rear", end}};
}

const char* region_of(const std::string& group) {
  if (group == "floor" || group == "roof") return group == "floor" ? "floor" : "roof";
  return group.rfind("side_wall", 0) == 0 ? "side_walls" : "end_walls";
}

}  // namespace

TEST(Coach, FreeFreeHasExactlySixRigidModesAndTheSturmCertificate) {
  const CoachCase& c = coach_case();
  const SolveOutcome& o = c.outcome;
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  EXPECT_EQ(o.rigid.expected, 6);
  EXPECT_EQ(o.rigid.found, 6);
  ASSERT_GE(o.modal.n_modes(),
            7 + 7);  // 6 rigid, 7 equipment bounces (and their rocking) below 12 Hz
  for (int i = 0; i < 6; ++i)
    EXPECT_LT(frequency_hz(o.modal.omega2(i)), 1e-3 * c.parameters.fmax_hz) << "mode " << i + 1;
  EXPECT_GT(frequency_hz(o.modal.omega2(6)),
            1.0);  // the softest mount (2 Hz item) rocks above 1 Hz
  // Rigid modes 1–6 are the six rigid-body motions (post/rigid_basis.hpp), once each, with their
  // direction's whole effective mass (rotations about the principal axes, nearly the global ones).
  const char* names[6] = {"longitudinal", "sway", "bounce", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(o.labels[i].label, std::string("rigid: ") + names[i]) << "mode " << i + 1;
    const double fraction = o.participation.effective_mass(i, i) / o.participation.reference(i);
    EXPECT_NEAR(fraction, 1.0, i < 3 ? 1e-6 : 1e-2) << "mode " << i + 1;
  }
  // Certificate: the modes found below fmax are exactly the Sturm count of K − ω²max M.
  EXPECT_EQ(o.modal.sturm_count, o.modal.n_modes());
  EXPECT_FALSE(o.modal.capped);
  EXPECT_LT(o.modal.max_residual, 1e-6);
}

TEST(Coach, MeshHoldsEveryRegionBeamGroupAndMountGroup) {
  const CoachCase& c = coach_case();
  for (const char* group : {"floor", "side_wall_left", "side_wall_right", "roof", "end_wall_front",
                            "end_wall_rear", "pivots", "secondary_rear", "secondary_front"}) {
    EXPECT_NE(c.model.mesh.find_group(group), nullptr) << group;
  }
  // Every beam group with a section exists (equipment_bearers only where a mount misses a cross
  // member: none in the default layout).
  for (const char* name :
       {"sole_bars", "centre_sill", "cross_bearers", "body_bolsters", "headstocks", "pillars",
        "door_posts", "window_frames", "corner_posts", "waist_rails", "lintels", "door_headers",
        "cantrails", "carlines", "end_carlines", "end_posts", "end_rails", "end_door_headers"}) {
    EXPECT_NE(c.model.mesh.find_group(name), nullptr) << name;
    EXPECT_GT(c.summary.beam_length.count(name) ? c.summary.beam_length.at(name) : 0.0, 0.0)
        << name;
  }
  for (const auto& [name, length] : c.summary.beam_length)
    EXPECT_TRUE(c.parameters.beams.count(name)) << name;
  EXPECT_EQ(c.summary.beam_length.count("equipment_bearers"), 0u);
  for (const auto& item : c.parameters.equipment) {
    for (int i = 1; i <= 4; ++i) {
      const PhysicalGroup* pads = c.model.mesh.find_group(item.name + "_pads_" + std::to_string(i));
      ASSERT_NE(pads, nullptr);
      EXPECT_GE(pads->nodes.size(), 3u) << item.name << " mount " << i;
      EXPECT_EQ(c.model.mesh.find_group(item.name + "_leg_" + std::to_string(i))->nodes.size(), 1u);
    }
    EXPECT_NE(c.model.mesh.find_group(item.name + "_pads"), nullptr);
  }
  // Quads almost everywhere: only the gables under the roof arc are unstructured.
  EXPECT_GT(c.summary.n_quads, 20 * std::max<long>(1, c.summary.n_triangles));
  EXPECT_EQ(c.summary.n_nodes,
            c.outcome.n_nodes - static_cast<long>(c.parameters.equipment.size()));
}

TEST(Coach, TotalMassIsTheSumOverTheParameters) {
  const CoachCase& c = coach_case();
  const CoachParameters& p = c.parameters;
  const double rho = p.steel.rho;
  // Shells from the analytic (faceted) areas.
  double shells = 0.0;
  for (const auto& [group, area] : expected_shell_areas(p, kTestElementSize)) {
    EXPECT_NEAR(c.summary.shell_area.at(group), area, 1e-9 * area) << group;
    const CoachShellRegion& r = p.shells.at(region_of(group));
    shells += area * (rho * r.thickness + r.nonstructural_mass);
  }
  // Beam lengths: the simple groups from the geometry, all groups from the mesh.
  const double L = p.length, W = p.width;
  EXPECT_NEAR(c.summary.beam_length.at("sole_bars"), 2.0 * L, 1e-9 * L);
  EXPECT_NEAR(c.summary.beam_length.at("centre_sill"), L, 1e-9 * L);
  EXPECT_NEAR(c.summary.beam_length.at("cantrails"), 2.0 * L, 1e-9 * L);
  EXPECT_NEAR(c.summary.beam_length.at("headstocks"), 2.0 * W, 1e-9 * W);
  EXPECT_NEAR(c.summary.beam_length.at("body_bolsters"), 2.0 * W, 1e-9 * W);
  const int n_frames = (p.frames_at_window_piers ? p.window_count + 1 : 0) +
                       2 * static_cast<int>(p.extra_frames_x.size());
  EXPECT_NEAR(c.summary.beam_length.at("pillars"), 2.0 * n_frames * p.cantrail_height, 1e-9 * L);
  double beams = 0.0;
  for (const auto& [group, length] : c.summary.beam_length) {
    const CoachBeamSection& b = p.beams.at(group);
    beams += length * (rho * b.area + b.nonstructural_mass);
  }
  double equipment = 0.0;
  for (const auto& item : p.equipment) equipment += item.mass;
  const double expected = shells + beams + equipment;
  EXPECT_NEAR(c.summary.total_mass(), expected, 1e-9 * expected);
  // The assembled mass (rigid-body mass of the element matrices) is the same number.
  EXPECT_NEAR(c.outcome.mass.mass, expected, 1e-8 * expected);
}

TEST(Coach, EquipmentBouncesAtItsMountFrequency) {
  const CoachCase& c = coach_case();
  const SolveOutcome& o = c.outcome;
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  const double M = o.mass.mass;
  const Vec3 centre = o.mass.center_of_mass;
  const Mat3 J_origin =
      o.mass.inertia + M * (centre.squaredNorm() * Mat3::Identity() - centre * centre.transpose());
  for (const auto& item : c.parameters.equipment) {
    const int index = c.model.find_point_mass(item.name);
    ASSERT_GE(index, 0) << item.name;
    const int node = c.model.point_masses[index].node;
    // The mode in which the item's vertical kinetic energy fraction m φ_z² (φᵀMφ = 1) is largest.
    int best = -1;
    double best_fraction = 0.0;
    for (int i = 6; i < o.modal.n_modes(); ++i) {
      const double uz = o.nodal(node, 2, i);
      const double fraction = item.mass * uz * uz;
      if (fraction > best_fraction) best_fraction = fraction, best = i;
    }
    ASSERT_GE(best, 0) << item.name;
    EXPECT_GT(best_fraction, 0.5) << item.name << ": the bounce should be a mode of the item";
    // The rigid free body without the item (parallel-axis theorem about the origin).
    const Vec3 cg = item.center_of_gravity;
    const double M_body = M - item.mass;
    const Vec3 c_body = (M * centre - item.mass * cg) / M_body;
    const Mat3 J_item_origin =
        item.inertia_tensor() +
        item.mass * (cg.squaredNorm() * Mat3::Identity() - cg * cg.transpose());
    const Mat3 J_body =
        J_origin - J_item_origin -
        M_body * (c_body.squaredNorm() * Mat3::Identity() - c_body * c_body.transpose());
    const auto mounts = item.mount_points();
    const Vec3 r = 0.25 * (mounts[0] + mounts[1] + mounts[2] + mounts[3]);
    const Vec3 arm = (r - c_body).cross(Vec3::UnitZ());
    const double body_mobility = 1.0 / M_body + arm.dot(J_body.inverse() * arm);
    const double k_total = 4.0 * item.stiffness_per_mount().z();
    const double f_rigid_support = std::sqrt(k_total / item.mass) / (2.0 * kPi);
    const double f_free_body = std::sqrt(k_total * (1.0 / item.mass + body_mobility)) / (2.0 * kPi);
    const double f = frequency_hz(o.modal.omega2(best));
    EXPECT_NEAR(f_rigid_support, item.suspension_frequency_hz, 1e-9 * f_rigid_support)
        << "the parameter is the bounce frequency on a rigid support";
    // The flexible body is softer than a rigid one: f lies a little below the rigid-free-body value
    // (measured 0.2–1.0 % below at h = 0.5 m, the first flexible body modes being 2–4× higher).
    EXPECT_LE(f, 1.002 * f_free_body) << item.name;
    EXPECT_GE(f, 0.985 * f_free_body)
        << item.name << " (" << item.description << "), energy fraction " << best_fraction
        << ", rigid support " << f_rigid_support << " Hz";
    // The textbook value ignores the body's recoil: a few % off for the heavy items (E3: 4.15 t).
    EXPECT_NEAR(f, f_rigid_support, 0.06 * f_rigid_support) << item.name;
  }
}

TEST(Coach, SuspendedBodyBouncesOnTheSecondarySprings) {
  const CoachCase& c = coach_case();
  Model model = read_model(c.summary.suspended_model_path);
  model.analysis.request = ModalRequest{};
  model.analysis.request.f_high_hz = 2.0;
  const SolveOutcome o = solve_model(model, false);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  EXPECT_EQ(o.rigid.expected, 0);
  EXPECT_EQ(o.rigid.found, 0);
  EXPECT_NEAR(o.mass.mass, c.outcome.mass.mass, 1e-9 * o.mass.mass);
  // Body bounce on 4 springs of k_v (the equipment moves with the body at 2–7 Hz mounts ≫ 1 Hz, so
  // the whole mass takes part): f = √(4 k_v / m)/2π; the body's centre of mass sits within a few
  // cm of the spring centroid, so bounce and pitch barely couple.
  const double k = 4.0 * c.parameters.secondary.k_vertical;
  const double f_bounce = std::sqrt(k / o.mass.mass) / (2.0 * kPi);
  int best = -1;
  double best_z = 0.0;
  for (int i = 0; i < o.modal.n_modes(); ++i) {
    if (o.participation.cumulative_fraction.rows() == 0) break;
    const double z = o.participation.effective_mass(i, 2) / o.participation.reference(2);
    if (z > best_z) best_z = z, best = i;
  }
  ASSERT_GE(best, 0);
  EXPECT_GT(best_z, 0.8);
  EXPECT_NEAR(frequency_hz(o.modal.omega2(best)), f_bounce, 0.03 * f_bounce);
}

TEST(Coach, MountOffTheCrossMembersGetsAnEquipmentBearer) {
  CoachParameters p = test_parameters();
  p.equipment.resize(1);
  p.equipment[0].mount_x = {-9.2,
                            -8.5};  // between the cross bearers at 9.05/8.40 and 9.4185 (door post)
  p.equipment[0].center_of_gravity.x() = -8.85;
  CoachGeneratorOptions options;
  options.out_dir = work_directory("coach_bearer");
  options.element_size = kTestElementSize;
  const CoachMeshSummary summary = generate_coach(p, options);
  ASSERT_EQ(summary.beam_length.count("equipment_bearers"), 1u);
  EXPECT_NEAR(summary.beam_length.at("equipment_bearers"), 2.0 * p.width, 1e-9 * p.width);
  const Model model = read_model(summary.model_path);
  EXPECT_NE(model.mesh.find_group("equipment_bearers"), nullptr);
}

TEST(Coach, BadParametersAreReportedTogether) {
  CoachParameters p = test_parameters();
  p.window_top = p.window_sill - 0.1;  // top below the sill
  p.equipment[0].mount_z = 0.2;        // above the floor
  p.shells["roof"].thickness = -1.0;
  try {
    validate_coach_parameters(p);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("3 problem(s)"), std::string::npos) << message;
    EXPECT_NE(message.find("side_walls.windows.top"), std::string::npos) << message;
    EXPECT_NE(message.find("E1.mount_z"), std::string::npos) << message;
    EXPECT_NE(message.find("shells.roof.thickness"), std::string::npos) << message;
  }
}

TEST(Coach, DefaultParametersMatchThePaperMassAndFirstVerticalBending) {
  // The committed parameters (stiff initial mounts, 25–35 Hz) at h = 0.5 m. References: the seed
  // paper's body mass 37,960 kg and its Table 1 first vertical bending 12.14 Hz (the calibration
  // targets, docs/reference/SEED.md). The coarse mesh is stiffer than the default h = 0.15 m
  // (meshes/icf_coach/README.md: +1.5 % at h = 0.5 m), hence 3 %. The automatic labels
  // (post/mode_labels.hpp) must name the modes.
  CoachParameters p = read_coach_parameters(std::string(CARBODY_SOURCE_DIR) +
                                            "/meshes/icf_coach/coach_params.yaml");
  p.fmax_hz = 13.0;
  CoachGeneratorOptions options;
  options.out_dir = work_directory("coach_default");
  options.element_size = kTestElementSize;
  const CoachMeshSummary summary = generate_coach(p, options);
  const SolveOutcome o = solve_model(read_model(summary.model_path), false);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  EXPECT_NEAR(o.mass.mass, 37960.0, 0.001 * 37960.0);
  ASSERT_EQ(o.labels.size(), static_cast<std::size_t>(o.modal.n_modes()));
  int bending = -1;
  for (int i = 0; i < o.modal.n_modes(); ++i) {
    if (o.labels[i].label == "1st vertical bending") {
      bending = i;
      break;
    }
  }
  ASSERT_GE(bending, 6) << "no mode labelled 1st vertical bending below 13 Hz";
  EXPECT_GT(o.labels[bending].fraction, 0.6) << o.labels[bending].text();
  EXPECT_NEAR(frequency_hz(o.modal.omega2(bending)), 12.14, 0.03 * 12.14);
  // Below it only the racking of the section (Table 1 modes 1–2: side-wall sway, rhombic).
  for (int i = 6; i < bending; ++i)
    EXPECT_EQ(o.labels[i].label, "diagonal distortion") << "mode " << i + 1;
}
