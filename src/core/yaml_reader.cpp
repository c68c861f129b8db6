#include <carbody/core/error.hpp>
#include <carbody/core/yaml_reader.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace carbody {

namespace {

/// More nodes than this are refused: aliases can make a small file expand to billions of nodes,
/// and every input file carbody reads has a few thousand at most.
constexpr std::size_t kMaxYamlNodes = 1'000'000;

/// Walks the whole tree without recursion (a 100,000-deep nesting is a valid file) and fails on
/// the first mapping that repeats a key.
void check_tree(const YAML::Node& root, const std::string& path) {
  std::vector<YAML::Node> stack{root};
  std::size_t visited = 0;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    CARBODY_REQUIRE(++visited <= kMaxYamlNodes,
                    path << ": more than " << kMaxYamlNodes
                         << " YAML nodes (aliases that expand recursively?)");
    if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& entry : node) {
        if (entry.first.IsScalar()) {
          CARBODY_REQUIRE(keys.insert(entry.first.Scalar()).second,
                          path << ":" << entry.first.Mark().line + 1 << ": key '"
                               << entry.first.Scalar()
                               << "' appears twice in the same mapping (YAML forbids it)");
        }
        stack.push_back(entry.second);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) stack.push_back(item);
    }
  }
}

}  // namespace

void throw_yaml_input_error(const std::string& path, const YAML::Exception& error) {
  std::ostringstream message;
  message << path << ":" << error.mark.line + 1 << ": " << error.msg;
  throw InputError(message.str());
}

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  std::error_code error;
  CARBODY_REQUIRE(std::filesystem::is_regular_file(path, error),
                  path << ": " << what << " not found (or not a regular file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& exception) {
    CARBODY_REQUIRE(
        false, path << ":" << exception.mark.line + 1 << ": YAML syntax error: " << exception.msg);
  } catch (const YAML::Exception& exception) {
    CARBODY_REQUIRE(false, path << ": cannot read the " << what << ": " << exception.what());
  }
  check_tree(root, path);
  return root;
}

std::string YamlReader::where(const YAML::Node& node) const {
  return m_file + ":" + std::to_string(node.Mark().line + 1);
}

void YamlReader::check_keys(const YAML::Node& map, const std::string& what,
                            const std::set<std::string>& allowed) const {
  CARBODY_REQUIRE(map.IsMap(), where(map)
                                   << ": " << what << " must be a mapping {key: value, ...}");
  for (const auto& entry : map) {
    const std::string key = text(entry.first, what + " key");
    if (allowed.count(key)) continue;
    std::string list;
    for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
    CARBODY_REQUIRE(false, where(entry.first) << ": unknown key '" << key << "' in " << what
                                              << " (allowed: " << list << ")");
  }
}

bool YamlReader::has(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return false;
  const YAML::Node value = map[key];
  return value.IsDefined() && !value.IsNull();
}

YAML::Node YamlReader::required(const YAML::Node& map, const std::string& key,
                                const std::string& what) const {
  CARBODY_REQUIRE(map.IsMap(), where(map)
                                   << ": " << what << " must be a mapping {key: value, ...}");
  const YAML::Node value = map[key];
  CARBODY_REQUIRE(value.IsDefined() && !value.IsNull(),
                  where(map) << ": " << what << " is missing key '" << key << "'");
  return value;
}

double YamlReader::number(const YAML::Node& node, const std::string& what) const {
  double value = NAN;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  CARBODY_REQUIRE(ok && std::isfinite(value),
                  where(node) << ": " << what << " must be a number (finite, SI units)"
                              << (node.IsScalar() ? ", got '" + node.Scalar() + "'" : ""));
  return value;
}

double YamlReader::number(const YAML::Node& node, const std::string& what,
                          Quantity quantity) const {
  const double value = number(node, what);
  const auto reason = out_of_range(quantity, value);
  CARBODY_REQUIRE(!reason, where(node) << ": " << what << ": " << *reason);
  return value;
}

double YamlReader::number(const YAML::Node& map, const std::string& key, const std::string& what,
                          double fallback) const {
  return has(map, key) ? number(map[key], what + "." + key) : fallback;
}

double YamlReader::number(const YAML::Node& map, const std::string& key, const std::string& what,
                          double fallback, Quantity quantity) const {
  return has(map, key) ? number(map[key], what + "." + key, quantity) : fallback;
}

double YamlReader::required_number(const YAML::Node& map, const std::string& key,
                                   const std::string& what) const {
  return number(required(map, key, what), what + "." + key);
}

double YamlReader::required_number(const YAML::Node& map, const std::string& key,
                                   const std::string& what, Quantity quantity) const {
  return number(required(map, key, what), what + "." + key, quantity);
}

std::optional<double> YamlReader::optional_number(const YAML::Node& map, const std::string& key,
                                                  const std::string& what) const {
  if (!has(map, key)) return std::nullopt;
  return number(map[key], what + "." + key);
}

double YamlReader::positive(const YAML::Node& map, const std::string& key, const std::string& what,
                            Quantity quantity) const {
  const double value = required_number(map, key, what);
  CARBODY_REQUIRE(value > 0.0, where(map[key]) << ": " << what << "." << key << " must be > 0 "
                                               << range_of(quantity).unit << ", got " << value);
  const auto reason = out_of_range(quantity, value);
  CARBODY_REQUIRE(!reason, where(map[key]) << ": " << what << "." << key << ": " << *reason);
  return value;
}

double YamlReader::nonnegative(const YAML::Node& map, const std::string& key,
                               const std::string& what, double fallback, Quantity quantity) const {
  if (!has(map, key)) return fallback;
  const double value = number(map[key], what + "." + key, quantity);
  CARBODY_REQUIRE(value >= 0.0,
                  where(map[key]) << ": " << what << "." << key << " must be >= 0, got " << value);
  return value;
}

std::vector<double> YamlReader::numbers(const YAML::Node& map, const std::string& key,
                                        const std::string& what) const {
  std::vector<double> values;
  if (!has(map, key)) return values;
  const YAML::Node list = map[key];
  CARBODY_REQUIRE(list.IsSequence(),
                  where(list) << ": " << what << "." << key << " must be a list of numbers");
  for (const auto& item : list) values.push_back(number(item, what + "." + key));
  return values;
}

long YamlReader::integer(const YAML::Node& node, const std::string& what, long min,
                         long max) const {
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  errno = 0;
  char* end = nullptr;
  const long value = text.empty() ? 0 : std::strtol(text.c_str(), &end, 10);
  const bool parsed = !text.empty() && end && *end == '\0' && errno != ERANGE;
  CARBODY_REQUIRE(parsed && value >= min && value <= max,
                  where(node) << ": " << what << " must be an integer in [" << min << ", " << max
                              << "], got '" << (node.IsScalar() ? text : "a list or mapping")
                              << "'");
  return value;
}

long YamlReader::integer(const YAML::Node& map, const std::string& key, const std::string& what,
                         long fallback, long min, long max) const {
  return has(map, key) ? integer(map[key], what + "." + key, min, max) : fallback;
}

long YamlReader::id(const YAML::Node& node, const std::string& what) const {
  return integer(node, what + " (an id)", 1, kMaxId);
}

std::string YamlReader::text(const YAML::Node& node, const std::string& what) const {
  CARBODY_REQUIRE(node.IsScalar(), where(node) << ": " << what << " must be a name or text");
  return node.Scalar();
}

bool YamlReader::flag(const YAML::Node& map, const std::string& key, const std::string& what,
                      bool fallback) const {
  if (!has(map, key)) return fallback;
  const YAML::Node value = map[key];
  bool result = fallback;
  bool ok = value.IsScalar();
  if (ok) {
    try {
      result = value.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  CARBODY_REQUIRE(ok, where(value) << ": " << what << "." << key << " must be true or false");
  return result;
}

void YamlReader::require_list(const YAML::Node& node, const std::string& what, int n) const {
  CARBODY_REQUIRE(node.IsSequence() && static_cast<int>(node.size()) == n,
                  where(node) << ": " << what << " must be a list of " << n << " numbers");
}

}  // namespace carbody
