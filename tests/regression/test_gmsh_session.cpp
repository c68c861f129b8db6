// The Gmsh session (io/gmsh_session.hpp): one initialisation per process, options restored for the
// next session, and many mesh reads in one process without the process growing.
#include <gmsh.h>
#include <gtest/gtest.h>

#include <carbody/core/process_memory.hpp>
#include <carbody/io/gmsh_reader.hpp>
#include <carbody/io/gmsh_session.hpp>

#include "../support/msh_writer.hpp"
#include "../support/under_asan.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

double option_number(const std::string& name) {
  const GmshSession session;
  double value = 0.0;
  gmsh::option::getNumber(name, value);
  return value;
}

TEST(GmshSession, OptionsASessionSetsAreRestoredForTheNext) {
  const double order = option_number("Mesh.ElementOrder");
  const double size = option_number("Mesh.MeshSizeMax");
  {
    GmshSession session;
    session.set_number("Mesh.ElementOrder", order + 1.0);
    session.set_number("Mesh.MeshSizeMax", 0.25);
    session.set_number("Mesh.MeshSizeMax", 0.5);  // set twice: the value from before the first
    double inside = 0.0;
    gmsh::option::getNumber("Mesh.ElementOrder", inside);
    EXPECT_EQ(inside, order + 1.0);
  }
  EXPECT_EQ(option_number("Mesh.ElementOrder"), order);
  EXPECT_EQ(option_number("Mesh.MeshSizeMax"), size);
}

TEST(GmshSession, ASessionLeavesNoModelForTheNext) {
  const std::string dir = fresh_directory("gmsh_session_model");
  line_mesh({0, 0, 0}, {1, 0, 0}, 3, "beam").write(dir + "/a.msh");
  read_gmsh_mesh(dir + "/a.msh");
  const GmshSession session;
  std::vector<std::size_t> tags;
  std::vector<double> coordinates, parametric;
  gmsh::model::mesh::getNodes(tags, coordinates, parametric, -1, -1, false, false);
  EXPECT_TRUE(tags.empty());
}

TEST(GmshSession, ManyMeshReadsInOneProcessDoNotGrowIt) {
#ifdef CARBODY_TEST_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer holds freed blocks in its quarantine (up to 256 MB of RSS)";
#endif
  // libgmsh 4.8's finalize does not free what initialize allocated: with a finalize/initialize
  // pair per read these 1,400 reads grew the process by 76 MB (a fuzz campaign ran out of
  // memory). One initialisation per process: the reads after the first hundred keep nothing.
  const std::string dir = fresh_directory("gmsh_session_reads");
  const std::string path = dir + "/beam.msh";
  line_mesh({0, 0, 0}, {1, 0, 0}, 4, "beam").write(path);
  for (int i = 0; i < 100; ++i) read_gmsh_mesh(path);
  const double before_gb = current_rss_gb();
  for (int i = 0; i < 1400; ++i) ASSERT_EQ(read_gmsh_mesh(path).n_nodes(), 5);
  const double growth_mb = 1e3 * (current_rss_gb() - before_gb);
  EXPECT_LT(growth_mb, 8.0) << "1,400 reads grew the process by " << growth_mb << " MB";
}

}  // namespace
