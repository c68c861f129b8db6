// `carbody compare` and the UFF files behind it (pipeline/compare_pipeline.hpp, io/uff.hpp):
//  - a result folder compared with itself: mass-weighted MAC = identity (M-orthonormal modes);
//  - the same modes permuted and perturbed by 3 % noise pair back to their originals;
//  - sensors (11 points, 2 mm off the nodes, oblique and axial directions) pair with the FE modes;
//  - a UFF file written by an independent writer (tests/support/uff_reference.py, mm units, single
//    and double precision, 3- and 6-DOF datasets) is read with its shapes and frequencies;
//  - carbody's modes.unv read by that independent reader equals the solve's modes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <carbody/core/error.hpp>
#include <carbody/io/test_modes_csv.hpp>
#include <carbody/io/uff.hpp>
#include <carbody/pipeline/compare_pipeline.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

// A free-free steel beam with unequal bending stiffnesses, 20 elements, modes to 60 Hz.
const char* kBeam = R"(mesh: beam.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5e-6, J: 2.5e-6, orientation: [0, 1, 0]}
analysis: {fmax: 60}
)";

std::string beam_case(const std::string& name) {
  const std::string dir = fresh_directory(name);
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(12, 0, 0), 20).write(dir + "/beam.msh");
  write_text(dir + "/model.yaml", kBeam);
  return dir;
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::string kReference = std::string(CARBODY_SOURCE_DIR) + "/tests/support/uff_reference.py";

}  // namespace

TEST(Compare, IdenticalResultFoldersGiveTheIdentityMassWeightedMac) {
  const std::string dir = beam_case("compare_identity");
  ASSERT_EQ(
      run(std::string(CARBODY_BINARY) + " solve " + dir + "/model.yaml --out " + dir + "/out -q"),
      0);
  ASSERT_EQ(run(std::string(CARBODY_BINARY) + " compare " + dir + "/out " + dir + "/out --out " +
                dir + "/cmp -q"),
            0);
  const nlohmann::json j = nlohmann::json::parse(read_text(dir + "/cmp/compare.json"));
  EXPECT_EQ(j["mac_weighting"], "mass") << j["weighting_reason"];
  const int n = static_cast<int>(j["a"]["modes"].size());
  ASSERT_GE(n, 6);  // flexible modes below 60 Hz, rigid ones left out
  ASSERT_EQ(static_cast<int>(j["pairs"].size()), n);
  const CompareInput a = read_compare_input(dir + "/out", false);
  CompareOptions options;
  const CompareResult result = compare_modes(a, a, options);
  // Single-precision shapes (6 digits): diagonal 1 and off-diagonal 0 to ~1e-9.
  EXPECT_LT((result.mac - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-8);
  for (const ModePair& p : result.pairs) {
    EXPECT_EQ(p.mode_a, p.mode_b);
    EXPECT_FALSE(p.swapped || p.veering);
  }
  const std::string csv = read_text(dir + "/cmp/compare.csv");
  EXPECT_EQ(csv.rfind("mode_a,mode_b,frequency_a_hz,frequency_b_hz,mac", 0), 0u);
  EXPECT_EQ(read_text(dir + "/cmp/mac.csv").rfind("mode_a,b7,", 0), 0u);
}

TEST(Compare, PermutedAndPerturbedModesPairWithTheirOriginals) {
  const std::string dir = beam_case("compare_permuted");
  const SolveOutcome outcome = solve_model(read_model(dir + "/model.yaml"), false);
  ASSERT_TRUE(outcome.ok()) << outcome.message;
  write_uff_modes(dir + "/modes.unv", read_model(dir + "/model.yaml"), outcome);
  CompareInput a = read_compare_input(dir + "/modes.unv", false);
  const int n = a.shapes.n_modes();
  ASSERT_GE(n, 6);
  // B: A's modes in reverse order, each perturbed by 3 % Gaussian noise of its largest value and
  // its frequency by +2 %.
  CompareInput b = a;
  std::mt19937 random(11);
  std::normal_distribution<double> noise(0.0, 0.03);
  for (int m = 0; m < n; ++m) {
    const int source = n - 1 - m;
    const double scale = a.shapes.values.col(source).cwiseAbs().maxCoeff();
    for (int c = 0; c < a.shapes.n_channels(); ++c)
      b.shapes.values(c, m) = a.shapes.values(c, source) + scale * noise(random);
    b.shapes.frequency_hz[m] = 1.02 * a.shapes.frequency_hz[source];
    b.shapes.labels[m] = a.shapes.labels[source];
    b.mode_numbers[m] = m + 1;
  }
  const CompareResult result = compare_modes(a, b, CompareOptions{});
  EXPECT_EQ(result.weighting, "plain");
  ASSERT_EQ(static_cast<int>(result.pairs.size()), n);
  for (const ModePair& p : result.pairs) {
    EXPECT_EQ(p.mode_b, n - 1 - p.mode_a);
    EXPECT_GT(p.mac, 0.8);
    EXPECT_TRUE(p.swapped || n == 1);
  }
}

TEST(Compare, SensorsOffTheNodesPairWithTheFeModes) {
  const std::string dir = beam_case("compare_sensors");
  const Model model = read_model(dir + "/model.yaml");
  const SolveOutcome outcome = solve_model(model, false);
  ASSERT_TRUE(outcome.ok());
  write_uff_modes(dir + "/modes.unv", model, outcome);
  const CompareInput fe = read_compare_input(dir + "/modes.unv", false);
  // 11 sensor points 2 mm beside every second node (of 21); at each a vertical and an oblique (y +
  // x) sensor, values d · u(node), i.e. test data without noise.
  CompareInput test;
  test.path = "sensors";
  ModeShapeSet& s = test.shapes;
  std::vector<std::pair<int, Vec3>> reads;  // (fe point, direction)
  for (int p = 0; p < fe.shapes.n_points() && s.n_points() < 11; p += 2) {
    const int q = s.add_point(1000 + p, fe.shapes.point_coordinates[p] + Vec3(0.0, 0.002, 0.0));
    s.add_channel(q, Vec3::UnitZ(), false);
    s.add_channel(q, Vec3(1.0, 1.0, 0.0), false);
    reads.emplace_back(p, Vec3::UnitZ());
    reads.emplace_back(p, Vec3(1.0, 1.0, 0.0).normalized());
  }
  const std::vector<std::array<int, 3>> axes = fe.shapes.translation_channels();
  s.values.resize(s.n_channels(), fe.shapes.n_modes());
  for (int c = 0; c < s.n_channels(); ++c) {
    const auto& [p, d] = reads[c];
    for (int m = 0; m < fe.shapes.n_modes(); ++m) {
      s.values(c, m) = d.x() * fe.shapes.values(axes[p][0], m) +
                       d.y() * fe.shapes.values(axes[p][1], m) +
                       d.z() * fe.shapes.values(axes[p][2], m);
    }
  }
  s.frequency_hz = fe.shapes.frequency_hz;
  s.damping_ratio.assign(s.n_modes(), 0.01);
  s.labels.assign(s.n_modes(), "");
  for (int m = 0; m < s.n_modes(); ++m) test.mode_numbers.push_back(m + 1);
  CompareOptions options;
  options.tolerance = 0.005;
  const CompareResult result = compare_modes(fe, test, options);
  EXPECT_EQ(result.n_points_matched, 11);
  EXPECT_EQ(result.n_dofs, 22);
  EXPECT_NEAR(result.max_match_distance, 0.002, 1e-12);
  // Every FE mode with motion at the sensors pairs with its own test mode at MAC 1.
  ASSERT_GE(result.pairs.size(), 4u);
  for (const ModePair& p : result.pairs) {
    EXPECT_EQ(p.mode_a, p.mode_b);
    EXPECT_NEAR(p.mac, 1.0, 1e-12);
  }
  // Out of tolerance: nothing to compare, an input error.
  options.tolerance = 0.001;
  EXPECT_THROW(compare_modes(fe, test, options), InputError);
}

TEST(Uff, FileOfAnIndependentWriterIsReadWithItsShapesAndFrequencies) {
  const std::string dir = fresh_directory("uff_independent");
  ASSERT_EQ(run("/usr/bin/python3 " + kReference + " write " + dir + "/test.unv"), 0);
  const ModeShapeSet s = read_uff(dir + "/test.unv");
  ASSERT_EQ(s.n_points(), 12);
  ASSERT_EQ(s.n_modes(), 2);
  EXPECT_NEAR(s.frequency_hz[0], 3.7, 1e-12);
  EXPECT_NEAR(s.frequency_hz[1], 14.8, 1e-12);
  EXPECT_NEAR(s.damping_ratio[0], 0.012, 1e-12);
  EXPECT_NEAR(s.damping_ratio[1], 0.021, 1e-12);
  EXPECT_EQ(s.labels[0], "test mode 1");
  ASSERT_EQ(s.n_channels(), 12 * 6);  // mode 2 is a 6-DOF dataset
  const double length = 1.3;          // [m]; the file is in mm (dataset 164)
  for (int c = 0; c < s.n_channels(); ++c) {
    const int p = s.channel_point[c];
    const int i = p + 1;
    const double x = 0.1 * i;
    EXPECT_EQ(s.point_ids[p], 100 + i);
    EXPECT_NEAR((s.point_coordinates[p] - Vec3(x, 0.02, -0.005)).norm(), 0.0, 1e-9);
    const Vec3& d = s.channel_direction[c];
    const bool rotation = s.channel_rotation[c];
    const Vec3 mode1(0.1 * std::cos(kPi * x / length), 0.0, std::sin(kPi * x / length));
    const double s2 = std::sin(2.0 * kPi * x / length);
    const Vec3 mode2 = rotation ? Vec3(0.001 * i, 0.0, 0.0) : Vec3(0.0, 0.5 * s2, s2);
    // Translations are converted from mm to m; single precision: 6 significant digits.
    EXPECT_NEAR(s.values(c, 0), rotation ? 0.0 : 1e-3 * d.dot(mode1), 1e-8);
    EXPECT_NEAR(s.values(c, 1), rotation ? d.dot(mode2) : 1e-3 * d.dot(mode2), 1e-14);
  }
}

TEST(Uff, CarbodyModesAreReadBackByAnIndependentReader) {
  const std::string dir = beam_case("uff_readback");
  const Model model = read_model(dir + "/model.yaml");
  const SolveOutcome outcome = solve_model(model, false);
  ASSERT_TRUE(outcome.ok());
  write_uff_modes(dir + "/modes.unv", model, outcome);
  ASSERT_EQ(
      run("/usr/bin/python3 " + kReference + " read " + dir + "/modes.unv > " + dir + "/read.json"),
      0);
  const nlohmann::json j = nlohmann::json::parse(read_text(dir + "/read.json"));
  ASSERT_EQ(static_cast<int>(j["nodes"].size()), model.mesh.n_nodes());
  ASSERT_EQ(static_cast<int>(j["modes"].size()), outcome.modal.n_modes());
  for (int node = 0; node < model.mesh.n_nodes(); ++node) {
    const auto& x = j["nodes"][std::to_string(model.mesh.node_id(node))];
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(x[k].get<double>(), model.mesh.coordinates(node)(k), 1e-14);
  }
  for (int m = 0; m < outcome.modal.n_modes(); ++m) {
    const auto& mode = j["modes"][m];
    EXPECT_EQ(mode["mode"], m + 1);
    EXPECT_EQ(mode["characteristic"], 3);
    EXPECT_NEAR(mode["frequency_hz"].get<double>(), frequency_hz(outcome.modal.omega2(m)),
                1e-5 * std::max(1.0, frequency_hz(outcome.modal.omega2(m))));
    EXPECT_EQ(mode["modal_mass"], 1.0);
    EXPECT_EQ(mode["label"], outcome.labels[m].text());
    const Eigen::VectorXd u = outcome.nodal_modes.col(m);
    const double scale = u.cwiseAbs().maxCoeff();
    for (int node = 0; node < model.mesh.n_nodes(); ++node) {
      const auto& values = mode["values"][std::to_string(model.mesh.node_id(node))];
      for (int d = 0; d < 6; ++d)
        EXPECT_NEAR(values[d].get<double>(), u(6 * node + d), 1e-5 * scale);
    }
  }
}

TEST(TestModesCsv, SensorsByNodeIdAndByCoordinatesPairWithTheFeModes) {
  const std::string dir = beam_case("compare_csv");
  const Model model = read_model(dir + "/model.yaml");
  const SolveOutcome outcome = solve_model(model, false);
  ASSERT_TRUE(outcome.ok());
  write_uff_modes(dir + "/modes.unv", model, outcome);
  const CompareInput fe = read_compare_input(dir + "/modes.unv", false);
  // Test data from the FE shapes: at every third node a vertical sensor given by node id and a
  // lateral-oblique one given by coordinates 3 mm off the node, direction "0 1 1" (normalised).
  std::ostringstream csv;
  csv << "# synthetic test\nMode,Frequency_Hz,Damping_Ratio,Label,Node,X,Y,Z,Direction,Value\n";
  csv.precision(12);
  const std::vector<std::array<int, 3>> axes = fe.shapes.translation_channels();
  for (int m = 0; m < fe.shapes.n_modes(); ++m) {
    for (int p = 0; p < fe.shapes.n_points(); p += 3) {
      const Vec3 x = fe.shapes.point_coordinates[p];
      const double uy = fe.shapes.values(axes[p][1], m), uz = fe.shapes.values(axes[p][2], m);
      csv << m + 1 << "," << fe.shapes.frequency_hz[m] << ",0.01,\"mode, " << m + 1 << "\","
          << fe.shapes.point_ids[p] << ",,,,z," << uz << "\n";
      csv << m + 1 << "," << fe.shapes.frequency_hz[m] << ",0.01,\"mode, " << m + 1 << "\",,"
          << x.x() + 0.003 << "," << x.y() << "," << x.z() << ",0 1 1,"
          << (uy + uz) / std::sqrt(2.0) << "\n";
    }
  }
  write_text(dir + "/test.csv", csv.str());
  const CompareInput test = read_compare_input(dir + "/test.csv", true);
  ASSERT_EQ(test.shapes.n_modes(), fe.shapes.n_modes());
  EXPECT_EQ(test.shapes.labels[0], "mode, 1");
  EXPECT_NEAR(test.shapes.damping_ratio[0], 0.01, 1e-15);
  const CompareResult result = compare_modes(fe, test, CompareOptions{});
  EXPECT_EQ(result.n_dofs, 2 * 7);
  ASSERT_GE(result.pairs.size(), 4u);
  for (const ModePair& p : result.pairs) {
    EXPECT_EQ(p.mode_a, p.mode_b);
    EXPECT_NEAR(p.mac, 1.0, 1e-9);
  }
  // A channel without a value in one mode is an input error naming the file.
  write_text(dir + "/bad.csv",
             "mode,frequency_hz,node,direction,value\n1,5,3,z,1.0\n1,5,4,z,0.5\n2,9,3,z,1.0\n");
  try {
    read_test_modes_csv(dir + "/bad.csv");
    ADD_FAILURE() << "no error for a missing value";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.csv: mode 2 has no value"), std::string::npos)
        << error.what();
  }
}
