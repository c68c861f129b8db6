#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/io/test_modes_csv.hpp>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace carbody {

namespace {

/// Fields of one CSV line (double quotes group, "" is a quote).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  for (std::string& field : fields) {
    const auto begin = field.find_first_not_of(" \t");
    const auto end = field.find_last_not_of(" \t");
    field = begin == std::string::npos ? "" : field.substr(begin, end - begin + 1);
  }
  return fields;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

struct ModeInfo {
  double frequency_hz = 0.0;
  double damping = 0.0;
  std::string label;
  int line = 0;
};

/// One data row, its fields looked up by the header's column names; `where` is "path:line".
struct CsvRow {
  const std::map<std::string, int>& column;
  const std::vector<std::string>& fields;
  std::string where;

  /// The field of column `name`, "" when the column or the field is missing.
  std::string field(const char* name) const {
    const auto it = column.find(name);
    if (it == column.end() || it->second >= static_cast<int>(fields.size())) return "";
    return fields[it->second];
  }
  /// The number in column `name`; NaN when empty and not `required`.
  double number(const char* name, bool required) const {
    const std::string value = field(name);
    if (value.empty()) {
      CARBODY_REQUIRE(!required, where << ": no value in column '" << name << "'");
      return std::nan("");
    }
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    CARBODY_REQUIRE(*end == '\0' && std::isfinite(x),
                    where << ": column '" << name << "': '" << value << "' is not a number");
    return x;
  }
};

/// The header's columns (lower case) by index; it must have the required ones.
std::map<std::string, int> read_header(const std::vector<std::string>& fields,
                                       const std::string& where) {
  std::map<std::string, int> column;
  for (std::size_t k = 0; k < fields.size(); ++k) column[lower(fields[k])] = static_cast<int>(k);
  for (const char* required : {"mode", "frequency_hz", "direction", "value"})
    CARBODY_REQUIRE(column.count(required),
                    where << ": the header has no '" << required << "' column");
  CARBODY_REQUIRE(
      column.count("node") || (column.count("x") && column.count("y") && column.count("z")),
      where << ": the header needs a 'node' column or 'x', 'y', 'z' columns");
  return column;
}

/// The row's mode number; its frequency, damping and label go to `modes` (the same on every row
/// of the mode).
int read_mode(const CsvRow& row, int line_number, std::map<int, ModeInfo>& modes) {
  const double mode_value = row.number("mode", true);
  CARBODY_REQUIRE(mode_value >= 1 && mode_value == std::floor(mode_value),
                  row.where << ": mode must be a positive integer");
  const int mode = static_cast<int>(mode_value);
  ModeInfo info;
  info.frequency_hz = row.number("frequency_hz", true);
  const double damping = row.number("damping_ratio", false);
  info.damping = std::isnan(damping) ? 0.0 : damping;
  info.label = row.field("label");
  info.line = line_number;
  const auto known = modes.find(mode);
  if (known == modes.end()) {
    modes[mode] = info;
  } else {
    CARBODY_REQUIRE(known->second.frequency_hz == info.frequency_hz &&
                        known->second.damping == info.damping && known->second.label == info.label,
                    row.where << ": mode " << mode << " has another frequency, damping or label "
                              << "than on line " << known->second.line);
  }
  return mode;
}

/// The row's sensor point (node id and/or x, y, z), added to `shapes` when new.
int read_point(const CsvRow& row, ModeShapeSet& shapes, std::map<std::string, int>& point_of) {
  const std::string node_text = row.field("node");
  const Vec3 x(row.number("x", false), row.number("y", false), row.number("z", false));
  CARBODY_REQUIRE(!node_text.empty() || x.allFinite(),
                  row.where << ": a sensor needs a node id or x, y, z coordinates");
  long node_id = 0;
  if (!node_text.empty()) {
    char* end = nullptr;
    node_id = std::strtol(node_text.c_str(), &end, 10);
    CARBODY_REQUIRE(*end == '\0', row.where << ": node '" << node_text << "' is not an integer");
  }
  std::ostringstream point_key;
  point_key.precision(17);
  if (!node_text.empty()) point_key << "node " << node_id;
  if (x.allFinite()) point_key << " at " << x.x() << " " << x.y() << " " << x.z();
  auto point = point_of.find(point_key.str());
  if (point == point_of.end()) {
    point = point_of
                .emplace(point_key.str(),
                         shapes.add_point(node_text.empty() ? -shapes.n_points() - 1 : node_id,
                                          x.allFinite() ? x : Vec3::Constant(std::nan(""))))
                .first;
  }
  return point->second;
}

/// The row's sensor direction (unit vector), a rotation for rx, ry, rz.
Vec3 read_direction(const CsvRow& row, bool& rotation) {
  const std::string direction = lower(row.field("direction"));
  Vec3 d = Vec3::Zero();
  rotation = false;
  static const std::map<std::string, Vec3> axes = {
      {"x", Vec3::UnitX()},   {"y", Vec3::UnitY()},   {"z", Vec3::UnitZ()},
      {"+x", Vec3::UnitX()},  {"+y", Vec3::UnitY()},  {"+z", Vec3::UnitZ()},
      {"-x", -Vec3::UnitX()}, {"-y", -Vec3::UnitY()}, {"-z", -Vec3::UnitZ()}};
  if (axes.count(direction)) {
    d = axes.at(direction);
  } else if (direction == "rx" || direction == "ry" || direction == "rz") {
    d = Vec3::Unit(direction[1] - 'x');
    rotation = true;
  } else {
    std::istringstream components(direction);
    CARBODY_REQUIRE(components >> d.x() >> d.y() >> d.z() && d.norm() > 0.0,
                    row.where << ": direction '" << row.field("direction")
                              << "' (expected x, y, z, -x, -y, -z, rx, ry, rz or \"dx dy dz\")");
    std::string rest;
    CARBODY_REQUIRE(!(components >> rest), row.where << ": direction '" << row.field("direction")
                                                     << "' has more than three components");
  }
  d.normalize();
  return d;
}

}  // namespace

ModeShapeSet read_test_modes_csv(const std::string& path) {
  std::ifstream in(path);
  CARBODY_REQUIRE(in, path << ": cannot open the test-data file");
  std::map<std::string, int> column;
  std::string text;
  int line_number = 0;
  ModeShapeSet shapes;
  shapes.source = path;
  std::map<int, ModeInfo> modes;
  // channel key (point key + direction text) → channel index; values per (channel, mode).
  std::map<std::string, int> point_of, channel_of;
  std::map<std::pair<int, int>, double> values;
  while (std::getline(in, text)) {
    ++line_number;
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    const std::vector<std::string> fields = csv_fields(text);
    const std::string where = path + ":" + std::to_string(line_number);
    if (column.empty()) {
      column = read_header(fields, where);
      continue;
    }
    const CsvRow row{column, fields, where};
    const int mode = read_mode(row, line_number, modes);
    const int point = read_point(row, shapes, point_of);
    bool rotation = false;
    const Vec3 d = read_direction(row, rotation);
    std::ostringstream channel_key;
    channel_key.precision(12);
    channel_key << point << (rotation ? " r " : " t ") << d.x() << " " << d.y() << " " << d.z();
    auto channel = channel_of.find(channel_key.str());
    if (channel == channel_of.end()) {
      shapes.add_channel(point, d, rotation);
      channel = channel_of.emplace(channel_key.str(), shapes.n_channels() - 1).first;
    }
    CARBODY_REQUIRE(
        values.emplace(std::make_pair(channel->second, mode), row.number("value", true)).second,
        where << ": a second value of mode " << mode << " for the same sensor "
              << "and direction");
  }
  CARBODY_REQUIRE(!column.empty(), path << ": no header row");
  CARBODY_REQUIRE(!modes.empty(), path << ": no data rows");
  shapes.values.resize(shapes.n_channels(), static_cast<Eigen::Index>(modes.size()));
  int m = 0;
  for (const auto& [mode, info] : modes) {
    for (int c = 0; c < shapes.n_channels(); ++c) {
      const auto value = values.find({c, mode});
      CARBODY_REQUIRE(value != values.end(),
                      path << ": mode " << mode << " has no value for the sensor channel " << c + 1
                           << " (point " << shapes.point_ids[shapes.channel_point[c]]
                           << "); every channel needs a value in every mode");
      shapes.values(c, m) = value->second;
    }
    shapes.frequency_hz.push_back(info.frequency_hz);
    shapes.damping_ratio.push_back(info.damping);
    shapes.labels.push_back(info.label);
    ++m;
  }
  shapes.check();
  return shapes;
}

}  // namespace carbody
