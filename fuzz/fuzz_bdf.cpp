// libFuzzer target: the Nastran bulk data (io/bdf_reader.hpp), up to validate(). Bad input must be
// an InputError; anything else (a crash, another exception, a hang, a leak) is a bug.
#include <carbody/core/error.hpp>
#include <carbody/io/bdf_reader.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = carbody::fuzz::write_input(data, size, "deck.bdf");
  try {
    carbody::read_bdf(path);
  } catch (const carbody::InputError&) {
  }
  return 0;
}
