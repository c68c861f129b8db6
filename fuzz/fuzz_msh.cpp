// libFuzzer target: the .msh pre-check (io/msh_check.hpp) and, for what passes it, libgmsh
// itself through read_gmsh_mesh(): whatever the check lets through must not crash Gmsh.
#include <carbody/core/error.hpp>
#include <carbody/io/gmsh_reader.hpp>
#include <carbody/io/msh_check.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = carbody::fuzz::write_input(data, size, "mesh.msh");
  try {
    carbody::read_gmsh_mesh(path);
  } catch (const carbody::InputError&) {
  }
  return 0;
}
