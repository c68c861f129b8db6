#include <algorithm>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/io/uff.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace carbody {

namespace {

constexpr const char* kDelimiter = "    -1";

/// Appends Fortran Ew.d / Dw.d to `text`: the characters of printf's "%*.*E" (right-aligned in
/// `width`, `digits` after the point, upper case, NAN/INF as printf), the exponent letter D for D
/// formats. std::to_chars with a precision is printf's %.*e in the C locale, several times
/// faster: the mode datasets are millions of these numbers.
void append_fortran_real(std::string& text, double value, int width, int digits, char exponent) {
  char buffer[64];
  const std::to_chars_result written =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific, digits);
  CARBODY_ASSERT(written.ec == std::errc());
  const char* end = written.ptr;
  const auto length = static_cast<int>(end - buffer);
  if (length < width) text.append(static_cast<std::size_t>(width - length), ' ');
  for (const char* c = buffer; c != end; ++c) {
    const char upper = (*c >= 'a' && *c <= 'z') ? static_cast<char>(*c - 'a' + 'A') : *c;
    text.push_back(upper == 'E' ? exponent : upper);
  }
}

std::string fortran_real(double value, int width, int digits, char exponent) {
  std::string text;
  append_fortran_real(text, value, width, digits, exponent);
  return text;
}

/// Appends the integer right-aligned in `width` (printf's "%*ld").
void append_integer(std::string& text, long value, int width) {
  char buffer[32];
  const std::to_chars_result written = std::to_chars(buffer, buffer + sizeof buffer, value);
  CARBODY_ASSERT(written.ec == std::errc());
  const char* end = written.ptr;
  const auto length = static_cast<int>(end - buffer);
  if (length < width) text.append(static_cast<std::size_t>(width - length), ' ');
  text.append(buffer, static_cast<std::size_t>(end - buffer));
}

std::string id_line(std::string text) {
  if (text.empty()) text = "NONE";
  if (text.size() > 80) text.resize(80);
  return text;
}

/// write_uff with the values of mode m at channel c in values(c, m) instead of shapes.values
/// (the FE modes are written from SolveOutcome::nodal_modes without a copy).
void write_uff_values(const std::string& path, const ModeShapeSet& shapes,
                      const Eigen::MatrixXd& values, const UffHeader& header) {
  CARBODY_REQUIRE(values.rows() == shapes.n_channels() && values.cols() == shapes.n_modes(),
                  path << ": " << values.rows() << " × " << values.cols() << " values for "
                       << shapes.n_channels() << " channels and " << shapes.n_modes() << " modes");
  const std::vector<std::array<int, 3>> translations = shapes.translation_channels();
  std::vector<std::array<int, 3>> rotations(shapes.n_points(), {{-1, -1, -1}});
  for (int c = 0; c < shapes.n_channels(); ++c) {
    if (!shapes.channel_rotation[c]) continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (shapes.channel_direction[c](axis) > 1.0 - 1e-12)
        rotations[shapes.channel_point[c]][axis] = c;
    }
  }
  bool six_dof = shapes.n_points() > 0;
  for (int p = 0; p < shapes.n_points(); ++p) {
    for (int axis = 0; axis < 3; ++axis) {
      CARBODY_REQUIRE(translations[p][axis] >= 0, path << ": point " << shapes.point_ids[p]
                                                       << " has no "
                                                       << "XYZ"[axis] << " translation to write");
      if (rotations[p][axis] < 0) six_dof = false;
    }
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << kDelimiter << "\n   164\n";
    char line[160];
    std::snprintf(line, sizeof line, "%10d%-20s%10d\n", 1, "SI", 2);
    out << line;
    for (int k = 0; k < 3; ++k) out << fortran_real(1.0, 25, 16, 'D');
    out << "\n" << fortran_real(273.15, 25, 16, 'D') << "\n" << kDelimiter << "\n";

    out << kDelimiter << "\n  2411\n";
    for (int p = 0; p < shapes.n_points(); ++p) {
      std::snprintf(line, sizeof line, "%10ld%10d%10d%10d\n", shapes.point_ids[p], 1, 1, 11);
      out << line;
      for (int k = 0; k < 3; ++k) out << fortran_real(shapes.point_coordinates[p](k), 25, 16, 'D');
      out << "\n";
    }
    out << kDelimiter << "\n";

    const int n_values = six_dof ? 6 : 3;
    for (int m = 0; m < shapes.n_modes(); ++m) {
      out << kDelimiter << "\n    55\n";
      out << id_line("carbody modes of " + header.model_file) << "\n"
          << id_line(header.normalisation) << "\nNONE\n"
          << id_line(shapes.labels[m]) << "\n";
      std::snprintf(line, sizeof line, "Mode %d, frequency %.6g Hz\n", m + 1,
                    shapes.frequency_hz[m]);
      out << line;
      std::snprintf(line, sizeof line, "%10d%10d%10d%10d%10d%10d\n", 1, 2, six_dof ? 3 : 2, 8, 2,
                    n_values);
      out << line;
      std::snprintf(line, sizeof line, "%10d%10d%10d%10d\n", 2, 4, 1, m + 1);
      out << line;
      out << fortran_real(shapes.frequency_hz[m], 13, 5, 'E') << fortran_real(1.0, 13, 5, 'E')
          << fortran_real(shapes.damping_ratio[m], 13, 5, 'E') << fortran_real(0.0, 13, 5, 'E')
          << "\n";
      std::string record;  // one point's two records, written at once
      for (int p = 0; p < shapes.n_points(); ++p) {
        record.clear();
        append_integer(record, shapes.point_ids[p], 10);
        record.push_back('\n');
        for (int k = 0; k < n_values; ++k) {
          const int c = k < 3 ? translations[p][k] : rotations[p][k - 3];
          append_fortran_real(record, values(c, m), 13, 5, 'E');
        }
        record.push_back('\n');
        out.write(record.data(), static_cast<std::streamsize>(record.size()));
      }
      out << kDelimiter << "\n";
    }
  });
}

/// The points and channels of nodal_mode_shapes, its values left empty.
ModeShapeSet nodal_channels(const Mesh& mesh, const std::vector<double>& frequency_hz,
                            const std::vector<std::string>& labels) {
  ModeShapeSet shapes;
  shapes.source = "FE modes";
  for (int node = 0; node < mesh.n_nodes(); ++node) {
    const int p = shapes.add_point(mesh.node_id(node), mesh.coordinates(node));
    for (int d = 0; d < kDofsPerNode; ++d) shapes.add_channel(p, Vec3::Unit(d % 3), d >= 3);
  }
  shapes.frequency_hz = frequency_hz;
  shapes.damping_ratio.assign(frequency_hz.size(), 0.0);
  shapes.labels = labels;
  shapes.labels.resize(frequency_hz.size());
  return shapes;
}

}  // namespace

void write_uff(const std::string& path, const ModeShapeSet& shapes, const UffHeader& header) {
  shapes.check();
  write_uff_values(path, shapes, shapes.values, header);
}

ModeShapeSet nodal_mode_shapes(const Mesh& mesh, const Eigen::MatrixXd& nodal_modes,
                               const std::vector<double>& frequency_hz,
                               const std::vector<std::string>& labels) {
  CARBODY_REQUIRE(
      static_cast<Eigen::Index>(frequency_hz.size()) == nodal_modes.cols() &&
          nodal_modes.rows() == static_cast<Eigen::Index>(kDofsPerNode) * mesh.n_nodes(),
      "nodal mode shapes: " << frequency_hz.size() << " frequencies for " << nodal_modes.cols()
                            << " modes of " << nodal_modes.rows() << " values, " << mesh.n_nodes()
                            << " nodes");
  ModeShapeSet shapes = nodal_channels(mesh, frequency_hz, labels);
  shapes.values = nodal_modes;  // channel 6·node + d is row 6·node + d
  return shapes;
}

void write_uff_modes(const std::string& path, const Model& model, const SolveOutcome& outcome) {
  std::vector<double> frequencies;
  std::vector<std::string> labels;
  for (int m = 0; m < outcome.modal.n_modes(); ++m) {
    frequencies.push_back(frequency_hz(outcome.modal.omega2(m)));
    labels.push_back(m < static_cast<int>(outcome.labels.size()) ? outcome.labels[m].text() : "");
  }
  // The channels of every node without a copy of the shapes (~2 GB at 3.7M equations): channel
  // 6·node + d is row 6·node + d of nodal_modes.
  const ModeShapeSet channels = nodal_channels(model.mesh, frequencies, labels);
  write_uff_values(path, channels, outcome.nodal_modes,
                   {model.source, "mass-normalised modes (phi^T M phi = 1), SI: m, rad"});
}

namespace {

struct Line {
  int number;  ///< 1-based line number in the file
  std::string text;
};

class UffParser {
 public:
  explicit UffParser(std::string path) : m_path(std::move(path)) {}

  [[noreturn]] void fail(const Line& line, const std::string& message) const {
    throw InputError(m_path + ":" + std::to_string(line.number) + ": " + message);
  }

  double real(const Line& line, std::string field) const {
    std::replace(field.begin(), field.end(), 'D', 'E');
    std::replace(field.begin(), field.end(), 'd', 'e');
    const char* begin = field.c_str();
    while (*begin == ' ') ++begin;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (end == begin || (end && *end != '\0') || !std::isfinite(value))
      fail(line, "expected a real number, found '" + field + "'");
    return value;
  }

  /// Whitespace-separated integers of a record.
  std::vector<long> integers(const Line& line, std::size_t minimum) const {
    std::istringstream in(line.text);
    std::vector<long> values;
    std::string token;
    while (in >> token) {
      char* end = nullptr;
      const long value = std::strtol(token.c_str(), &end, 10);
      if (*end != '\0') fail(line, "expected integers, found '" + token + "'");
      values.push_back(value);
    }
    if (values.size() < minimum)
      fail(line, "expected " + std::to_string(minimum) + " integers, found " +
                     std::to_string(values.size()));
    return values;
  }

  /// Reals of a record: fixed 13-column fields (E13.5, which may touch) or, with `free_format`,
  /// blank-separated values (double precision records).
  std::vector<double> reals(const Line& line, bool free_format) const {
    std::vector<double> values;
    std::string text = line.text;
    while (!text.empty() && (text.back() == ' ' || text.back() == '\r')) text.pop_back();
    if (free_format) {
      std::istringstream in(text);
      std::string token;
      while (in >> token) values.push_back(real(line, token));
    } else {
      for (std::size_t i = 0; i < text.size(); i += 13)
        values.push_back(real(line, text.substr(i, 13)));
    }
    return values;
  }

  const std::string& path() const { return m_path; }

 private:
  std::string m_path;
};

struct Dataset55 {
  int first_line = 0;
  std::string label;
  double frequency_hz = 0.0;
  double damping = 0.0;
  bool six_dof = false;
  std::vector<long> nodes;
  std::vector<std::array<double, 6>> values;
};

std::string trimmed(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

/// The lines of `path`, numbered from 1, without their carriage returns.
std::vector<Line> read_lines(const std::string& path) {
  std::ifstream in(path);
  CARBODY_REQUIRE(in, path << ": cannot open the UFF file");
  std::vector<Line> lines;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    lines.push_back({number, text});
  }
  return lines;
}

/// Dataset 2411 (two records a node) or 15 (one) in lines [first, end): node ids and
/// coordinates (in the file's units).
void read_nodes(const UffParser& parser, const std::vector<Line>& lines, long type,
                std::size_t first, std::size_t end, std::vector<long>& node_ids,
                std::vector<Vec3>& node_coordinates) {
  const std::size_t step = type == 2411 ? 2 : 1;
  if ((end - first) % step != 0)
    parser.fail(lines[end - 1], "dataset 2411: every node needs two records");
  for (std::size_t k = first; k < end; k += step) {
    const Line& record = lines[k];
    Vec3 x;
    std::vector<long> fields;
    if (type == 2411) {
      fields = parser.integers(record, 3);
      const std::vector<double> xyz = parser.reals(lines[k + 1], true);
      if (xyz.size() != 3) parser.fail(lines[k + 1], "dataset 2411: expected 3 coordinates");
      x = Vec3(xyz[0], xyz[1], xyz[2]);
    } else {
      fields = parser.integers({record.number, record.text.substr(0, 40)}, 3);
      const std::vector<double> xyz = parser.reals(
          {record.number, record.text.size() > 40 ? record.text.substr(40) : ""}, false);
      if (xyz.size() != 3) parser.fail(record, "dataset 15: expected 3 coordinates");
      x = Vec3(xyz[0], xyz[1], xyz[2]);
    }
    for (int f = 1; f <= 2; ++f) {
      if (fields[f] != 0 && fields[f] != 1)
        parser.fail(record, "node " + std::to_string(fields[0]) + ": coordinate system " +
                                std::to_string(fields[f]) +
                                " (only the global system, 0 or 1, is supported)");
    }
    node_ids.push_back(fields[0]);
    node_coordinates.push_back(x);
  }
}

/// Dataset 55 in lines [first, end) (its type line `type_line`): one normal mode.
Dataset55 read_dataset_55(const UffParser& parser, const std::vector<Line>& lines,
                          const Line& type_line, std::size_t first, std::size_t end) {
  const std::string& path = parser.path();
  CARBODY_REQUIRE(end - first >= 8, path << ":" << type_line.number
                                         << ": dataset 55 has fewer than 8 header records");
  Dataset55 set;
  set.first_line = type_line.number;
  const std::string label = trimmed(lines[first + 3].text);
  set.label = label == "NONE" || label == "None" ? "" : label;
  const std::vector<long> definition = parser.integers(lines[first + 5], 6);
  const long analysis = definition[1], characteristic = definition[2], data_type = definition[4],
             n_values = definition[5];
  if (analysis != 2)
    parser.fail(lines[first + 5], "dataset 55: analysis type " + std::to_string(analysis) +
                                      " (only 2, normal mode, is read)");
  if (characteristic != 2 && characteristic != 3)
    parser.fail(lines[first + 5],
                "dataset 55: data characteristic " + std::to_string(characteristic) +
                    " (only 2, 3-DOF translation, and 3, 6-DOF vector, are read)");
  if (data_type != 2 && data_type != 4)
    parser.fail(lines[first + 5], "dataset 55: data type " + std::to_string(data_type) +
                                      " (only real data, 2 or 4, is read)");
  const int expected = characteristic == 2 ? 3 : 6;
  if (n_values != expected)
    parser.fail(lines[first + 5], "dataset 55: " + std::to_string(n_values) +
                                      " values per node for data characteristic " +
                                      std::to_string(characteristic) + " (expected " +
                                      std::to_string(expected) + ")");
  set.six_dof = characteristic == 3;
  parser.integers(lines[first + 6], 4);
  const std::vector<double> parameters = parser.reals(lines[first + 7], data_type == 4);
  if (parameters.size() < 3)
    parser.fail(lines[first + 7], "dataset 55: record 8 needs frequency, modal mass and damping");
  set.frequency_hz = parameters[0];
  set.damping = parameters[2];
  std::size_t k = first + 8;
  while (k < end) {
    const std::vector<long> node = parser.integers(lines[k], 1);
    std::array<double, 6> values{};
    int n_read = 0;
    ++k;
    while (n_read < expected) {
      if (k >= end)
        parser.fail(lines[k - 1], "dataset 55: node " + std::to_string(node[0]) + " has " +
                                      std::to_string(n_read) + " of " + std::to_string(expected) +
                                      " values");
      for (double v : parser.reals(lines[k], data_type == 4)) {
        if (n_read >= expected)
          parser.fail(lines[k], "dataset 55: more values than the record 6 count");
        values[n_read++] = v;
      }
      ++k;
    }
    set.nodes.push_back(node[0]);
    set.values.push_back(values);
  }
  return set;
}

/// The shapes of the modes at the nodes (coordinates and translations in SI: file value /
/// `length_factor`); nodes without coordinates when the file has no 2411/15.
ModeShapeSet mode_shapes(const std::string& path, const std::vector<long>& node_ids,
                         const std::vector<Vec3>& node_coordinates,
                         const std::vector<Dataset55>& modes, double length_factor) {
  ModeShapeSet shapes;
  shapes.source = path;
  std::map<long, int> point_of;
  for (std::size_t p = 0; p < node_ids.size(); ++p) {
    CARBODY_REQUIRE(!point_of.count(node_ids[p]),
                    path << ": node " << node_ids[p] << " is defined twice");
    point_of[node_ids[p]] = shapes.add_point(node_ids[p], node_coordinates[p] / length_factor);
  }
  bool six_dof = false;
  for (const Dataset55& set : modes) {
    six_dof = six_dof || set.six_dof;
    for (long node : set.nodes) {
      if (!point_of.count(node)) {
        CARBODY_REQUIRE(node_ids.empty(), path << ":" << set.first_line << ": dataset 55 node "
                                               << node << " is not in the file's dataset 2411/15");
        point_of[node] = shapes.add_point(node, Vec3::Constant(std::nan("")));
      }
    }
  }
  // Channels: X Y Z (and RX RY RZ) at every point that some dataset 55 gives.
  std::vector<char> has_data(shapes.n_points(), 0);
  for (const Dataset55& set : modes) {
    for (long node : set.nodes) has_data[point_of[node]] = 1;
  }
  std::vector<int> first_channel(shapes.n_points(), -1);
  const int per_point = six_dof ? 6 : 3;
  for (int p = 0; p < shapes.n_points(); ++p) {
    if (!has_data[p]) continue;
    first_channel[p] = shapes.n_channels();
    for (int k = 0; k < per_point; ++k) shapes.add_channel(p, Vec3::Unit(k % 3), k >= 3);
  }
  shapes.values =
      Eigen::MatrixXd::Zero(shapes.n_channels(), static_cast<Eigen::Index>(modes.size()));
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const Dataset55& set = modes[m];
    for (std::size_t n = 0; n < set.nodes.size(); ++n) {
      const int c = first_channel[point_of[set.nodes[n]]];
      for (int k = 0; k < (set.six_dof ? 6 : 3); ++k)
        shapes.values(c + k, static_cast<Eigen::Index>(m)) =
            k < 3 ? set.values[n][k] / length_factor : set.values[n][k];
    }
    shapes.frequency_hz.push_back(set.frequency_hz);
    shapes.damping_ratio.push_back(set.damping);
    shapes.labels.push_back(set.label);
  }
  shapes.check();
  return shapes;
}

}  // namespace

ModeShapeSet read_uff(const std::string& path) {
  const std::vector<Line> lines = read_lines(path);
  const UffParser parser(path);
  std::vector<long> node_ids;
  std::vector<Vec3> node_coordinates;
  std::vector<Dataset55> modes;
  double length_factor = 1.0;

  std::size_t i = 0;
  while (i < lines.size()) {
    if (trimmed(lines[i].text).empty()) {
      ++i;
      continue;
    }
    if (trimmed(lines[i].text) != "-1")
      parser.fail(lines[i], "expected the dataset delimiter '    -1'");
    CARBODY_REQUIRE(i + 1 < lines.size(), path << ":" << lines[i].number
                                               << ": a dataset delimiter at the end of the file");
    const Line& type_line = lines[i + 1];
    const std::vector<long> type_fields =
        parser.integers({type_line.number, type_line.text.substr(0, 6)}, 1);
    const long type = type_fields[0];
    std::size_t end = i + 2;
    while (end < lines.size() && trimmed(lines[end].text) != "-1") ++end;
    CARBODY_REQUIRE(end < lines.size(), path << ":" << type_line.number << ": dataset " << type
                                             << " is not closed by '    -1'");
    const std::size_t first = i + 2;  // first record of the dataset
    if (type == 164) {
      CARBODY_REQUIRE(end - first >= 2,
                      path << ":" << type_line.number << ": dataset 164 needs two records");
      const std::vector<double> factors = parser.reals(lines[first + 1], true);
      if (factors.empty() || factors[0] <= 0.0)
        parser.fail(lines[first + 1], "dataset 164: expected a positive length factor");
      length_factor = factors[0];
    } else if (type == 2411 || type == 15) {
      read_nodes(parser, lines, type, first, end, node_ids, node_coordinates);
    } else if (type == 55) {
      modes.push_back(read_dataset_55(parser, lines, type_line, first, end));
    }
    i = end + 1;
  }
  CARBODY_REQUIRE(!modes.empty(), path << ": no dataset 55 (normal-mode shapes) in the file");
  return mode_shapes(path, node_ids, node_coordinates, modes, length_factor);
}

}  // namespace carbody
