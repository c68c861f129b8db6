#include <carbody/core/error.hpp>
#include <carbody/core/types.hpp>
#include <carbody/core/yaml_reader.hpp>
#include <carbody/dva/vehicle_file.hpp>
#include <cmath>
#include <filesystem>
#include <set>

namespace carbody::dva {

namespace {

using VehicleReader = YamlReader;

CarBodyInput read_carbody(const VehicleReader& reader, const YAML::Node& node) {
  const std::string what = "carbody";
  reader.check_keys(
      node, what,
      {"length", "mass", "pitch_inertia", "bending_frequency_hz", "EI", "damping_ratio"});
  CarBodyInput carbody;
  carbody.where = reader.where(node);
  carbody.length = reader.positive(node, "length", what, Quantity::Length);
  carbody.mass = reader.positive(node, "mass", what, Quantity::Mass);
  const bool has_frequency = VehicleReader::has(node, "bending_frequency_hz");
  const bool has_stiffness = VehicleReader::has(node, "EI");
  CARBODY_REQUIRE(
      has_frequency != has_stiffness,
      carbody.where
          << ": carbody needs exactly one of bending_frequency_hz [Hz] (bare-body first vertical "
             "bending) or EI [N·m²]"
          << (has_frequency ? ", not both" : ""));
  if (has_frequency)
    carbody.bending_frequency_hz =
        reader.positive(node, "bending_frequency_hz", what, Quantity::Frequency);
  if (has_stiffness)
    carbody.bending_stiffness = reader.positive(node, "EI", what, Quantity::BendingStiffness);
  if (VehicleReader::has(node, "pitch_inertia"))
    carbody.pitch_inertia = reader.positive(node, "pitch_inertia", what, Quantity::Inertia);
  if (const auto ratio = reader.optional_number(node, "damping_ratio", what)) {
    CARBODY_REQUIRE(*ratio >= 0.0 && *ratio < 1.0,
                    reader.where(node["damping_ratio"])
                        << ": carbody.damping_ratio must be in [0, 1), got " << *ratio);
    carbody.damping_ratio = *ratio;
  }
  return carbody;
}

EquipmentInput read_item(const VehicleReader& reader, const YAML::Node& node, std::size_t index,
                         double length) {
  std::string what = "equipment[" + std::to_string(index) + "]";
  reader.check_keys(node, what,
                    {"name", "mass", "position", "suspension_frequency_hz", "stiffness", "rigid",
                     "damping_ratio", "damping", "mounts"});
  EquipmentInput item;
  item.where = reader.where(node);
  CARBODY_REQUIRE(VehicleReader::has(node, "name") && node["name"].IsScalar(),
                  item.where << ": " << what << " needs a name (e.g. name: E3)");
  item.name = node["name"].as<std::string>();
  what += " '" + item.name + "'";
  item.mass = reader.positive(node, "mass", what, Quantity::Mass);
  item.position = reader.required_number(node, "position", what);
  CARBODY_REQUIRE(item.position >= 0.0 && item.position <= length,
                  reader.where(node["position"])
                      << ": " << what << ".position = " << item.position
                      << " m is outside the car body [0, " << length
                      << "] m (measured from the car-body end, not from the centre)");
  item.rigid = reader.flag(node, "rigid", what, false);
  const bool has_frequency = VehicleReader::has(node, "suspension_frequency_hz");
  const bool has_stiffness = VehicleReader::has(node, "stiffness");
  const int n_specs = (has_frequency ? 1 : 0) + (has_stiffness ? 1 : 0) + (item.rigid ? 1 : 0);
  CARBODY_REQUIRE(
      n_specs == 1,
      item.where << ": " << what
                 << " needs exactly one of suspension_frequency_hz [Hz], stiffness [N/m] "
                    "or rigid: true (found "
                 << n_specs << ")");
  if (has_frequency)
    item.suspension_frequency_hz =
        reader.positive(node, "suspension_frequency_hz", what, Quantity::Frequency);
  if (has_stiffness) item.stiffness = reader.positive(node, "stiffness", what, Quantity::Stiffness);
  const bool has_ratio = VehicleReader::has(node, "damping_ratio");
  const bool has_damping = VehicleReader::has(node, "damping");
  CARBODY_REQUIRE(!(has_ratio && has_damping),
                  item.where << ": " << what << ": give damping_ratio or damping, not both");
  CARBODY_REQUIRE(!(item.rigid && (has_ratio || has_damping)),
                  item.where << ": " << what << ": a rigid mount takes no damping");
  if (has_ratio) {
    item.damping_ratio =
        reader.number(node["damping_ratio"], what + ".damping_ratio", Quantity::Fraction);
    CARBODY_REQUIRE(*item.damping_ratio >= 0.0, reader.where(node["damping_ratio"])
                                                    << ": " << what
                                                    << ".damping_ratio must be >= 0");
  }
  if (has_damping) {
    item.damping = reader.number(node["damping"], what + ".damping", Quantity::Damping);
    CARBODY_REQUIRE(*item.damping >= 0.0, reader.where(node["damping"])
                                              << ": " << what << ".damping must be >= 0 N·s/m");
  }
  if (VehicleReader::has(node, "mounts")) {
    const long mounts = reader.integer(node["mounts"], what + ".mounts", 1, 999'999);
    item.mounts = static_cast<int>(mounts);
  }
  return item;
}

/// read_vehicle_file without the net for yaml-cpp exceptions.
VehicleFile read_vehicle(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "vehicle file");
  const VehicleReader reader(path);
  CARBODY_REQUIRE(root.IsMap(),
                  path << ": a vehicle file must be a YAML mapping with a carbody: section");
  CARBODY_REQUIRE(VehicleReader::has(root, "carbody"),
                  path << ":1: vehicle file has no carbody: section (carbody: {length, mass, "
                          "bending_frequency_hz or EI})");
  VehicleFile vehicle;
  vehicle.path = path;
  vehicle.carbody = read_carbody(reader, root["carbody"]);
  for (const auto& entry : root) {
    const std::string key = reader.text(entry.first, "vehicle file key");
    if (key != "carbody" && key != "equipment") vehicle.other_sections.push_back(key);
  }
  if (VehicleReader::has(root, "equipment")) {
    const YAML::Node list = root["equipment"];
    CARBODY_REQUIRE(list.IsSequence(),
                    reader.where(list)
                        << ": equipment must be a list (- {name: ..., mass: ..., ...})");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      EquipmentInput item = read_item(reader, list[i], i, vehicle.carbody.length);
      CARBODY_REQUIRE(names.insert(item.name).second,
                      item.where << ": equipment name '" << item.name << "' is used twice");
      vehicle.equipment.push_back(std::move(item));
    }
  }
  return vehicle;
}

}  // namespace

VehicleFile read_vehicle_file(const std::string& path) {
  try {
    return read_vehicle(path);
  } catch (const YAML::Exception& error) {
    throw_yaml_input_error(path, error);
  }
}

DvaInputKind classify_dva_input(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "dva input file");
  if (!root.IsMap()) return DvaInputKind::Unknown;
  if (VehicleReader::has(root, "carbody")) return DvaInputKind::Vehicle;
  if (VehicleReader::has(root, "mesh")) return DvaInputKind::Model;
  return DvaInputKind::Unknown;
}

FreeFreeBeam vehicle_beam(const CarBodyInput& carbody) {
  if (carbody.bending_stiffness)
    return FreeFreeBeam(carbody.length, carbody.mass, *carbody.bending_stiffness);
  CARBODY_REQUIRE(carbody.bending_frequency_hz.has_value(),
                  carbody.where << ": carbody needs bending_frequency_hz or EI");
  return FreeFreeBeam::from_bending_frequency(carbody.length, carbody.mass,
                                              *carbody.bending_frequency_hz);
}

Absorber specified_absorber(const EquipmentInput& item) {
  if (item.rigid) return rigid_absorber(item.name, item.mass, item.position);
  Absorber absorber;
  absorber.name = item.name;
  absorber.mass = item.mass;
  absorber.position = item.position;
  if (item.stiffness) {
    absorber.stiffness = *item.stiffness;
  } else {
    const double omega = 2.0 * kPi * item.suspension_frequency_hz.value_or(0.0);
    absorber.stiffness = item.mass * omega * omega;
  }
  const double critical = 2.0 * std::sqrt(absorber.stiffness * item.mass);
  absorber.damping = item.damping ? *item.damping : item.damping_ratio.value_or(0.0) * critical;
  return absorber;
}

double specified_damping_ratio(const EquipmentInput& item) {
  if (item.rigid) return 0.0;
  const Absorber absorber = specified_absorber(item);
  return absorber.damping / (2.0 * std::sqrt(absorber.stiffness * absorber.mass));
}

}  // namespace carbody::dva
