// Hostile inputs through the carbody executable, one test per input that once crashed, hung,
// was accepted or was reported as a numerical failure: each must now be exit 2 with a message
// naming the file and line (or key, entity, option), and leave no file in the output directory
// (core/limits.hpp, core/yaml_reader.hpp, io/msh_check.hpp, core/atomic_file.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody::testing;
namespace fs = std::filesystem;

namespace {

struct CliRun {
  int exit_code;
  std::string output;  // stdout + stderr
  double seconds;
};

CliRun run_carbody(const std::string& arguments) {
  static int counter = 0;
  const std::string log =
      fs::temp_directory_path() /
      ("carbody_hostile_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".log");
  const std::string command = std::string(CARBODY_BINARY) + " " + arguments + " > " + log + " 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(log);
  // A signal (a crash) is reported as -1, never mistaken for an exit code.
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str(), seconds};
}

/// No file at all under `dir` (absent or empty), and no temporary anywhere under `root`.
void expect_nothing_written(const std::string& dir, const std::string& root) {
  std::error_code error;
  if (fs::exists(dir, error)) {
    for (const auto& entry : fs::recursive_directory_iterator(dir))
      ADD_FAILURE() << "left behind: " << entry.path();
  }
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << "temporary left behind: " << entry.path();
  }
}

/// Runs `arguments` (with DIR replaced by the case directory): exit 2, every needle in the
/// message, nothing written to DIR/out.
void expect_rejected(const std::string& dir, std::string arguments,
                     const std::vector<std::string>& needles) {
  for (std::size_t at; (at = arguments.find("DIR")) != std::string::npos;)
    arguments.replace(at, 3, dir);
  const CliRun run = run_carbody(arguments);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  for (const auto& needle : needles)
    EXPECT_NE(run.output.find(needle), std::string::npos)
        << "'" << needle << "' in: " << run.output;
  expect_nothing_written(dir + "/out", dir);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Lines: 1 mesh, 3 steel, 5 beam entry, 7 point mass, 9 spring, 10 analysis.
const char* kModel = R"(mesh: beam.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5e-6, J: 2.5e-6, orientation: [0, 1, 0]}
point_masses:
  - {name: box, position: [10, 0, -0.5], mass: 100}
springs:
  - {name: mount, from: box, to: {node: 11}, stiffness: [1e6, 1e6, 1e6, 1e4, 1e4, 1e4]}
analysis: {fmax: 10}
)";

/// DIR with beam.msh (20 beams, nodes 1..21) and model.yaml = kModel with `from` → `to`.
std::string yaml_case(const std::string& name, const std::string& from, const std::string& to) {
  const std::string dir = fresh_directory("hostile_" + name);
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 20).write(dir + "/beam.msh");
  write_text(dir + "/model.yaml", from.empty() ? kModel : replaced(kModel, from, to));
  return dir;
}

void expect_yaml_rejected(const std::string& name, const std::string& from, const std::string& to,
                          const std::vector<std::string>& needles) {
  const std::string dir = yaml_case(name, from, to);
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q", needles);
}

// A beam mesh (MSH 2.2 ASCII) whose node and element lines are given verbatim: line 10 is the
// first node line; with 3 nodes, line 16 is the first element line.
std::string msh_with_elements(const std::string& nodes, const std::string& elements, int n_nodes,
                              int n_elements) {
  return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n1 1 \"beam\"\n$EndPhysicalNames"
         "\n$Nodes\n" +
         std::to_string(n_nodes) + "\n" + nodes + "$EndNodes\n$Elements\n" +
         std::to_string(n_elements) + "\n" + elements + "$EndElements\n";
}

const char* kThreeNodes = "1 0 0 0\n2 1 0 0\n3 2 0 0\n";

std::string msh_case(const std::string& name, const std::string& msh) {
  const std::string dir = fresh_directory("hostile_" + name);
  write_text(dir + "/beam.msh", msh);
  write_text(dir + "/model.yaml", kModel);
  return dir;
}

// Lines 6 EIGRL, 7 MAT1, 8 PBAR, 9-11 GRID, 12-13 CBAR, 14 SPC1.
const char* kDeck =
    "SOL 103\nCEND\nSPC = 1\nMETHOD = 1\nBEGIN BULK\nEIGRL,1,,100.\n"
    "MAT1,1,2.1+11,,.3,7850.\nPBAR,1,1,1.-4,1.-8,1.-8,2.-8\n"
    "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\n"
    "CBAR,1,1,1,2,0.,1.,0.\nCBAR,2,1,2,3,0.,1.,0.\nSPC1,1,123456,1\nENDDATA\n";

std::string deck_case(const std::string& name, const std::string& from, const std::string& to) {
  const std::string dir = fresh_directory("hostile_" + name);
  write_text(dir + "/deck.bdf", replaced(kDeck, from, to));
  return dir;
}

// A spring-mass chain (Abaqus/CalculiX): lines 2-4 nodes, 11-13 *SPRING, 16-17 GENERATE.
const char* kInp =
    "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 2, 0, 0\n*ELEMENT, TYPE=SPRINGA, ELSET=K\n1, 1, 2\n2, 2, 3\n"
    "*ELEMENT, TYPE=MASS, ELSET=M\n11, 2\n12, 3\n*SPRING, ELSET=K\n\n40000.\n*MASS, ELSET=M\n2.5\n"
    "*NSET, NSET=ALL, GENERATE\n1, 3\n*BOUNDARY\n1, 1\nALL, 2, 3\n*STEP\n*FREQUENCY\n5, , 50\n"
    "*END STEP\n";

std::string inp_case(const std::string& name, const std::string& from, const std::string& to) {
  const std::string dir = fresh_directory("hostile_" + name);
  write_text(dir + "/deck.inp", replaced(kInp, from, to));
  return dir;
}

std::string source(const std::string& relative) {
  return std::string(CARBODY_SOURCE_DIR) + "/" + relative;
}

/// A run that succeeds although the input holds a byte that is not UTF-8: summary.json complete
/// and parseable (the byte replaced), no temporary left.
void expect_solved_with_complete_summary(const std::string& dir, const std::string& input) {
  const CliRun run = run_carbody("solve " + dir + "/" + input + " --out " + dir + "/out -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ifstream json(dir + "/out/summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"status\""), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\xef\xbf\xbd"), std::string::npos) << "U+FFFD for the bad byte";
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace

// --- YAML model file: numbers, ids, keys ---------------------------------------------------------

TEST(HostileYaml, InfiniteYoungsModulus) {
  expect_yaml_rejected("E_inf", "E: 2.1e11", "E: .inf",
                       {"model.yaml:3", "material 'steel'.E", "finite"});
}

TEST(HostileYaml, NoMassAnywhere) {
  const std::string dir = fresh_directory("hostile_rho_zero");
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 20).write(dir + "/beam.msh");
  write_text(dir + "/model.yaml",
             replaced(replaced(kModel, "rho: 7850", "rho: 0"), "mass: 100", "mass: 0"));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q", {"model.yaml", "no mass"});
}

TEST(HostileYaml, HugeShellThickness) {
  const std::string dir = fresh_directory("hostile_thickness");
  MshFile plate;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) plate.nodes.emplace_back(1 + i + 3 * j, Eigen::Vector3d(i, j, 0));
  plate.elements = {{3, 1, {1, 2, 5, 4}}, {3, 1, {2, 3, 6, 5}}};
  plate.physical_names = {{2, 1, "plate"}};
  plate.write(dir + "/plate.msh");
  write_text(dir + "/model.yaml",
             "mesh: plate.msh\nmaterials:\n  steel: {E: 2.1e11, nu: 0.3, rho: 7850}\n"
             "shells:\n  - {group: plate, material: steel, thickness: 1e308}\n");
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q",
                  {"model.yaml", "shell group 'plate'", "thickness", "1e+308"});
}

TEST(HostileYaml, PointMassFarAway) {
  expect_yaml_rejected("mass_far", "position: [10, 0, -0.5]", "position: [1e300, 0, 0]",
                       {"model.yaml:7", "position", "coordinate"});
}

TEST(HostileYaml, InfiniteSpringStiffness) {
  expect_yaml_rejected("k_inf", "stiffness: [1e6,", "stiffness: [.inf,",
                       {"model.yaml:9", "stiffness", "finite"});
}

TEST(HostileYaml, InfiniteRotationalSpringStiffness) {
  expect_yaml_rejected("krz_inf", "1e4, 1e4, 1e4]", "1e4, 1e4, .inf]",
                       {"model.yaml:9", "stiffness", "finite"});
}

TEST(HostileYaml, NanSpringStiffness) {
  expect_yaml_rejected("k_nan", "1e4, 1e4, 1e4]", "1e4, 1e4, .nan]",
                       {"model.yaml:9", "stiffness", "finite"});
}

TEST(HostileYaml, ZeroSpringStiffness) {
  expect_yaml_rejected("k_zero", "[1e6, 1e6, 1e6, 1e4, 1e4, 1e4]", "[0, 0, 0, 0, 0, 0]",
                       {"model.yaml", "spring 'mount'", "zero"});
}

TEST(HostileYaml, OverflowingTorsionConstant) {
  expect_yaml_rejected("J_overflow", "J: 2.5e-6", "J: 1e400", {"model.yaml:5", "J", "finite"});
}

TEST(HostileYaml, HugeFmax) {
  expect_yaml_rejected("fmax_huge", "fmax: 10", "fmax: 1e300",
                       {"model.yaml", "analysis: fmax", "frequency"});
}

TEST(HostileYaml, InfiniteFmax) {
  expect_yaml_rejected("fmax_inf", "fmax: 10", "fmax: .inf",
                       {"model.yaml:10", "analysis.fmax", "finite"});
}

TEST(HostileYaml, HugeMaxModes) {
  expect_yaml_rejected("max_modes", "fmax: 10", "fmax: 10, max_modes: 1e300",
                       {"model.yaml:10", "analysis.max_modes", "integer"});
}

TEST(HostileYaml, NegativeNodeTolerance) {
  expect_yaml_rejected("tolerance", "fmax: 10", "fmax: 10, node_tolerance: -1",
                       {"model.yaml:10", "node_tolerance", "tolerance"});
}

TEST(HostileYaml, NodeIdBeyond64Bits) {
  expect_yaml_rejected("node_2_63", "position: [10, 0, -0.5]", "node: 9223372036854775808",
                       {"model.yaml:7", "node", "9223372036854775808", "id"});
}

TEST(HostileYaml, DuplicateKey) {
  expect_yaml_rejected("duplicate", "analysis: {fmax: 10}\n",
                       "analysis: {fmax: 10}\nmesh: other.msh\n",
                       {"model.yaml:11", "'mesh'", "twice"});
}

// --- .msh: checked before libgmsh reads it ------------------------------------------------------

TEST(HostileMsh, TagCountDoesNotMatchTheTags) {
  const std::string dir =
      msh_case("msh_tags", msh_with_elements(kThreeNodes, "1 1 2 1 1 1 2\n7 1 6 1 1 2 7\n", 3, 2));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q",
                  {"beam.msh:17", "element 7", "6 tags"});
}

TEST(HostileMsh, TagCountDoesNotMatchTheTagsInQuality) {
  const std::string dir = msh_case(
      "msh_tags_quality", msh_with_elements(kThreeNodes, "1 1 2 1 1 1 2\n7 1 6 1 1 2 7\n", 3, 2));
  expect_rejected(dir, "quality DIR/beam.msh --out DIR/out", {"beam.msh:17", "element 7"});
}

TEST(HostileMsh, ElementWithoutItsNodes) {
  const std::string dir =
      msh_case("msh_no_nodes", msh_with_elements(kThreeNodes, "1 1 2 1 1 1 2\n2 1 2 1 1\n", 3, 2));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q", {"beam.msh:17", "element 2"});
}

TEST(HostileMsh, NodeIdBeyond32Bits) {
  const std::string dir =
      msh_case("msh_node_2_32",
               msh_with_elements("1 0 0 0\n4294967297 1 0 0\n", "1 1 2 1 1 1 4294967297\n", 2, 1));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q",
                  {"beam.msh:11", "node id 4294967297"});
}

TEST(HostileMsh, NanCoordinate) {
  const std::string dir = msh_case(
      "msh_nan", msh_with_elements("1 0 0 0\n2 nan 0 0\n3 2 0 0\n", "1 1 2 1 1 1 2\n", 3, 1));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q",
                  {"beam.msh:11", "coordinate", "nan"});
}

TEST(HostileMsh, InfiniteCoordinate) {
  const std::string dir = msh_case(
      "msh_inf", msh_with_elements("1 0 0 0\n2 1 0 0\n3 0 inf 0\n", "1 1 2 1 1 1 2\n", 3, 1));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q",
                  {"beam.msh:12", "coordinate", "inf"});
}

TEST(HostileMsh, NodeCountBeyondTheSection) {
  const std::string dir =
      msh_case("msh_count", msh_with_elements(kThreeNodes, "1 1 2 1 1 1 2\n", 5, 1));
  expect_rejected(dir, "solve DIR/model.yaml --out DIR/out -q", {"beam.msh:13", "node line"});
}

// --- Nastran bulk data --------------------------------------------------------------------------

TEST(HostileBdf, OverflowingPbarInertia) {
  const std::string dir = deck_case("pbar_I1", "PBAR,1,1,1.-4,1.-8", "PBAR,1,1,1.-4,1.+400");
  expect_rejected(dir, "solve DIR/deck.bdf --out DIR/out -q", {"deck.bdf:8", "PBAR", "I1"});
}

TEST(HostileBdf, ThruBeyondTheIdRange) {
  const std::string dir = deck_case("thru_max", "SPC1,1,123456,1\n",
                                    "SPC1,1,123456,1\nSPC1,1,23456,2,THRU,9223372036854775807\n");
  expect_rejected(dir, "solve DIR/deck.bdf --out DIR/out -q", {"deck.bdf:15", "SPC1", "THRU"});
}

TEST(HostileBdf, LongThruRangeIsBoundedByTheGrids) {
  const std::string dir =
      deck_case("thru_long", "SPC1,1,123456,1\n", "SPC1,1,123456,1\nSPC1,1,1,2,THRU,2000000000\n");
  const CliRun run = run_carbody("solve " + dir + "/deck.bdf --out " + dir + "/out -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_LT(run.seconds, 10.0) << "THRU over 2e9 ids must not loop over them";
}

TEST(HostileBdf, GridIdBeyond64Bits) {
  const std::string dir =
      deck_case("grid_2_63", "GRID,3,,2.,0.,0.\n", "GRID,9223372036854775808,,2.,0.,0.\n");
  expect_rejected(dir, "solve DIR/deck.bdf --out DIR/out -q", {"deck.bdf:11", "GRID"});
}

TEST(HostileBdf, IncludeOfADevice) {
  const std::string dir = deck_case("bdf_dev_zero", "ENDDATA", "INCLUDE '/dev/zero'\nENDDATA");
  expect_rejected(dir, "solve DIR/deck.bdf --out DIR/out -q", {"/dev/zero", "not a regular file"});
}

TEST(HostileBdf, NonUtf8ByteInAnUnknownCard) {
  const std::string dir = deck_case("bdf_latin1", "ENDDATA", "FOO\xe9,1,2\nENDDATA");
  expect_solved_with_complete_summary(dir, "deck.bdf");
}

// --- Abaqus / CalculiX input --------------------------------------------------------------------

TEST(HostileInp, GenerateOverTwoBillionIds) {
  const std::string dir = inp_case("generate", "GENERATE\n1, 3\n", "GENERATE\n1, 2000000000\n");
  expect_rejected(dir, "solve DIR/deck.inp --out DIR/out -q", {"deck.inp:17", "GENERATE"});
}

TEST(HostileInp, ZeroSpringStiffness) {
  const std::string dir = inp_case("spring_zero", "\n40000.\n", "\n0.\n");
  expect_rejected(dir, "solve DIR/deck.inp --out DIR/out -q", {"deck.inp", "spring", "zero"});
}

TEST(HostileInp, NodeIdBeyond64Bits) {
  const std::string dir = inp_case("inp_2_63", "3, 2, 0, 0\n", "9223372036854775808, 2, 0, 0\n");
  expect_rejected(dir, "solve DIR/deck.inp --out DIR/out -q", {"deck.inp:4", "node number"});
}

TEST(HostileInp, IncludeOfADevice) {
  const std::string dir = inp_case("inp_dev_zero", "*STEP\n", "*INCLUDE, INPUT=/dev/zero\n*STEP\n");
  expect_rejected(dir, "solve DIR/deck.inp --out DIR/out -q", {"/dev/zero", "not a regular file"});
}

TEST(HostileInp, NonUtf8ByteInAnUnknownKeyword) {
  const std::string dir = inp_case("inp_latin1", "*STEP\n", "*FOO\xe9\n*STEP\n");
  expect_solved_with_complete_summary(dir, "deck.inp");
}

// --- ride and dva -------------------------------------------------------------------------------

TEST(HostileRide, InfiniteSpeed) {
  const std::string dir = fresh_directory("hostile_speed_inf");
  expect_rejected(dir,
                  "ride " + source("meshes/examples/ride/initial.yaml") +
                      " --speeds 110:inf:10 --out DIR/out -q",
                  {"--speeds", "speed", "finite"});
}

TEST(HostileRide, TinySpeedStep) {
  const std::string dir = fresh_directory("hostile_speed_step");
  expect_rejected(dir,
                  "ride " + source("meshes/examples/ride/initial.yaml") +
                      " --speeds 110:130:1e-9 --out DIR/out -q",
                  {"--speeds", "at most"});
}

TEST(HostileRide, SpeedBeyondTheRange) {
  const std::string dir = fresh_directory("hostile_speed_range");
  expect_rejected(dir,
                  "ride " + source("meshes/examples/ride/initial.yaml") +
                      " --speeds 1:100000:1 --out DIR/out -q",
                  {"--speeds", "100000"});
}

TEST(HostileDva, UnknownStudyItemWritesNothing) {
  const std::string dir = fresh_directory("hostile_study_item");
  expect_rejected(dir,
                  "dva " + source("meshes/examples/vehicle/vehicle.yaml") +
                      " --study --study-item E99 --out DIR/out -q",
                  {"--study-item", "E99"});
}

// --- a point mass attached to nothing: the same in every reader ----------------------------------
// Its node's translations are zero-frequency modes no rigid motion of the model explains: status
// rigid_mode_mismatch (exit 3, as in SpringMass.FloatingMassIsReportedAsAMechanism), the
// diagnosis naming that node. A model that is one free mass has its three rigid translations.

/// Exit 3, rigid_mode_mismatch, the diagnosis naming `node` first.
void expect_mechanism_at(const std::string& input, const std::string& node) {
  const CliRun run = run_carbody("solve " + input + " --out " +
                                 fs::path(input).parent_path().string() + "/out -q");
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("rigid_mode_mismatch"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("the DOFs moving most are " + node), std::string::npos) << run.output;
}

TEST(FloatingMass, YamlBesideAGroundedBeam) {
  // kModel without its spring, the beam clamped at node 1: the mass at [10, 0, -0.5] is a node of
  // its own (22).
  const std::string dir = yaml_case(
      "mass_free_yaml",
      "springs:\n  - {name: mount, from: box, to: {node: 11}, stiffness: [1e6, 1e6, 1e6, 1e4, "
      "1e4, 1e4]}\n",
      "boundary:\n  - {name: clamp, nodes: [{node: 1}], fix: all}\n");
  expect_mechanism_at(dir + "/model.yaml", "node 22 u");
}

TEST(FloatingMass, BdfBesideAGroundedBeam) {
  const std::string dir =
      deck_case("mass_free_bdf", "ENDDATA", "GRID,4,,5.,0.,0.\nCONM2,10,4,,100.\nENDDATA");
  expect_mechanism_at(dir + "/deck.bdf", "node 4 u");
}

TEST(FloatingMass, InpBesideAGroundedChain) {
  const std::string dir = inp_case("mass_free_inp", "3, 2, 0, 0\n*ELEMENT, TYPE=SPRINGA",
                                   "3, 2, 0, 0\n4, 5, 0, 0\n*ELEMENT, TYPE=MASS, ELSET=FREE\n13, "
                                   "4\n*MASS, ELSET=FREE\n1.\n*ELEMENT, TYPE=SPRINGA");
  expect_mechanism_at(dir + "/deck.inp", "node 4 u");
}

TEST(FloatingMass, BdfAloneIsAModel) {
  // One free point mass: three rigid translations (its rotations move no mass), no elastic mode.
  const std::string dir = fresh_directory("hostile_bdf_lone_mass");
  write_text(dir + "/deck.bdf",
             "SOL 103\nCEND\nMETHOD = 1\nBEGIN BULK\nEIGRL,1,,100.\nGRID,4,,5.,0.,0.\n"
             "CONM2,10,4,,100.\nENDDATA\n");
  const CliRun run = run_carbody("solve " + dir + "/deck.bdf --out " + dir + "/out -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ifstream json(dir + "/out/summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"expected\": 3"), std::string::npos) << text.str();
}

TEST(FloatingMass, YamlAloneIsAModel) {
  const std::string dir = fresh_directory("hostile_yaml_lone_mass");
  write_text(
      dir + "/model.yaml",
      "point_masses:\n  - {name: m, position: [5, 0, 0], mass: 100}\nanalysis: {fmax: 100}\n");
  const CliRun run = run_carbody("solve " + dir + "/model.yaml --out " + dir + "/out -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ifstream json(dir + "/out/summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"expected\": 3"), std::string::npos) << text.str();
}

// --- the environment: one exit code (2) with the path, in every subcommand -----------------------

TEST(HostileEnvironment, OutNamesAFile) {
  const std::string dir = yaml_case("out_file", "", "");
  write_text(dir + "/out", "a file, not a directory\n");
  const std::string ride = source("meshes/examples/ride/initial.yaml");
  const std::string vehicle = source("meshes/examples/vehicle/vehicle.yaml");
  for (const std::string& command :
       {"solve " + dir + "/model.yaml -q", "quality " + dir + "/beam.msh", "ride " + ride + " -q",
        "dva " + vehicle + " -q"}) {
    const CliRun run = run_carbody(command + " --out " + dir + "/out");
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.output;
    EXPECT_NE(run.output.find(dir + "/out"), std::string::npos) << command << ": " << run.output;
    EXPECT_NE(run.output.find("not a directory"), std::string::npos) << run.output;
  }
}

TEST(HostileEnvironment, EmptyOut) {
  const std::string dir = yaml_case("out_empty", "", "");
  const std::string ride = source("meshes/examples/ride/initial.yaml");
  const std::string vehicle = source("meshes/examples/vehicle/vehicle.yaml");
  for (const std::string& command :
       {"solve " + dir + "/model.yaml -q", "quality " + dir + "/beam.msh", "ride " + ride + " -q",
        "dva " + vehicle + " -q"}) {
    const CliRun run = run_carbody(command + " --out ''");
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.output;
    EXPECT_NE(run.output.find("--out ''"), std::string::npos) << command << ": " << run.output;
  }
}

TEST(HostileEnvironment, OutPathTooLong) {
  const std::string dir = yaml_case("out_long", "", "");
  const CliRun run = run_carbody("solve " + dir + "/model.yaml --out " + dir + "/" +
                                 std::string(300, 'x') + " -q");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("longer than"), std::string::npos) << run.output;
  expect_nothing_written(dir + "/" + std::string(300, 'x'), dir);
}
