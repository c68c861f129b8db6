#pragma once
/// Reading YAML input files (model file, coach parameters, dva vehicle file, ride vehicle file)
/// with one set of checks and one message style: every error is an InputError
/// "file:line: <what> ...", where `what` is the key path ("beams entry at f.yaml:12.area").
/// Numbers are finite (.inf, .nan and overflowing literals are rejected where they are read) and,
/// where a Quantity is given, inside its stated range (core/limits.hpp); ids are positive integers
/// that fit the id type; a mapping that repeats a key is an error (yaml-cpp itself keeps the first
/// silently); keys not in the allowed list are an error (a silently ignored typo would change the
/// result).
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <carbody/core/limits.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace carbody {

/// Loads `path` (`what` names the kind of file in messages: "model file"). Throws InputError when
/// the file is missing or unreadable, is not YAML, or has a mapping with a repeated key (line of
/// the second occurrence).
YAML::Node load_yaml_file(const std::string& path, const std::string& what);

/// A yaml-cpp exception that escaped a reader (a conversion its checked accessors did not guard,
/// such as a non-scalar key) as the InputError "path:line: message": whatever a YAML input file
/// holds is bad input (exit 2), never a failure. Each reader of a YAML file catches
/// YAML::Exception around its body and calls this.
[[noreturn]] void throw_yaml_input_error(const std::string& path, const YAML::Exception& error);

/// Typed access to the nodes of one YAML file; every message names file:line.
class YamlReader {
 public:
  explicit YamlReader(std::string file) : m_file(std::move(file)) {}

  const std::string& file() const { return m_file; }
  /// "file:line" of `node` (yaml-cpp lines are 0-based).
  std::string where(const YAML::Node& node) const;

  /// Fails unless `map` is a mapping whose keys are all in `allowed`.
  void check_keys(const YAML::Node& map, const std::string& what,
                  const std::set<std::string>& allowed) const;
  /// True when `map` has `key` with a non-null value.
  static bool has(const YAML::Node& map, const std::string& key);
  /// The value of `key`; fails when it is absent or null.
  YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& what) const;

  /// A finite number.
  double number(const YAML::Node& node, const std::string& what) const;
  /// A finite number inside the range of `quantity`.
  double number(const YAML::Node& node, const std::string& what, Quantity quantity) const;
  /// `map[key]` as a finite number, `fallback` when absent.
  double number(const YAML::Node& map, const std::string& key, const std::string& what,
                double fallback) const;
  /// `map[key]` in the range of `quantity`, `fallback` when absent.
  double number(const YAML::Node& map, const std::string& key, const std::string& what,
                double fallback, Quantity quantity) const;
  double required_number(const YAML::Node& map, const std::string& key,
                         const std::string& what) const;
  double required_number(const YAML::Node& map, const std::string& key, const std::string& what,
                         Quantity quantity) const;
  std::optional<double> optional_number(const YAML::Node& map, const std::string& key,
                                        const std::string& what) const;
  /// A required number > 0 inside the range of `quantity`.
  double positive(const YAML::Node& map, const std::string& key, const std::string& what,
                  Quantity quantity) const;
  /// An optional number >= 0 inside the range of `quantity`, `fallback` when absent.
  double nonnegative(const YAML::Node& map, const std::string& key, const std::string& what,
                     double fallback, Quantity quantity) const;
  /// A list of finite numbers under `key` (empty when absent).
  std::vector<double> numbers(const YAML::Node& map, const std::string& key,
                              const std::string& what) const;
  /// An integer in [min, max] (a count, a mesh version); 1.5, 1e300 and "x" fail.
  long integer(const YAML::Node& node, const std::string& what, long min, long max) const;
  long integer(const YAML::Node& map, const std::string& key, const std::string& what,
               long fallback, long min, long max) const;
  /// An id: an integer in [1, kMaxId].
  long id(const YAML::Node& node, const std::string& what) const;

  /// A list of exactly N finite numbers (each in the range of `quantity`, if given).
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& node, const std::string& what,
                                     std::optional<Quantity> quantity = std::nullopt) const {
    require_list(node, what, N);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i)
      v(i) = quantity ? number(node[i], what, *quantity) : number(node[i], what);
    return v;
  }

  /// A scalar as text.
  std::string text(const YAML::Node& node, const std::string& what) const;
  /// `map[key]` as true/false, `fallback` when absent.
  bool flag(const YAML::Node& map, const std::string& key, const std::string& what,
            bool fallback) const;

 private:
  void require_list(const YAML::Node& node, const std::string& what, int n) const;
  std::string m_file;
};

}  // namespace carbody
