// Abaqus/CalculiX input reader (io/inp_reader.hpp): every keyword on a small deck written by the
// test, errors that name file, line and keyword, and analytic end-to-end checks (a cantilever
// beam and a spring–mass chain) read from .inp.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/io/inp_reader.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

Model read_deck(const std::string& name, const std::string& text, const std::string& units = "SI") {
  const std::string dir = fresh_directory("inp_" + name);
  write_text(dir + "/deck.inp", text);
  return read_inp(dir + "/deck.inp", {deck::unit_system(units)});
}

std::string read_error(const std::string& name, const std::string& text) {
  try {
    read_deck(name, text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

bool has_note(const Model& model, const std::string& part) {
  return std::any_of(model.notes.begin(), model.notes.end(),
                     [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

const Support* support_fixing(const Model& model, int node, int dof) {
  for (const auto& s : model.supports) {
    if (s.fixed[dof] && std::find(s.nodes.begin(), s.nodes.end(), node) != s.nodes.end()) return &s;
  }
  return nullptr;
}

const char* kSteel = "*MATERIAL, NAME=Steel\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n";

}  // namespace

TEST(InpReader, NodesElementsSetsWithGenerateAndShellSectionInMillimetres) {
  const std::string deck =
      std::string("*HEADING\nplate\n** a comment\n") +
      "*NODE, NSET=ALL\n1, 0, 0, 0\n2, 100, 0, 0\n3, 100, 100, 0\n4, 0, 100, 0\n5, 200, 0, 0\n"
      "6, 200, 100\n"  // z omitted: 0
      "*ELEMENT, TYPE=S4, ELSET=QUADS\n1, 1, 2, 3, 4\n2, 2, 5, 6, 3\n"
      "*ELEMENT, TYPE=S3\n3, 1, 2, 3\n"
      "*ELSET, ELSET=TRI\n3\n"
      "*ELSET, ELSET=PLATE, GENERATE\n1, 3, 1\n"
      "*NSET, NSET=EDGE\n1, 4\n"
      "*MATERIAL, NAME=Steel\n*ELASTIC, TYPE=ISO\n210000., 0.3\n*DENSITY\n7.85e-9\n"
      "*Shell Section, elset=PLATE, material=STEEL, offset=0.5\n2.0\n"
      "*BOUNDARY\nEDGE, 1, 3\n4, 4, 6\n";
  const Model model = read_deck("plate", deck, "mm-t-s");
  EXPECT_EQ(model.input_units, "mm-t-s");
  ASSERT_EQ(model.mesh.n_nodes(), 6);
  EXPECT_TRUE(model.mesh.coordinates(5).isApprox(Vec3(0.2, 0.1, 0.0)));
  ASSERT_EQ(model.shells.size(), 1u);
  const ShellProperty& shell = model.shells.front();
  EXPECT_EQ(shell.group_name, "PLATE");
  EXPECT_EQ(model.mesh.groups()[shell.group].cells.size(), 3u);
  EXPECT_NEAR(shell.section.thickness, 0.002, 1e-15);
  EXPECT_NEAR(shell.section.offset, -0.001, 1e-15);  // OFFSET = 0.5: the nodes on the top surface
  EXPECT_NEAR(shell.section.material.E, 2.1e11, 1.0);
  EXPECT_NEAR(shell.section.material.rho, 7850.0, 1e-9);
  EXPECT_EQ(model.mesh.cell(model.mesh.groups()[shell.group].cells[2]).type, CellType::Tri3);
  EXPECT_TRUE(support_fixing(model, 0, 2));
  EXPECT_TRUE(support_fixing(model, 3, 0) && support_fixing(model, 3, 5));
  EXPECT_FALSE(support_fixing(model, 1, 0));
  EXPECT_EQ(model.analysis.mass, MassScheme::Consistent);
  EXPECT_TRUE(has_note(model, "no *FREQUENCY step"));
}

TEST(InpReader, BeamSectionsRectCircPipeBoxIAndGeneral) {
  std::string deck = "*NODE\n1,0,0,0\n2,1,0,0\n3,2,0,0\n4,3,0,0\n5,4,0,0\n6,5,0,0\n7,6,0,0\n";
  deck +=
      "*ELEMENT,TYPE=B31,ELSET=R\n1,1,2\n*ELEMENT,TYPE=B31,ELSET=C\n2,2,3\n*ELEMENT,TYPE=B31,ELSET="
      "P\n3,3,4\n";
  deck +=
      "*ELEMENT,TYPE=B31,ELSET=B\n4,4,5\n*ELEMENT,TYPE=B31,ELSET=I\n5,5,6\n*ELEMENT,TYPE=B31R,"
      "ELSET=G\n6,6,7\n";
  deck += kSteel;
  deck += "*BEAM SECTION, ELSET=R, MATERIAL=STEEL, SECTION=RECT\n0.02, 0.05\n0, 1, 0\n";
  deck +=
      "*BEAM SECTION, ELSET=C, MATERIAL=STEEL, SECTION=CIRC\n0.03\n0, 0, 1\n";  // Abaqus: radius
  deck += "*BEAM GENERAL SECTION, ELSET=P, MATERIAL=STEEL, SECTION=PIPE\n0.05, 0.005\n0, 1, 0\n";
  deck +=
      "*BEAM SECTION, ELSET=B, MATERIAL=STEEL, SECTION=BOX\n0.1, 0.2, 0.01, 0.02, 0.01, 0.02\n0, "
      "1, 0\n";
  deck +=
      "*BEAM SECTION, ELSET=I, MATERIAL=STEEL, SECTION=I\n0.1, 0.2, 0.1, 0.1, 0.01, 0.01, "
      "0.006\n0, 1, 0\n";
  deck +=
      "*BEAM GENERAL SECTION, ELSET=G, SECTION=GENERAL, DENSITY=2700\n1e-3, 2e-7, 0, 3e-7, "
      "4e-7\n0, 1, 0\n7.0e10, 2.6e10\n";
  deck += "*BOUNDARY\n1, ENCASTRE\n";
  const Model model = read_deck("beams", deck);
  ASSERT_EQ(model.beams.size(), 6u);
  const auto beam = [&](const std::string& name) -> const BeamProperty& {
    return *std::find_if(model.beams.begin(), model.beams.end(),
                         [&](const BeamProperty& b) { return b.group_name == name; });
  };
  const double nu = 0.3;
  // RECT a = 0.02 along n1 (= local y), b = 0.05 along n2 (= local z).
  const BeamProperty& rect = beam("R");
  EXPECT_TRUE(rect.orientation.isApprox(Vec3::UnitY()));
  EXPECT_NEAR(rect.section.area, 1e-3, 1e-15);
  EXPECT_NEAR(rect.section.Iz, 0.05 * std::pow(0.02, 3) / 12.0, 1e-18);  // ∫y² = I22
  EXPECT_NEAR(rect.section.Iy, 0.02 * std::pow(0.05, 3) / 12.0, 1e-18);  // ∫z² = I11
  EXPECT_NEAR(rect.section.shear_area_y, 10 * (1 + nu) / (12 + 11 * nu) * 1e-3, 1e-15);
  const BeamProperty& circ = beam("C");
  EXPECT_NEAR(circ.section.area, kPi * 0.03 * 0.03, 1e-15);
  EXPECT_NEAR(circ.section.J, kPi * std::pow(0.03, 4) / 2.0, 1e-18);
  const BeamProperty& pipe = beam("P");
  EXPECT_NEAR(pipe.section.area, kPi * (0.05 * 0.05 - 0.045 * 0.045), 1e-15);
  EXPECT_NEAR(pipe.section.J, kPi * (std::pow(0.05, 4) - std::pow(0.045, 4)) / 2.0, 1e-18);
  const BeamProperty& box = beam("B");
  EXPECT_NEAR(box.section.area, 0.1 * 0.2 - 0.08 * 0.16, 1e-15);
  EXPECT_NEAR(box.section.Iy, (0.1 * std::pow(0.2, 3) - 0.08 * std::pow(0.16, 3)) / 12.0, 1e-15);
  // I: l = 0.1 = h/2, symmetric: no offset; I11 (strong, about 1) = ∫x2².
  const BeamProperty& ibeam = beam("I");
  const double web = 0.2 - 0.02;
  EXPECT_NEAR(ibeam.section.area, 2 * 0.1 * 0.01 + web * 0.006, 1e-15);
  EXPECT_NEAR(ibeam.section.Iy,
              2 * (0.1 * std::pow(0.01, 3) / 12 + 0.1 * 0.01 * 0.095 * 0.095) +
                  0.006 * std::pow(web, 3) / 12,
              1e-15);
  EXPECT_TRUE(ibeam.cell_offsets.empty());
  const BeamProperty& general = beam("G");
  EXPECT_NEAR(general.section.material.E, 7e10, 1.0);
  EXPECT_NEAR(general.section.material.nu, 7.0 / 5.2 - 1.0, 1e-12);
  EXPECT_NEAR(general.section.material.rho, 2700.0, 1e-12);
  EXPECT_NEAR(general.section.Iy, 2e-7, 1e-20);
  EXPECT_NEAR(general.section.Iz, 3e-7, 1e-20);
  EXPECT_EQ(general.section.shear_area_y, 0.0);
  EXPECT_TRUE(has_note(model, "B31R"));
}

TEST(InpReader, MassRotaryInertiaAndSpringsSpringaSpring1Spring2) {
  std::string deck = "*NODE\n1,0,0,0\n2,1,0,0\n3,1,0,0\n4,2,1,0\n";
  deck += "*ELEMENT,TYPE=MASS,ELSET=M\n10,2\n*ELEMENT,TYPE=ROTARYI,ELSET=J\n11,2\n";
  deck += "*ELEMENT,TYPE=SPRINGA,ELSET=KA\n12,1,2\n*ELEMENT,TYPE=SPRING1,ELSET=K1\n13,3\n";
  deck += "*ELEMENT,TYPE=SPRING2,ELSET=K2\n14,2,3\n*ELEMENT,TYPE=SPRINGA,ELSET=KB\n15,2,4\n";
  deck += "*MASS,ELSET=M\n5.0\n*ROTARY INERTIA,ELSET=J\n1.,2.,3.,0.1,0.2,0.3\n";
  deck += "*SPRING,ELSET=KA\n\n1000.\n";   // SPRINGA: a blank line, then the constant
  deck += "*SPRING,ELSET=K1\n5\n2000.\n";  // SPRING1 in DOF 5 (rotation)
  deck += "*SPRING,ELSET=K2\n2,2\n3000.\n";
  deck += "*SPRING,ELSET=KB\n4000.\n";  // CalculiX also accepts the constant alone
  deck += "*BOUNDARY\n1,1,6\n";
  const Model model = read_deck("equipment", deck);
  ASSERT_EQ(model.point_masses.size(), 2u);
  EXPECT_DOUBLE_EQ(model.point_masses[0].mass, 5.0);
  const Mat3& J = model.point_masses[1].inertia;
  EXPECT_DOUBLE_EQ(J(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(J(0, 1), 0.1);  // I12
  EXPECT_DOUBLE_EQ(J(0, 2), 0.2);  // I13
  EXPECT_DOUBLE_EQ(J(1, 2), 0.3);  // I23
  ASSERT_EQ(model.springs.size(), 4u);
  EXPECT_DOUBLE_EQ(model.springs[0].stiffness(0), 1000.0);
  EXPECT_TRUE(model.springs[0].axes.row(0).transpose().isApprox(Vec3::UnitX()));
  EXPECT_EQ(model.springs[1].node_b, kGround);
  EXPECT_DOUBLE_EQ(model.springs[1].stiffness(4), 2000.0);
  EXPECT_DOUBLE_EQ(model.springs[2].stiffness(1), 3000.0);
  EXPECT_TRUE(model.springs[3].axes.row(0).transpose().isApprox(Vec3(1, 1, 0).normalized()));
  EXPECT_DOUBLE_EQ(model.springs[3].stiffness(0), 4000.0);
}

// Read only: the couplings share nodes (a solve would reject the doubly dependent DOFs).
TEST(InpReader, RigidBodyKinematicAndDistributingCouplingsAndSurfaces) {
  std::string deck =
      "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n10,0.5,0.5,1\n11,0.5,0.5,2\n12,0.5,0.5,3\n13,9,9,"
      "9\n14,0.5,0.5,4\n";
  deck += "*ELEMENT,TYPE=S4,ELSET=P\n1,1,2,3,4\n*ELEMENT,TYPE=DCOUP3D,ELSET=D\n20,12\n";
  deck += kSteel;
  deck += "*SHELL SECTION,ELSET=P,MATERIAL=STEEL\n0.01\n";
  deck += "*NSET,NSET=CORNERS\n1,2,3,4\n";
  deck += "*RIGID BODY,NSET=CORNERS,REF NODE=10,ROT NODE=13\n";
  deck += "*KINEMATIC COUPLING,REF NODE=11\nCORNERS,1,3\n";
  deck += "*DISTRIBUTING COUPLING,ELSET=D\n1,1.\n2,2.\n3,1.\n";
  deck += "*SURFACE,NAME=TOP,TYPE=ELEMENT\nP,SPOS\n";
  deck += "*COUPLING,REF NODE=14,SURFACE=TOP\n*DISTRIBUTING\n1,3\n";
  deck += "*BOUNDARY\n13,1,2\n";  // ROT NODE: rotations 1-2 of REF NODE 10
  const Model model = read_deck("couplings", deck);
  ASSERT_EQ(model.rigid_links.size(), 4u);
  const RigidLink& body = model.rigid_links[0];
  EXPECT_EQ(body.type, RigidLinkType::Rbe2);
  EXPECT_EQ(body.master, model.mesh.find_node(10));
  EXPECT_EQ(body.nodes.size(), 4u);
  const RigidLink& kinematic = model.rigid_links[1];
  EXPECT_TRUE(kinematic.dofs[2] && !kinematic.dofs[3]);
  const RigidLink& distributing = model.rigid_links[2];
  EXPECT_EQ(distributing.type, RigidLinkType::Rbe3);
  EXPECT_EQ(distributing.master, model.mesh.find_node(12));
  EXPECT_EQ(distributing.weights, (std::vector<double>{1.0, 2.0, 1.0}));
  // CalculiX: the DCOUP3D reference's translations are the weighted mean of the coupling nodes',
  // whatever its coordinates: it is placed at their weighted centroid ((0,0,0) + 2 (1,0,0) +
  // (1,1,0)) / 4.
  EXPECT_TRUE(
      model.mesh.coordinates(model.mesh.find_node(12)).isApprox(Vec3(0.75, 0.25, 0.0), 1e-15));
  EXPECT_TRUE(has_note(model, "reference node 12 placed at the weighted centroid"));
  EXPECT_TRUE(model.mesh.coordinates(model.mesh.find_node(14))
                  .isApprox(Vec3(0.5, 0.5, 4.0)));  // *COUPLING: kept
  EXPECT_EQ(model.rigid_links[3].type, RigidLinkType::Rbe3);
  EXPECT_EQ(model.rigid_links[3].nodes.size(), 4u);
  const int ref = model.mesh.find_node(10);
  EXPECT_TRUE(support_fixing(model, ref, 3) && support_fixing(model, ref, 4));
  EXPECT_FALSE(support_fixing(model, ref, 5));
}

TEST(InpReader, TransformCylindricalBoundaryAndIncludeAndFrequencyStep) {
  const std::string dir = fresh_directory("inp_transform");
  write_text(dir + "/nodes.inp", "*NODE\n1,1,0,0\n2,0,1,0\n3,0.8660254037844386,0.5,0\n4,0,0,0\n");
  write_text(dir + "/deck.inp",
             std::string("*INCLUDE, INPUT=nodes.inp\n") +
                 "*ELEMENT,TYPE=B31,ELSET=B\n1,1,4\n2,2,4\n3,3,4\n" + kSteel +
                 "*BEAM SECTION,ELSET=B,MATERIAL=STEEL,SECTION=RECT\n0.01,0.01\n0,0,1\n"
                 "*NSET,NSET=RIM\n1,2,3\n*TRANSFORM,NSET=RIM,TYPE=C\n0,0,0,0,0,1\n"
                 "*BOUNDARY\nRIM,2\n4,1,6\n"
                 "*STEP\n*FREQUENCY\n12, 1., 250.\n*NODE FILE\nU\n*END STEP\n");
  const Model model = read_inp(dir + "/deck.inp");
  EXPECT_TRUE(support_fixing(model, 0, 1));  // u_θ at θ = 0 is UY
  EXPECT_TRUE(support_fixing(model, 1, 0));  // at θ = 90° it is −UX
  EXPECT_TRUE(model.springs.empty());        // θ = 30°: an exact skew support, no spring
  ASSERT_EQ(model.skew_supports.size(), 1u);
  EXPECT_EQ(model.skew_supports[0].nodes, std::vector<int>{2});
  EXPECT_TRUE(model.skew_supports[0].axes.row(1).transpose().isApprox(
      Vec3(-0.5, std::sqrt(3.0) / 2.0, 0.0), 1e-12));
  EXPECT_TRUE(model.skew_supports[0].fixed[1]);
  // *FREQUENCY 12, 1., 250.: the 12 lowest modes in [1, 250] Hz.
  EXPECT_EQ(model.analysis.request.n_modes, std::optional<int>(12));
  EXPECT_EQ(model.analysis.request.f_low_hz, std::optional<double>(1.0));
  EXPECT_EQ(model.analysis.request.f_high_hz, std::optional<double>(250.0));
  EXPECT_TRUE(has_note(model, "skipped 1 *NODE FILE"));
}

// S4R is read as carbody's MITC4 (with a note) and gives the same model as S4; the *BOUNDARY
// type keywords fix Abaqus's DOF sets: PINNED 1-3, XSYMM 1,5,6, YASYMM 1,3,5, ZSYMM 3,4,5.
TEST(InpReader, S4rAndBoundaryTypeKeywords) {
  const std::string nodes = "*NODE,NSET=ALL\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n";
  const std::string rest = std::string(kSteel) +
                           "*SHELL SECTION,ELSET=P,MATERIAL=STEEL\n0.01\n"
                           "*BOUNDARY\n1,PINNED\n2,XSYMM\n3,YASYMM\n4,ZSYMM\n";
  const Model s4r = read_deck("s4r", nodes + "*ELEMENT,TYPE=S4R,ELSET=P\n1,1,2,3,4\n" + rest);
  const Model s4 = read_deck("s4", nodes + "*ELEMENT,TYPE=S4,ELSET=P\n1,1,2,3,4\n" + rest);
  EXPECT_TRUE(has_note(s4r, "S4R is modelled with carbody's full-integration MITC4"));
  ASSERT_EQ(s4r.shells.size(), 1u);
  EXPECT_EQ(s4r.mesh.cell(0).type, CellType::Quad4);
  EXPECT_EQ(s4r.shells[0].section.thickness, s4.shells[0].section.thickness);
  const std::vector<std::pair<int, std::string>> expected = {
      {0, "111000"}, {1, "100011"}, {2, "101010"}, {3, "001110"}};
  for (const auto& [node, flags] : expected) {
    for (int dof = 0; dof < 6; ++dof) {
      EXPECT_EQ(support_fixing(s4r, node, dof) != nullptr, flags[dof] == '1')
          << "node " << node + 1 << " dof " << dof + 1;
    }
  }
}

// CalculiX step data (ccx manual, *BOUNDARY and *STEP; the CalculiX test suite has decks of each
// form): the boundaries of the model data and of the steps up to the *FREQUENCY step apply,
// those of later steps do not, and OP=NEW on the first *BOUNDARY of a step removes every
// constraint defined before it.
namespace {
const char* kThreeMasses =
    "*NODE\n1,0,0,0\n2,1,0,0\n3,2,0,0\n*ELEMENT,TYPE=MASS,ELSET=M\n1,1\n2,2\n3,3\n"
    "*MASS,ELSET=M\n1.\n*ELEMENT,TYPE=SPRINGA,ELSET=K\n4,1,2\n5,2,3\n*SPRING,ELSET=K\n\n100.\n";
}  // namespace

TEST(InpReader, BoundariesOfLaterStepsAndBeforeOpNewDoNotActOnTheFrequencyStep) {
  const Model later =
      read_deck("steps_later", std::string(kThreeMasses) +
                                   "*BOUNDARY\n1,1,6\n*STEP\n*FREQUENCY\n2\n*END STEP\n"
                                   "*STEP\n*STATIC\n*BOUNDARY\n3,1,6\n*CLOAD\n2,1,1.\n*END STEP\n");
  EXPECT_TRUE(support_fixing(later, 0, 0));
  EXPECT_FALSE(support_fixing(later, 2, 0));  // step 2 follows the *FREQUENCY step
  EXPECT_TRUE(has_note(later, "1 *BOUNDARY card(s) of step 2"));
  const Model renewed = read_deck(
      "steps_op_new", std::string(kThreeMasses) +
                          "*BOUNDARY\n1,1,6\n*STEP\n*STATIC\n*BOUNDARY\n2,1,6\n*END STEP\n"
                          "*STEP\n*BOUNDARY,OP=NEW\n3,1,6\n*BOUNDARY,OP=NEW\n3,1,1\n"
                          "*FREQUENCY\n2\n*END STEP\n");
  EXPECT_FALSE(support_fixing(renewed, 0, 0));  // model data, removed by OP=NEW
  EXPECT_FALSE(support_fixing(renewed, 1, 0));  // step 1, removed by OP=NEW
  for (int dof = 0; dof < 6; ++dof) EXPECT_TRUE(support_fixing(renewed, 2, dof)) << dof;
  EXPECT_TRUE(has_note(renewed, "OP=NEW: the 2 constraint(s) defined before it are removed"));
  EXPECT_TRUE(has_note(renewed, "OP=NEW has no effect"));
  // DOF 11 is the temperature, and so is 0 (CalculiX's network decks): skipped with a note.
  const Model thermal = read_deck(
      "steps_dof11", std::string(kThreeMasses) +
                         "*BOUNDARY\n1,1,6\n2,11,11,20.\n3,0,0,293.\n*STEP\n*FREQUENCY\n2\n"
                         "*END STEP\n");
  EXPECT_FALSE(support_fixing(thermal, 1, 0));
  EXPECT_FALSE(support_fixing(thermal, 2, 0));
  EXPECT_TRUE(has_note(thermal, "DOF 11 (temperature) skipped"));
  EXPECT_TRUE(has_note(thermal, "DOF 0 (temperature) skipped"));
}

// A *FREQUENCY step with PERTURBATION after a *STATIC step is preloaded (stress stiffness), the
// 4th *FREQUENCY value > 0 is selective mass scaling and SOLVER=MATRIXSTORAGE asks for no modes:
// none of them is what carbody solves, so each is an error naming the card.
TEST(InpReader, PreloadMassScalingAndMatrixStorageFrequencyStepsAreRejected) {
  const std::string base = std::string(kThreeMasses) + "*BOUNDARY\n1,1,6\n";
  std::string error =
      read_error("preload", base +
                                "*STEP,NLGEOM\n*STATIC\n*CLOAD\n3,1,10.\n*END STEP\n"
                                "*STEP,PERTURBATION\n*FREQUENCY\n2\n*END STEP\n");
  EXPECT_NE(error.find("deck.inp:24: *STEP, PERTURBATION: the *FREQUENCY step is preloaded by "
                       "the *STATIC step at "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("deck.inp:20 (CalculiX takes its deformation"), std::string::npos) << error;
  // Without a loaded step before it PERTURBATION changes nothing.
  const Model unloaded =
      read_deck("no_preload", base + "*STEP,PERTURBATION\n*FREQUENCY\n2\n*END STEP\n");
  EXPECT_EQ(unloaded.analysis.request.n_modes, std::optional<int>(2));
  error = read_error("mass_scaling", base + "*STEP\n*FREQUENCY\n2,,,1.e-7\n*END STEP\n");
  EXPECT_NE(error.find("deck.inp:21: *FREQUENCY: a minimum time step > 0 (value 4)"),
            std::string::npos)
      << error;
  error =
      read_error("matrix_storage", base + "*STEP\n*FREQUENCY,SOLVER=MATRIXSTORAGE\n*END STEP\n");
  EXPECT_NE(error.find("deck.inp:20: *FREQUENCY, SOLVER=MATRIXSTORAGE asks for the stiffness"),
            std::string::npos)
      << error;
  const Model band = read_deck("band_note", base + "*STEP\n*FREQUENCY\n2,0.01\n*END STEP\n");
  EXPECT_TRUE(has_note(band, "CalculiX computes the N lowest modes and lists those inside"));
  // Below fmax both readings are the N lowest: no note.
  const Model below = read_deck("below_note", base + "*STEP\n*FREQUENCY\n2,,50.\n*END STEP\n");
  EXPECT_FALSE(has_note(below, "CalculiX computes the N lowest modes"));
}

// Keywords as CalculiX spells them that change the model: each is an error naming file:line.
TEST(InpReader, CalculixKeywordsThatChangeTheModelAreRejected) {
  const std::string base = std::string(kThreeMasses) + "*BOUNDARY\n1,1,6\n";
  for (const std::string keyword :
       {"*PRE-TENSION SECTION,SURFACE=S,NODE=3", "*MATRIX ASSEMBLE,NAME=A",
        "*MODEL CHANGE,TYPE=ELEMENT,REMOVE", "*CHANGE SOLID SECTION,ELSET=E,MATERIAL=M",
        "*CHANGE MATERIAL,NAME=M", "*NORMAL", "*RESTART,READ"}) {
    const std::string error = read_error("keyword", base + keyword + "\n1\n");
    const std::string written = keyword.substr(0, keyword.find(','));
    EXPECT_NE(error.find("deck.inp:19: " + written), std::string::npos) << keyword << ": " << error;
  }
  const Model written = read_deck("restart_write", base +
                                                       "*RESTART,WRITE\n*STEP\n*FREQUENCY\n2\n"
                                                       "*END STEP\n*STEP\n*DYNAMIC\n1.,1.\n"
                                                       "*END STEP\n");
  EXPECT_TRUE(has_note(written, "skipped 1 *RESTART"));
  EXPECT_TRUE(has_note(written, "skipped 1 *DYNAMIC"));
}

// Spring constants at several temperatures, and a *COUPLING whose ORIENTATION puts a part of the
// translations in a local frame (coupling3.inp of the CalculiX test suite couples DOF 2 of
// ORIENTATION=OR1): errors naming the card, not the first or last value and global DOFs.
TEST(InpReader, TemperatureDependentSpringsAndCouplingDofsInALocalFrameAreRejected) {
  const std::string masses =
      "*NODE\n1,0,0,0\n2,1,0,0\n3,2,0,0\n*ELEMENT,TYPE=MASS,ELSET=M\n1,1\n2,2\n3,3\n"
      "*MASS,ELSET=M\n1.\n*ELEMENT,TYPE=SPRINGA,ELSET=K\n4,1,2\n5,2,3\n";
  std::string error =
      read_error("spring_temperatures", masses + "*SPRING,ELSET=K\n\n100.,20.\n200.,300.\n");
  EXPECT_NE(error.find("deck.inp:17: *SPRING: more than one stiffness line"), std::string::npos)
      << error;
  error = read_error("spring1_temperatures",
                     masses +
                         "*ELEMENT,TYPE=SPRING1,ELSET=K1\n6,3\n*SPRING,ELSET=K1\n1\n"
                         "100.,20.\n200.,300.\n");
  EXPECT_NE(error.find("*SPRING: more than one stiffness line"), std::string::npos) << error;
  const std::string coupling =
      masses +
      "*SPRING,ELSET=K\n\n100.\n*NODE\n9,1,1,0\n*SURFACE,NAME=S,TYPE=NODE\n1\n2\n"
      "*COUPLING,REF NODE=9,SURFACE=S,CONSTRAINT NAME=C,ORIENTATION=OR1\n";
  error = read_error("coupling_local", coupling + "*KINEMATIC\n2\n");
  EXPECT_NE(error.find("deck.inp:22: *COUPLING, ORIENTATION=OR1: the coupled DOFs"),
            std::string::npos)
      << error;
  // All translations (1-3) read the same in any frame.
  const Model all = read_deck("coupling_all", coupling + "*KINEMATIC\n1,3\n");
  ASSERT_EQ(all.rigid_links.size(), 1u);
  EXPECT_TRUE(all.rigid_links[0].dofs[0] && all.rigid_links[0].dofs[2] &&
              !all.rigid_links[0].dofs[3]);
}

// A *MATERIAL goes on across CalculiX's material keywords (beam8pjc.inp of the CalculiX test suite
// has *DENSITY after *PLASTIC and *RATE DEPENDENT); a material whose elasticity another keyword
// defines (*HYPERELASTIC, *USER MATERIAL, ...) is an error naming that keyword.
TEST(InpReader, MaterialKeywordsContinueTheMaterialAndOtherElasticitiesAreNamed) {
  const std::string plate =
      "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n*ELEMENT,TYPE=S4,ELSET=P\n1,1,2,3,4\n";
  const Model model =
      read_deck("material_options",
                plate +
                    "*MATERIAL,NAME=JC\n*ELASTIC\n2.1e11,0.3\n*PLASTIC,HARDENING=JOHNSON COOK\n"
                    "1.,2.,3.\n*RATE DEPENDENT,TYPE=JOHNSON COOK\n0.1,1.\n*DENSITY\n7850.\n"
                    "*SHELL SECTION,ELSET=P,MATERIAL=JC\n0.01\n");
  ASSERT_EQ(model.shells.size(), 1u);
  EXPECT_NEAR(model.shells[0].section.material.rho, 7850.0, 1e-9);
  const std::string error = read_error(
      "hyperelastic", plate +
                          "*MATERIAL,NAME=HY\n*HYPERELASTIC,NEO HOOKE\n1.,2.\n*DENSITY\n1.\n"
                          "*SHELL SECTION,ELSET=P,MATERIAL=HY\n0.01\n");
  EXPECT_NE(error.find("material HY is defined by "), std::string::npos) << error;
  EXPECT_NE(error.find("deck.inp:9: *HYPERELASTIC, which carbody does not read"), std::string::npos)
      << error;
}

// CalculiX reads every *NODE before any *ELEMENT (keystart.f); distcoup.inp of the CalculiX test
// suite defines the DCOUP3D element's node with a *NODE after the *ELEMENT.
TEST(InpReader, ElementsMayUseNodesOfALaterNodeCard) {
  const Model model = read_deck(
      "node_after_element",
      "*NODE\n1,0,0,0\n*ELEMENT,TYPE=MASS,ELSET=M\n1,1\n2,2\n*ELEMENT,TYPE=SPRINGA,ELSET=K\n"
      "3,1,2\n*NODE\n2,1,0,0\n*MASS,ELSET=M\n1.\n*SPRING,ELSET=K\n\n100.\n*BOUNDARY\n1,1,6\n"
      "*STEP\n*FREQUENCY\n1\n*END STEP\n");
  ASSERT_EQ(model.point_masses.size(), 2u);
  EXPECT_EQ(model.mesh.node_id(model.point_masses[1].node), 2);
  ASSERT_EQ(model.springs.size(), 1u);
  EXPECT_EQ(model.mesh.node_id(model.springs[0].node_b), 2);
}

// Five decks of the CalculiX test suite begin with the line ">**": a data line before the first
// keyword, which CalculiX ignores; so does the reader, with a note.
TEST(InpReader, DataLinesBeforeTheFirstKeywordAreSkippedWithANote) {
  const Model model = read_deck("leading_line", std::string(">**\n** comment\n") + kThreeMasses +
                                                    "*STEP\n*FREQUENCY\n2\n*END STEP\n");
  EXPECT_EQ(model.point_masses.size(), 3u);
  EXPECT_TRUE(has_note(model, "deck.inp:1: data line before the first keyword skipped"));
}

TEST(InpReader, ErrorsNameTheFileLineAndKeyword) {
  const std::string nodes = "*NODE\n1,0,0,0\n2,1,0,0\n";
  std::string error =
      read_error("err_type", nodes + "*ELEMENT,TYPE=C3D8,ELSET=E\n1,1,2,1,2,1,2,1,2\n");
  EXPECT_NE(error.find("deck.inp:4: *ELEMENT: element type C3D8 is not supported"),
            std::string::npos)
      << error;
  error = read_error("err_equation", nodes + "*EQUATION\n2\n1,1,1.,2,1,-1.\n");
  EXPECT_NE(error.find("deck.inp:4: *EQUATION is not supported"), std::string::npos) << error;
  error = read_error("err_set",
                     nodes + "*ELEMENT,TYPE=B31,ELSET=E\n1,1,2\n" + kSteel +
                         "*BEAM SECTION,ELSET=F,MATERIAL=STEEL,SECTION=RECT\n0.1,0.1\n0,0,1\n");
  EXPECT_NE(error.find("*BEAM SECTION: element set F is not defined"), std::string::npos) << error;
  error = read_error("err_number", "*NODE\n1,0,0,0\n2,1,x,0\n");
  EXPECT_NE(error.find("deck.inp:3: *NODE: y = 'x' is not a number"), std::string::npos) << error;
  error = read_error("err_section", nodes + "*ELEMENT,TYPE=B31,ELSET=E\n1,1,2\n");
  EXPECT_NE(error.find("element 1 (B31) has no section"), std::string::npos) << error;
  error = read_error("err_include", "*INCLUDE,INPUT=gone.inp\n");
  EXPECT_NE(error.find("gone.inp: cannot open the file (included from"), std::string::npos)
      << error;
  const Model unknown = read_deck(
      "unknown", nodes + "*ELEMENT,TYPE=MASS,ELSET=M\n1,1\n*MASS,ELSET=M\n1.\n*FOO BAR\n1\n");
  EXPECT_TRUE(has_note(unknown, "unknown keyword *FOO BAR at "));
}

// Cantilever of 20 B31 with a slender rectangle (r/L ≈ 3e-3: shear and rotary inertia below
// 1e-4): Euler–Bernoulli f_n = (β_n L)² / (2π L²) √(EI/ρA), β_1 L = 1.8751040687,
// β_2 L = 4.6940911330 (cos·cosh = −1). Tolerance 0.1 % (20 cubic elements).
TEST(InpReader, CantileverBeamMatchesEulerBernoulli) {
  std::ostringstream deck;
  deck.precision(17);
  const double L = 10.0, a = 0.06, b = 0.1, E = 2.1e11, rho = 7850.0;
  deck << "*NODE\n";
  for (int i = 0; i <= 20; ++i) deck << i + 1 << ", " << L * i / 20.0 << ", 0, 0\n";
  deck << "*ELEMENT, TYPE=B31, ELSET=BEAM\n";
  for (int i = 0; i < 20; ++i) deck << i + 1 << ", " << i + 1 << ", " << i + 2 << "\n";
  deck << "*MATERIAL, NAME=STEEL\n*ELASTIC\n" << E << ", 0.3\n*DENSITY\n" << rho << "\n";
  deck << "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT\n"
       << a << ", " << b << "\n0, 1, 0\n";
  deck << "*BOUNDARY\n1, ENCASTRE\n*STEP\n*FREQUENCY\n4, 0, 5.0\n*END STEP\n";
  const std::string dir = fresh_directory("inp_cantilever");
  write_text(dir + "/beam.inp", deck.str());
  const SolveOutcome o = solve_model(read_model(dir + "/beam.inp"), false);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  const double area = a * b;
  const double I_weak = b * a * a * a / 12.0,
               I_strong = a * b * b * b / 12.0;  // a along y, b along z
  const auto f = [&](double beta_l, double I) {
    return beta_l * beta_l / (2 * kPi * L * L) * std::sqrt(E * I / (rho * area));
  };
  std::vector<double> expected = {f(1.8751040687, I_weak), f(1.8751040687, I_strong),
                                  f(4.6940911330, I_weak)};
  std::sort(expected.begin(), expected.end());
  ASSERT_GE(o.modal.n_modes(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(frequency_hz(o.modal.omega2(i)), expected[i], 1e-3 * expected[i])
        << "mode " << i + 1;
  }
}

// Chain of 5 masses m on SPRINGA springs k, fixed at one end, motion along x only: exact
// ω_j = 2 √(k/m) sin((2j − 1)π / (2(2N + 1))), N = 5 (fixed–free chain).
TEST(InpReader, SpringMassChainMatchesTheExactChain) {
  const double k = 4.0e4, m = 2.5;
  std::ostringstream deck;
  deck << "*NODE\n";
  for (int i = 0; i <= 5; ++i) deck << i + 1 << ", " << i << ", 0, 0\n";
  deck << "*ELEMENT, TYPE=SPRINGA, ELSET=K\n";
  for (int i = 0; i < 5; ++i) deck << i + 1 << ", " << i + 1 << ", " << i + 2 << "\n";
  deck << "*ELEMENT, TYPE=MASS, ELSET=M\n";
  for (int i = 1; i <= 5; ++i) deck << 10 + i << ", " << i + 1 << "\n";
  deck << "*SPRING, ELSET=K\n\n" << k << "\n*MASS, ELSET=M\n" << m << "\n";
  deck << "*NSET, NSET=ALL, GENERATE\n1, 6\n*BOUNDARY\n1, 1\nALL, 2, 3\n*STEP\n*FREQUENCY\n5, , "
          "50\n*END STEP\n";
  const std::string dir = fresh_directory("inp_chain");
  write_text(dir + "/chain.inp", deck.str());
  const SolveOutcome o = solve_model(read_model(dir + "/chain.inp"), false);
  ASSERT_EQ(o.status, SolveStatus::Ok) << o.message;
  ASSERT_EQ(o.modal.n_modes(), 5);
  for (int j = 1; j <= 5; ++j) {
    const double omega = 2.0 * std::sqrt(k / m) * std::sin((2 * j - 1) * kPi / (2.0 * (2 * 5 + 1)));
    EXPECT_NEAR(frequency_hz(o.modal.omega2(j - 1)), omega / (2 * kPi), 1e-9 * omega)
        << "mode " << j;
  }
}

// A mass on scalar springs to a fixed node 1 m away along x: SPRING2 (CalculiX) and CELAS2
// (Nastran) in z between the two nodes, grounded springs in x and y. Both codes define the scalar
// spring as k between the same DOF of both nodes, with no offset and no rotation: the three modes
// are exactly ω² = k/m. (Acting at the midpoint instead, the z spring would couple the mass
// node's massless rotation ry, which condenses its z stiffness away: a zero-frequency mode.)
TEST(InpReader, ScalarSpringsBetweenNodesApartAreTheScalarSpringsOfCalculixAndNastran) {
  const double k = 5000.0, m = 2.0;
  const std::string dir = fresh_directory("deck_scalar_springs");
  std::ostringstream inp;
  inp << "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=SPRING2, ELSET=KZ\n1, 1, 2\n"
      << "*ELEMENT, TYPE=SPRING1, ELSET=KX\n2, 2\n*ELEMENT, TYPE=SPRING1, ELSET=KY\n3, 2\n"
      << "*ELEMENT, TYPE=MASS, ELSET=M\n4, 2\n*SPRING, ELSET=KZ\n3, 3\n"
      << k << "\n*SPRING, ELSET=KX\n1\n"
      << k << "\n*SPRING, ELSET=KY\n2\n"
      << k << "\n*MASS, ELSET=M\n"
      << m << "\n*BOUNDARY\n1, 1, 6\n*STEP\n*FREQUENCY\n3\n*END STEP\n";
  write_text(dir + "/springs.inp", inp.str());
  std::ostringstream bdf;
  bdf << "GRID,1,,0.,0.,0.,,123456\nGRID,2,,1.,0.,0.\nCONM2,10,2,," << m << "\nCELAS2,11," << k
      << ",1,3,2,3\nCELAS2,12," << k << ",2,1\nCELAS2,13," << k << ",2,2\nEIGRL,1,,,3\n";
  write_text(dir + "/springs.bdf", bdf.str());
  for (const std::string name : {"springs.inp", "springs.bdf"}) {
    const SolveOutcome o = solve_model(read_model(dir + "/" + name), false);
    ASSERT_EQ(o.status, SolveStatus::Ok) << name << ": " << o.message;
    ASSERT_EQ(o.modal.n_modes(), 3) << name;
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(o.modal.omega2(j), k / m, 1e-9 * k / m) << name;
    EXPECT_EQ(o.n_mass_floor_dofs, 0) << name << ": no massless DOF with stiffness";
  }
}

// --- `carbody solve DECK`: the reader is picked from the extension -----------------------------

namespace {

struct DeckRun {
  int exit_code;
  std::string output;  // stdout + stderr
};

DeckRun run_carbody(const std::string& dir, const std::string& arguments) {
  const std::string log = dir + "/run.log";
  const int status =
      std::system((std::string(CARBODY_BINARY) + " " + arguments + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A 1-DOF oscillator: k = 4π² · 100 N/m (k in N/mm for mm-t-s), m = 1 kg → f = √(k/m)/2π = 10 Hz
/// exactly; the other DOFs of the mass node are fixed.
std::string oscillator_inp(double k, double m) {
  std::ostringstream deck;
  deck.precision(17);
  deck << "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=SPRINGA, ELSET=K\n1, 1, 2\n*ELEMENT, "
          "TYPE=MASS, ELSET=M\n2, 2\n"
       << "*SPRING, ELSET=K\n\n"
       << k << "\n*MASS, ELSET=M\n"
       << m << "\n*BOUNDARY\n1, 1, 3\n2, 2, 3\n"
       << "*STEP\n*FREQUENCY\n3, , 20\n*NODE PRINT\nU\n*END STEP\n";
  return deck.str();
}

}  // namespace

TEST(DeckCli, InpAndBdfByExtensionWithUnitsNotesAndExactFrequency) {
  const std::string dir = fresh_directory("deck_cli_ok");
  const double k_si = 4.0 * kPi * kPi * 100.0;  // N/m, m = 1 kg: 10 Hz
  write_text(dir + "/si.inp", oscillator_inp(k_si, 1.0));
  write_text(dir + "/mm.inp", oscillator_inp(k_si * 1e-3, 1e-3));  // N/mm and tonne
  write_text(dir + "/osc.nas", "CELAS2,1," + std::to_string(k_si) +
                                   ",2,1\nCONM2,2,2,,1.\nGRID,2,,1.,0.,0.,,23456\n"
                                   "EIGRL,1,,20.\nFOOBAR,1\n");
  for (const std::string name : {"si.inp", "mm.inp", "osc.nas"}) {
    const std::string units = name == "mm.inp" ? " --units mm-t-s" : "";
    const DeckRun run =
        run_carbody(dir, "solve " + dir + "/" + name + units + " --out " + dir + "/out_" + name);
    ASSERT_EQ(run.exit_code, 0) << name << ": " << run.output;
    const std::string summary = file_text(dir + "/out_" + name + "/summary.json");
    EXPECT_NE(summary.find(name == "mm.inp" ? "\"input\": \"mm-t-s\"" : "\"input\": \"SI\""),
              std::string::npos)
        << name << ": " << summary;
    std::ifstream csv(dir + "/out_" + name + "/modes.csv");
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    const double f = std::stod(row.substr(row.find(',') + 1));
    EXPECT_NEAR(f, 10.0, 1e-6) << name << ": " << row;
    if (name == "osc.nas") {
      EXPECT_NE(run.output.find("unknown card FOOBAR"), std::string::npos) << run.output;
    }
    if (name == "si.inp") {
      EXPECT_NE(run.output.find("*NODE PRINT"), std::string::npos) << run.output;
    }
  }
}

TEST(DeckCli, BadDecksExitWithCode2NamingFileLineAndCard) {
  const std::string dir = fresh_directory("deck_cli_bad");
  write_text(dir + "/bad.bdf", "GRID,1,,0.,0.,0.\nGRID,2,,1.,x,0.\n");
  DeckRun run = run_carbody(dir, "solve " + dir + "/bad.bdf --out " + dir + "/out");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("bad.bdf:2: GRID 2"), std::string::npos) << run.output;
  write_text(dir + "/bad.inp", "*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=C3D20, ELSET=E\n1, 1\n");
  run = run_carbody(dir, "solve " + dir + "/bad.inp --out " + dir + "/out");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("bad.inp:3: *ELEMENT"), std::string::npos) << run.output;
  write_text(dir + "/model.txt", "GRID,1\n");
  run = run_carbody(dir, "solve " + dir + "/model.txt");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("expected .yaml, .yml, .inp, .bdf, .nas or .dat"), std::string::npos)
      << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/summary.json"));
}

namespace {

/// A plate 1 × 1 m in the x–y plane on the 5 × 5 grid of nodes 1 + i + 5 j (x = i/4, y = j/4),
/// clamped along x = 0, steel 10 mm, the 6 lowest modes: as `elements` (an *ELEMENT block's
/// TYPE and data lines) with the nodes `nodes` of the grid.
std::string plate_deck(const std::string& elements, const std::vector<int>& nodes) {
  std::ostringstream deck;
  deck << "*NODE\n";
  for (int id : nodes)
    deck << id << ", " << ((id - 1) % 5) / 4.0 << ", " << ((id - 1) / 5) / 4.0 << ", 0\n";
  deck << elements << "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n"
       << "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n"
       << "*BOUNDARY\n1, 1, 6\n6, 1, 6\n11, 1, 6\n16, 1, 6\n21, 1, 6\n"
       << "*STEP\n*FREQUENCY\n6\n*END STEP\n";
  return deck.str();
}

std::vector<double> plate_hz(const std::string& name, const std::string& deck) {
  const SolveOutcome outcome = solve_model(read_deck(name, deck), false);
  EXPECT_EQ(outcome.status, SolveStatus::Ok) << outcome.message;
  std::vector<double> f;
  for (int i = 0; i < outcome.modal.omega2.size(); ++i)
    f.push_back(frequency_hz(outcome.modal.omega2(i)));
  return f;
}

int grid(int i, int j) { return 1 + i + 5 * j; }

}  // namespace

// S8/S8R and S6/STRI65 (CalculiX's and Abaqus' quadratic shells) are split at their mid-side
// nodes into four of carbody's facets: a 2 × 2 S8R plate (its centre nodes added by the reader)
// is the 4 × 4 S4 plate on the same grid, and a plate of S6 pairs the S3 plate of their four
// sub-triangles, to roundoff.
TEST(InpReader, QuadraticShellsAreSplitIntoFourFacetsAtTheirMidSideNodes) {
  std::ostringstream s4, s8r, s3, s6;
  std::vector<int> all, without_centres;
  for (int id = 1; id <= 25; ++id) all.push_back(id);
  s4 << "*ELEMENT, TYPE=S4, ELSET=PLATE\n";
  s3 << "*ELEMENT, TYPE=S3, ELSET=PLATE\n";
  for (int j = 0, e = 1, t = 1; j < 4; ++j)
    for (int i = 0; i < 4; ++i, ++e) {
      s4 << e << ", " << grid(i, j) << ", " << grid(i + 1, j) << ", " << grid(i + 1, j + 1) << ", "
         << grid(i, j + 1) << "\n";
    }
  s8r << "*ELEMENT, TYPE=S8R, ELSET=PLATE\n";
  s6 << "*ELEMENT, TYPE=S6, ELSET=PLATE\n";
  for (int J = 0, e = 1; J < 2; ++J)
    for (int I = 0; I < 2; ++I) {
      const int i = 2 * I, j = 2 * J;
      s8r << e++ << ", " << grid(i, j) << ", " << grid(i + 2, j) << ", " << grid(i + 2, j + 2)
          << ", " << grid(i, j + 2) << ", " << grid(i + 1, j) << ", " << grid(i + 2, j + 1) << ", "
          << grid(i + 1, j + 2) << ", " << grid(i, j + 1) << "\n";
      // Two S6 per square, split along its diagonal (i, j)–(i + 2, j + 2), and their S3.
      const int lower[6] = {grid(i, j),     grid(i + 2, j),     grid(i + 2, j + 2),
                            grid(i + 1, j), grid(i + 2, j + 1), grid(i + 1, j + 1)};
      const int upper[6] = {grid(i, j),         grid(i + 2, j + 2), grid(i, j + 2),
                            grid(i + 1, j + 1), grid(i + 1, j + 2), grid(i, j + 1)};
      for (const int* n : {lower, upper}) {
        s6 << 100 + e * 2 + (n == upper) << ", " << n[0] << ", " << n[1] << ", " << n[2] << ", "
           << n[3] << ", " << n[4] << ", " << n[5] << "\n";
        const int sub[4][3] = {
            {n[0], n[3], n[5]}, {n[3], n[1], n[4]}, {n[5], n[4], n[2]}, {n[3], n[4], n[5]}};
        for (const auto& tri : sub)
          s3 << 1000 + (e * 2 + (n == upper)) * 4 + (&tri - sub) << ", " << tri[0] << ", " << tri[1]
             << ", " << tri[2] << "\n";
      }
    }
  for (int id = 1; id <= 25; ++id) {
    const int i = (id - 1) % 5, j = (id - 1) / 5;
    if (!(i % 2 == 1 && j % 2 == 1)) without_centres.push_back(id);
  }
  const std::vector<double> reference = plate_hz("plate_s4", plate_deck(s4.str(), all));
  const Model split = read_deck("plate_s8r", plate_deck(s8r.str(), without_centres));
  EXPECT_TRUE(has_note(split, "S8R is not a quadratic shell in carbody"));
  EXPECT_EQ(split.mesh.n_nodes(), 25);
  EXPECT_EQ(split.mesh.n_cells(), 16);
  const std::vector<double> quads = plate_hz("plate_s8r", plate_deck(s8r.str(), without_centres));
  ASSERT_EQ(reference.size(), 6u);
  ASSERT_EQ(quads.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(quads[k], reference[k], 1e-9 * reference[k]) << k;
  const std::vector<double> triangles = plate_hz("plate_s6", plate_deck(s6.str(), all));
  const std::vector<double> sub_triangles = plate_hz("plate_s3", plate_deck(s3.str(), all));
  ASSERT_EQ(triangles.size(), 6u);
  ASSERT_EQ(sub_triangles.size(), 6u);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(triangles[k], sub_triangles[k], 1e-9 * sub_triangles[k]) << k;
}
