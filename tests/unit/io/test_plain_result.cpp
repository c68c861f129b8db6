// The writers of `solve` read only the plain result (core/modal_outcome.hpp): a SolveOutcome built
// here by hand, with no solve, DOF map or post-processing behind it, is written as modes.csv,
// summary.json, modes.unv and the VTK files, and read back. This executable links carbody::io
// alone: the writers need nothing of post/ or pipeline/.
#include <gtest/gtest.h>

#include <carbody/core/error.hpp>
#include <carbody/io/modal_output.hpp>
#include <carbody/io/uff.hpp>
#include <carbody/io/vtk_writer.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

constexpr double kTwoPi = 2.0 * kPi;

/// Two nodes 1 m apart on x (ids 10 and 20), no elements.
Model two_node_model() {
  Model model;
  model.source = "two_nodes.yaml";
  model.mesh.add_node(10, Vec3(0, 0, 0));
  model.mesh.add_node(20, Vec3(1, 0, 0));
  return model;
}

/// Two modes of the two-node model: a rigid translation along z at 0 Hz and a 5 Hz mode with the
/// nodes in anti-phase along z, each with its participation and label.
SolveOutcome two_mode_outcome() {
  SolveOutcome o;
  o.model_file = "two_nodes.yaml";
  o.status = SolveStatus::Ok;
  o.n_nodes = 2;
  o.n_equations = 12;
  o.modal.status = ModalStatus::Converged;
  o.modal.omega2 = Eigen::Vector2d(0.0, std::pow(kTwoPi * 5.0, 2));
  o.modal.relative_residual = Eigen::Vector2d(1e-12, 2e-12);
  o.nodal_modes = Eigen::MatrixXd::Zero(12, 2);
  o.nodal_modes(2, 0) = o.nodal_modes(8, 0) = 0.5;  // UZ of both nodes
  o.nodal_modes(2, 1) = 0.5;
  o.nodal_modes(8, 1) = -0.5;
  o.nodal_modes(4, 1) = o.nodal_modes(10, 1) = 0.25;  // RY of both nodes
  o.participation.generalized_mass = Eigen::Vector2d(1.0, 1.0);
  o.participation.factors = Eigen::MatrixXd::Zero(2, 6);
  o.participation.factors(0, 2) = 2.0;
  o.participation.effective_mass = Eigen::MatrixXd::Zero(2, 6);
  o.participation.effective_mass(0, 2) = 4.0;
  o.participation.cumulative_fraction = Eigen::MatrixXd::Zero(2, 6);
  o.participation.cumulative_fraction.col(2) = Eigen::Vector2d(1.0, 1.0);
  o.participation.reference << 4, 4, 4, 1, 1, 1;
  ModeLabel rigid;
  rigid.label = "rigid: bounce";
  rigid.fraction = 1.0;
  rigid.rigid_fraction = 1.0;
  ModeLabel bending;
  bending.label = "1st vertical bending";
  bending.fraction = 0.75;
  bending.secondary_label = "local: floor";
  bending.secondary_fraction = 0.25;
  bending.beam_fraction = 0.75;
  bending.components[static_cast<int>(ShapeComponent::VerticalBending)] = 0.75;
  bending.components[static_cast<int>(ShapeComponent::Local)] = 0.25;
  o.labels = {rigid, bending};
  o.rigid = {1, 1, true, 0.005, ""};
  o.mass.mass = 4.0;
  o.mass.center_of_mass = Vec3(0.5, 0, 0);
  return o;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(text);
  while (std::getline(in, field, separator)) fields.push_back(field);
  return fields;
}

}  // namespace

TEST(PlainResult, StatusNamesAreTheSummarySpelling) {
  EXPECT_STREQ(to_string(SolveStatus::Ok), "ok");
  EXPECT_STREQ(to_string(SolveStatus::SturmMismatch), "sturm_mismatch");
  EXPECT_STREQ(to_string(SolveStatus::NotConverged), "not_converged");
  EXPECT_STREQ(to_string(SolveStatus::FactorizationFailed), "factorization_failed");
  EXPECT_STREQ(to_string(SolveStatus::RigidModeMismatch), "rigid_mode_mismatch");
  EXPECT_EQ(solve_status(ModalStatus::Converged), SolveStatus::Ok);
  EXPECT_EQ(solve_status(ModalStatus::SturmMismatch), SolveStatus::SturmMismatch);
  EXPECT_EQ(solve_status(ModalStatus::NotConverged), SolveStatus::NotConverged);
  EXPECT_EQ(solve_status(ModalStatus::FactorizationFailed), SolveStatus::FactorizationFailed);
  std::ostringstream out;
  out << SolveStatus::RigidModeMismatch;
  EXPECT_EQ(out.str(), "rigid_mode_mismatch");
}

TEST(PlainResult, ModesCsvFromAHandBuiltResult) {
  std::ostringstream out;
  write_modes_csv(out, two_mode_outcome());
  const std::vector<std::string> lines = split(out.str(), '\n');
  ASSERT_EQ(lines.size(), 3u) << out.str();
  const std::vector<std::string> header = split(lines[0], ',');
  // mode, f, ω², m, 3 × 6 participation columns, residual, 7 label columns, 8 shares.
  ASSERT_EQ(header.size(), 4u + 18u + 1u + 7u + 8u);
  EXPECT_EQ(header[1], "frequency_hz");
  EXPECT_EQ(header[6], "participation_z");
  EXPECT_EQ(header[12], "effective_mass_z");
  EXPECT_EQ(header[23], "label");
  EXPECT_EQ(header[30], "fraction_vertical_bending");
  EXPECT_EQ(header[37], "fraction_local");
  const std::vector<std::string> rigid = split(lines[1], ',');
  const std::vector<std::string> bending = split(lines[2], ',');
  ASSERT_EQ(rigid.size(), header.size());
  ASSERT_EQ(bending.size(), header.size());
  EXPECT_EQ(rigid[0], "1");
  EXPECT_EQ(rigid[1], "0");
  EXPECT_EQ(rigid[6], "2");   // Γ_z
  EXPECT_EQ(rigid[12], "4");  // effective mass z [kg]
  EXPECT_EQ(rigid[18], "1");  // cumulative fraction z
  EXPECT_EQ(rigid[22], "1e-12");
  EXPECT_EQ(rigid[23], "\"rigid: bounce\"");
  EXPECT_EQ(bending[0], "2");
  EXPECT_EQ(bending[1], "5");
  EXPECT_EQ(bending[2], "986.9604401");  // (2π·5 Hz)² [rad²/s²], 10 significant digits
  EXPECT_EQ(bending[23], "\"1st vertical bending\"");
  EXPECT_EQ(bending[24], "0.75");
  EXPECT_EQ(bending[28], "\"local: floor\"");
  EXPECT_EQ(bending[29], "0.25");
  EXPECT_EQ(bending[30], "0.75");  // fraction_vertical_bending
  EXPECT_EQ(bending[37], "0.25");  // fraction_local
}

TEST(PlainResult, SummaryJsonCarriesTheStatusEnumAsText) {
  SolveOutcome o = two_mode_outcome();
  o.status = SolveStatus::RigidModeMismatch;
  o.message = "2 near-zero modes for 1 rigid-body motion";
  const nlohmann::json summary = nlohmann::json::parse(summary_json_text(o));
  EXPECT_EQ(summary.at("status"), "rigid_mode_mismatch");
  EXPECT_EQ(summary.at("message"), o.message);
  EXPECT_EQ(summary.at("solver_status"), "converged");
  EXPECT_EQ(summary.at("modes_found"), 2);
  EXPECT_NEAR(summary.at("frequencies_hz")[1].get<double>(), 5.0, 1e-12);
  EXPECT_EQ(summary.at("labels")[1].at("secondary").at("label"), "local: floor");
  EXPECT_EQ(summary.at("total_mass"), 4.0);
  std::ostringstream table;
  print_mode_table(table, o);
  EXPECT_NE(table.str().find("status: rigid_mode_mismatch - 2 near-zero"), std::string::npos)
      << table.str();
}

TEST(PlainResult, UffAndVtkFromTheNodalShapes) {
  const std::string dir = fresh_directory("plain_result");
  const Model model = two_node_model();
  const SolveOutcome o = two_mode_outcome();
  write_uff_modes(dir + "/modes.unv", model, o);
  const ModeShapeSet read = read_uff(dir + "/modes.unv");
  ASSERT_EQ(read.n_modes(), 2);
  ASSERT_EQ(read.n_points(), 2);
  EXPECT_EQ(read.point_ids, (std::vector<long>{10, 20}));
  EXPECT_NEAR(read.frequency_hz[1], 5.0, 1e-5);
  EXPECT_EQ(read.labels[1], "1st vertical bending (0.75) + local: floor (0.25)");
  ASSERT_EQ(read.n_channels(), 12);
  for (int c = 0; c < read.n_channels(); ++c) {
    // The reader's channel c is node c / 6, DOF c % 6: the row of the nodal shapes.
    EXPECT_EQ(read.channel_point[c], c / 6);
    for (int m = 0; m < 2; ++m)
      EXPECT_NEAR(read.values(c, m), o.nodal_modes(c, m), 1e-6) << "channel " << c;
  }

  write_mode_files(dir, model, o, nullptr);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/modes.vtu"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/modes.pvd"));

  // Shapes of another mesh are refused, naming both sizes.
  SolveOutcome other = o;
  other.nodal_modes = Eigen::MatrixXd::Zero(18, 2);
  try {
    write_mode_files(dir, model, other, nullptr);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("18 rows, the mesh 2 nodes"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(write_uff_modes(dir + "/other.unv", model, other), InputError);
}
