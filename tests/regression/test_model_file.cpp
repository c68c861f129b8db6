// The YAML model file: the keys of docs/model-format.md, point references, and bad input that
// must give an InputError naming the file, line or entity.
#include <gtest/gtest.h>

#include <carbody/core/error.hpp>
#include <carbody/io/model_file.hpp>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

const char* kGoodModel = R"(mesh: beam.msh
materials:
  steel: {E: 2.0e11, nu: 0.3, rho: 8000}
beams:
  - {group: beam, material: steel, area: 0.0156, Iy: 2.03e-5, Iz: 2.03e-5, J: 3.4e-5, orientation: [0, 0, 1]}
point_masses:
  - {name: M1, position: [10, 2, 0], mass: 1000, inertia: [10, 20, 30, 0, 0, 0]}
  - {name: M2, position: [10, 0, 0], mass: 100}
  - {name: M3, position: [5, 0, 1], mass: 10}
springs:
  - {name: mount1, from: M1, to: ground, stiffness: [1e6, 1e6, 1e6, 0, 0, 0], damping: [1, 1, 1, 0, 0, 0]}
  - {name: base, from: start, to: ground, stiffness: [1e9, 1e9, 1e9, 1e9, 1e9, 1e9]}
rigid_links:
  - {type: rbe2, master: [10, 0, 0], slaves: [M1]}
  - {type: rbe3, reference: M3, group: beam, name: average}
boundary:
  - {group: start, fix: [ux, uy, uz, rx, ry, rz]}
analysis:
  fmax: 25.0
  max_modes: 300
)";

struct ModelFiles {
  std::string dir;
  std::string model;
  explicit ModelFiles(const std::string& name, const std::string& yaml) {
    dir = fresh_directory(name);
    line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0), 5).write(dir + "/beam.msh");
    model = dir + "/model.yaml";
    write_text(model, yaml);
  }
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// The message of the InputError that reading `yaml` throws (empty if none).
std::string input_error(const std::string& name, const std::string& yaml) {
  ModelFiles files(name, yaml);
  try {
    read_model_file(files.model);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(ModelFile, ReadsEveryDocumentedKey) {
  ModelFiles files("good", kGoodModel);
  const Model model = read_model_file(files.model);
  EXPECT_EQ(model.mesh.n_nodes(), 6 + 2);  // M1, M3 are off the mesh: new nodes; M2 sits on node 6
  ASSERT_EQ(model.beams.size(), 1u);
  EXPECT_EQ(model.beams[0].section.material.E, 2.0e11);
  ASSERT_EQ(model.point_masses.size(), 3u);
  EXPECT_EQ(model.mesh.node_id(model.point_masses[1].node), 6);
  EXPECT_DOUBLE_EQ(model.point_masses[0].inertia(2, 2), 30.0);
  ASSERT_EQ(model.springs.size(), 2u);
  EXPECT_EQ(model.springs[0].node_b, kGround);
  EXPECT_DOUBLE_EQ(model.springs[0].damping(0), 1.0);
  ASSERT_EQ(model.rigid_links.size(), 2u);
  EXPECT_EQ(model.rigid_links[0].nodes, std::vector<int>{model.point_masses[0].node});
  EXPECT_EQ(model.rigid_links[1].type, RigidLinkType::Rbe3);
  EXPECT_EQ(model.rigid_links[1].master, model.point_masses[2].node);
  EXPECT_EQ(model.rigid_links[1].nodes.size(), 6u);
  ASSERT_EQ(model.supports.size(), 1u);
  EXPECT_TRUE(model.supports[0].fixed[5]);
  EXPECT_EQ(model.analysis.request.f_high_hz, std::optional<double>(25.0));
}

TEST(ModelFile, MissingFileNamesIt) {
  try {
    read_model_file("/nonexistent/model.yaml");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/model.yaml"), std::string::npos);
  }
  const std::string message =
      input_error("missing_mesh", replace(kGoodModel, "beam.msh", "nothere.msh"));
  EXPECT_NE(message.find("nothere.msh"), std::string::npos) << message;
}

TEST(ModelFile, UnknownGroupIsNamed) {
  const std::string message =
      input_error("group", replace(kGoodModel, "{group: beam,", "{group: bean,"));
  EXPECT_NE(message.find("'bean'"), std::string::npos) << message;
  EXPECT_NE(message.find("model.yaml:5"), std::string::npos) << message;
}

TEST(ModelFile, MaterialWithoutEIsNamed) {
  const std::string message = input_error("material", replace(kGoodModel, "E: 2.0e11, ", ""));
  EXPECT_NE(message.find("'E'"), std::string::npos) << message;
  EXPECT_NE(message.find("steel"), std::string::npos) << message;
}

TEST(ModelFile, NegativeThicknessAndBadSectionAreNamed) {
  const std::string message =
      input_error("section", replace(kGoodModel, "area: 0.0156", "area: -0.0156"));
  EXPECT_NE(message.find("beam group 'beam'"), std::string::npos) << message;
}

TEST(ModelFile, SpringToNonexistentMassIsNamed) {
  const std::string message =
      input_error("spring", replace(kGoodModel, "from: M1, to: ground", "from: M9, to: ground"));
  EXPECT_NE(message.find("'M9'"), std::string::npos) << message;
  EXPECT_NE(message.find("model.yaml:11"), std::string::npos) << message;
}

TEST(ModelFile, YamlSyntaxErrorGivesTheLine) {
  const std::string message =
      input_error("syntax", replace(kGoodModel, "  fmax: 25.0", "  fmax: [25.0"));
  EXPECT_NE(message.find("YAML syntax error"), std::string::npos) << message;
  EXPECT_NE(message.find("model.yaml:"), std::string::npos) << message;
}

TEST(ModelFile, UnknownKeyIsRejected) {
  const std::string message =
      input_error("key", replace(kGoodModel, "  fmax: 25.0", "  fmx: 25.0"));
  EXPECT_NE(message.find("unknown key 'fmx'"), std::string::npos) << message;
}

TEST(ModelFile, CoordinateFarFromAnyNodeIsAnError) {
  const std::string message =
      input_error("far", replace(kGoodModel, "master: [10, 0, 0]", "master: [10, 0.5, 0]"));
  EXPECT_NE(message.find("no mesh node within"), std::string::npos) << message;
}
