// libFuzzer target: the dva vehicle file (dva/vehicle_file.hpp) and the analytic beam it defines.
// Bad input must be an InputError; anything else is a bug.
#include <carbody/core/error.hpp>
#include <carbody/dva/vehicle_file.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = carbody::fuzz::write_input(data, size, "vehicle.yaml");
  try {
    const carbody::dva::VehicleFile vehicle = carbody::dva::read_vehicle_file(path);
    carbody::dva::vehicle_beam(vehicle.carbody);
  } catch (const carbody::InputError&) {
  }
  return 0;
}
