// The carbody executable: exit codes (0 ok, 2 bad input, 3 numerical failure), output files, and
// that a failed run leaves nothing half-written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "../support/cli_run.hpp"
#include "../support/msh_writer.hpp"

using namespace carbody::testing;

namespace {

const char* kModel = R"(mesh: beam.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5e-6, J: 2.5e-6, orientation: [0, 1, 0]}
analysis: {fmax: 10}
)";

std::string make_case(const std::string& name, const std::string& yaml) {
  const std::string dir = fresh_directory(name);
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 20).write(dir + "/beam.msh");
  write_text(dir + "/model.yaml", yaml);
  return dir;
}

}  // namespace

TEST(Cli, SolveWritesModesAndSummary) {
  const std::string dir = make_case("cli_ok", kModel);
  const CliRun run = run_carbody("solve " + dir + "/model.yaml --out " + dir + "/out");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream csv(dir + "/out/modes.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("mode,frequency_hz,omega2,generalized_mass", 0), 0u) << header;
  // Mode labels with their energy shares (post/mode_labels.hpp), one field per header column.
  for (const char* column :
       {",label,label_fraction,", ",secondary_label,secondary_fraction,",
        ",fraction_vertical_bending,",
        ",fraction_breathing,fraction_rhombic,fraction_equipment,fraction_local"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  std::string row;
  while (std::getline(csv, row)) {
    EXPECT_EQ(std::count(row.begin(), row.end(), ','),
              std::count(header.begin(), header.end(), ','))
        << row;
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/summary.json"));
  std::ifstream json(dir + "/out/summary.json");
  std::stringstream text;
  text << json.rdbuf();
  for (const char* key : {"modes_found", "sturm_count", "fmax_hz", "max_residual",
                          "max_orthogonality_error", "rigid_modes", "total_mass", "center_of_mass",
                          "inertia_tensor", "n_nodes", "n_dofs", "timings", "status", "eigensolver",
                          "slices", "peak_rss_gb", "factorization", "sturm_upper"}) {
    EXPECT_NE(text.str().find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
  EXPECT_NE(run.output.find("status: ok"), std::string::npos) << run.output;
}

TEST(Cli, OptionsOverrideTheModelFile) {
  const std::string dir = make_case("cli_options", kModel);
  const CliRun run =
      run_carbody("solve " + dir + "/model.yaml --out " + dir + "/out --fmax 3 --max-modes 7 -q");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(run.output.empty()) << run.output;  // -q
  std::ifstream json(dir + "/out/summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"max_modes\": 7"), std::string::npos) << text.str();
}

TEST(Cli, BadInputGivesExitCodeTwoAndWritesNothing) {
  const std::string dir = make_case(
      "cli_bad", std::string(kModel).replace(std::string(kModel).find("E: 2.1e11, "), 11, ""));
  const CliRun run = run_carbody("solve " + dir + "/model.yaml --out " + dir + "/out");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("'E'"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/modes.csv"));
  const CliRun missing = run_carbody("solve " + dir + "/nothere.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("nothere.yaml"), std::string::npos) << missing.output;
  const CliRun usage = run_carbody("solve");
  EXPECT_EQ(usage.exit_code, 2);
}

TEST(Cli, FormatChoosesTheFilesAndAnUnknownOneIsBadInput) {
  const std::string dir = make_case("cli_format", kModel);
  const CliRun some =
      run_carbody("solve " + dir + "/model.yaml -q --format unv,csv --out " + dir + "/some");
  ASSERT_EQ(some.exit_code, 0) << some.output;
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/some"))
    files.insert(entry.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"modes.csv", "modes.unv", "summary.json"}));

  const CliRun unknown =
      run_carbody("solve " + dir + "/model.yaml --format csv,pdf --out " + dir + "/none");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown format 'pdf'"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("csv, quality, vtk, unv"), std::string::npos) << unknown.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/none"));
}

TEST(Cli, QualityWritesTheReportAndSolveWritesItToo) {
  const std::string dir = make_case("cli_quality", kModel);
  const CliRun run = run_carbody("quality " + dir + "/model.yaml --out " + dir + "/q");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("Beams parallel to their orientation vector"), std::string::npos)
      << run.output;
  std::ifstream json(dir + "/q/quality.json");
  std::stringstream text;
  text << json.rdbuf();
  for (const char* key :
       {"equiangular_skewness", "orthogonal_quality", "warp_angle_deg", "scaled_jacobian"}) {
    EXPECT_NE(text.str().find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
  const CliRun mesh_only = run_carbody("quality " + dir + "/beam.msh");
  EXPECT_EQ(mesh_only.exit_code, 0) << mesh_only.output;
  const CliRun missing = run_carbody("quality " + dir + "/nothere.msh");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

TEST(Cli, ExportWritesADeckAskingForEveryModeOfTheBand) {
  // Free-free beam with a general section: CalculiX needs the equivalent rectangle (a note), and
  // *FREQUENCY asks for the Sturm count of the exported model below --fmax, which a solve of the
  // deck confirms.
  const std::string dir = make_case("cli_export", kModel);
  const CliRun run = run_carbody("export " + dir + "/model.yaml --format inp --out " + dir +
                                 "/model.inp --fmax 10");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(
      run.output.find("approximation: beam group beam: general section written as SECTION=RECT"),
      std::string::npos)
      << run.output;
  std::ifstream deck(dir + "/model.inp");
  std::string line, previous;
  int n_modes = -1;
  while (std::getline(deck, line)) {
    if (previous == "*FREQUENCY") n_modes = std::stoi(line);
    previous = line;
  }
  const CliRun solve =
      run_carbody("solve " + dir + "/model.inp --fmax 10 --out " + dir + "/out -q");
  ASSERT_EQ(solve.exit_code, 0) << solve.output;
  std::ifstream summary(dir + "/out/summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  const std::string json = text.str();
  const std::size_t at = json.find("\"sturm_count\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(n_modes, std::stoi(json.substr(at + 15)));
  EXPECT_GT(n_modes, 6);  // the 6 rigid modes and some bending modes

  EXPECT_EQ(run_carbody("export " + dir + "/model.yaml --format inp").exit_code,
            2);  // --out missing
  EXPECT_EQ(run_carbody("export " + dir + "/model.yaml --format bdf --out x.bdf").exit_code, 2);
}
