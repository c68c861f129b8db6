// Every input that once crashed, hung or was misreported (fuzz/regressions/<target>/, also seeds
// of the fuzz targets) read by the reader its folder names, in the normal build: it must end in
// an InputError (exit 2) or read cleanly, never in another exception.
#include <gtest/gtest.h>

#include <carbody/core/error.hpp>
#include <carbody/dva/vehicle_file.hpp>
#include <carbody/io/bdf_reader.hpp>
#include <carbody/io/gmsh_reader.hpp>
#include <carbody/io/inp_reader.hpp>
#include <carbody/io/model_file.hpp>
#include <carbody/ride/ride_model.hpp>
#include <filesystem>
#include <functional>

#include "../support/msh_writer.hpp"

namespace fs = std::filesystem;

namespace {

/// Reads every file of fuzz/regressions/<target>/ (copied into a fresh directory holding the
/// mesh the YAML models name); returns how many there were.
int read_all(const std::string& target, const std::function<void(const std::string&)>& read) {
  const fs::path folder = fs::path(CARBODY_SOURCE_DIR) / "fuzz" / "regressions" / target;
  const std::string dir = carbody::testing::fresh_directory("fuzz_regressions_" + target);
  fs::copy_file(fs::path(CARBODY_SOURCE_DIR) / "fuzz" / "seeds" / "msh" / "beam.msh",
                dir + "/beam.msh");
  int count = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string path = dir + "/" + entry.path().filename().string();
    fs::copy_file(entry.path(), path);
    ++count;
    try {
      read(path);
    } catch (const carbody::InputError& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos)
          << "the message names the file: " << error.what();
    } catch (const std::exception& error) {
      ADD_FAILURE() << entry.path() << ": not an InputError: " << error.what();
    }
  }
  return count;
}

}  // namespace

TEST(FuzzRegressions, ModelYaml) {
  EXPECT_GT(read_all("model_yaml", [](const std::string& p) { carbody::read_model_file(p); }), 0);
}

TEST(FuzzRegressions, Msh) {
  EXPECT_GT(read_all("msh", [](const std::string& p) { carbody::read_gmsh_mesh(p); }), 0);
}

TEST(FuzzRegressions, Inp) {
  EXPECT_GT(read_all("inp", [](const std::string& p) { carbody::read_inp(p); }), 0);
}

TEST(FuzzRegressions, Bdf) {
  EXPECT_GT(read_all("bdf", [](const std::string& p) { carbody::read_bdf(p); }), 0);
}

TEST(FuzzRegressions, Ride) {
  EXPECT_GT(read_all("ride",
                     [](const std::string& p) {
                       carbody::ride::assemble_ride_model(carbody::ride::read_ride_vehicle(p), 3);
                     }),
            0);
}

TEST(FuzzRegressions, Dva) {
  EXPECT_GT(read_all("dva",
                     [](const std::string& p) {
                       carbody::dva::vehicle_beam(carbody::dva::read_vehicle_file(p).carbody);
                     }),
            0);
}
