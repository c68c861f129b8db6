// libFuzzer target: the ride vehicle file (ride/ride_model.hpp) and the ride model assembled from
// it. Bad input must be an InputError; anything else is a bug.
#include <carbody/core/error.hpp>
#include <carbody/ride/ride_model.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = carbody::fuzz::write_input(data, size, "vehicle.yaml");
  try {
    carbody::ride::assemble_ride_model(carbody::ride::read_ride_vehicle(path), 3);
  } catch (const carbody::InputError&) {
  }
  return 0;
}
