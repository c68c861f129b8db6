// libFuzzer target: the YAML model file (io/model_file.hpp) with the mesh it names
// (fuzz/seeds/msh/beam.msh, as beam.msh), up to validate(). Bad input must be an InputError;
// anything else (a crash, another exception, a hang, a leak) is a bug.
#include <carbody/core/error.hpp>
#include <carbody/io/model_file.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The mesh every seed names: a 4-element beam in groups beam, start and end.
  static const bool mesh = carbody::fuzz::copy_input(CARBODY_SOURCE_DIR "/fuzz/seeds/msh/beam.msh");
  (void)mesh;
  const std::string path = carbody::fuzz::write_input(data, size, "model.yaml");
  try {
    carbody::read_model_file(path);
  } catch (const carbody::InputError&) {
  }
  return 0;
}
