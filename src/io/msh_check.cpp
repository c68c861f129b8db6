#include <array>
#include <carbody/core/error.hpp>
#include <carbody/core/limits.hpp>
#include <carbody/io/msh_check.hpp>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace carbody {

namespace {

/// Longest line accepted where libgmsh reads a line into a fixed buffer (section headers,
/// physical names): 256 characters in Gmsh 4.8.
constexpr std::size_t kMaxHeaderLine = 250;
/// Largest count of physical names, entities of one dimension, or tags on one element or entity.
constexpr long kMaxSmallCount = 1'000'000;
/// Largest number of tags on one MSH 2.2 element line (physical, elementary, partitions).
constexpr long kMaxElementTags = 64;

/// Nodes per element type, for the types carbody reads (Gmsh element type numbers).
int nodes_of_type(long type) {
  switch (type) {
    case 15:
      return 1;
    case 1:
      return 2;
    case 2:
      return 3;
    case 3:
      return 4;
    default:
      return 0;
  }
}

int dimension_of_type(long type) { return type == 15 ? 0 : type == 1 ? 1 : 2; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

/// The file in memory, read line by line (ASCII structure) or value by value (binary blocks).
class MshScanner {
 public:
  MshScanner(const std::string& content, const std::string& path)
      : m_content(content), m_path(path) {}

  /// The next line (without its line break); false at the end of the file.
  bool next_line(std::string_view& line) {
    if (m_pos >= m_content.size()) return false;
    const std::size_t end = m_content.find('\n', m_pos);
    const std::size_t stop = end == std::string::npos ? m_content.size() : end;
    line = std::string_view(m_content).substr(m_pos, stop - m_pos);
    m_pos = end == std::string::npos ? m_content.size() : end + 1;
    ++m_line;
    return true;
  }

  /// The next line split into tokens; fails at the end of the file.
  std::vector<std::string_view> tokens(const char* what) {
    std::string_view line;
    if (!next_line(line)) fail(std::string("the file ends where ") + what + " was expected");
    if (line.find('\0') != std::string_view::npos) fail(std::string("binary data in ") + what);
    return split(line);
  }

  /// Skips empty lines, then requires `$End<name>`.
  void expect_end(const std::string& name) {
    std::string_view line;
    while (next_line(line)) {
      const std::string_view text = trim(line);
      if (text.empty()) continue;
      if (text != "$End" + name)
        fail("expected $End" + name + ", found '" + std::string(text.substr(0, 40)) + "'");
      return;
    }
    fail("the file ends inside $" + name + " (no $End" + name + ")");
  }

  template <typename T>
  T binary(const char* what) {
    if (m_content.size() - m_pos < sizeof(T))
      fail(std::string("the file ends inside the binary ") + what);
    T value;
    std::memcpy(&value, m_content.data() + m_pos, sizeof(T));
    m_pos += sizeof(T);
    return value;
  }

  /// Fails unless `count` values of `size` bytes can still follow (before reading a block).
  void require_bytes(unsigned long long count, std::size_t size, const char* what) {
    if (count > (m_content.size() - m_pos) / size)
      fail(std::string("the binary ") + what + " is longer than the rest of the file");
  }

  [[noreturn]] void fail(const std::string& message) const {
    std::ostringstream out;
    out << m_path << ":" << m_line << ": " << message << " (Gmsh .msh check)";
    throw InputError(out.str());
  }
  /// As fail(), at the current byte of a binary block.
  [[noreturn]] void fail_binary(const std::string& message) const {
    std::ostringstream out;
    out << m_path << ": byte " << m_pos << " (binary block after line " << m_line
        << "): " << message << " (Gmsh .msh check)";
    throw InputError(out.str());
  }

 private:
  const std::string& m_content;
  std::string m_path;
  std::size_t m_pos = 0;
  long m_line = 0;
};

bool parse_integer(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size() && !token.empty();
}

bool parse_real(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size() && !token.empty();
}

class MshChecker {
 public:
  MshChecker(const std::string& content, const std::string& path) : m_scan(content, path) {}

  void run() {
    read_format();
    std::set<std::string> seen;
    std::string_view line;
    while (m_scan.next_line(line)) {
      const std::string_view text = trim(line);
      if (text.empty()) continue;
      if (text.front() != '$')
        m_scan.fail("text outside a section: '" + std::string(text.substr(0, 40)) + "'");
      const std::string name(text.substr(1, 40));
      if (!seen.insert(name).second) m_scan.fail("section $" + name + " appears twice");
      if (name == "PhysicalNames") {
        physical_names();
      } else if (name == "Entities" && m_version4) {
        entities();
      } else if (name == "Nodes") {
        if (m_version4 && !seen.count("Entities"))
          m_scan.fail("$Nodes before $Entities (an MSH 4.1 file declares its entities first)");
        m_version4 ? nodes4() : nodes2();
      } else if (name == "Elements") {
        if (!seen.count("Nodes")) m_scan.fail("$Elements before $Nodes");
        m_version4 ? elements4() : elements2();
      } else {
        m_scan.fail("section $" + name +
                    " is not read by carbody (it reads $MeshFormat, $PhysicalNames, " +
                    (m_version4 ? "$Entities, " : "") + "$Nodes and $Elements)");
      }
      m_scan.expect_end(name);
    }
  }

 private:
  // --- values ----------------------------------------------------------------------------------
  long long integer(std::string_view token, const char* what, long long min, long long max) {
    long long value = 0;
    if (!parse_integer(token, value))
      m_scan.fail(std::string(what) + " '" + std::string(token.substr(0, 40)) +
                  "' is not an integer");
    if (value < min || value > max) {
      std::ostringstream out;
      out << what << " " << value << " is outside [" << min << ", " << max << "]";
      m_scan.fail(out.str());
    }
    return value;
  }
  long long binary_integer(long long value, const char* what, long long min, long long max) {
    if (value < min || value > max) {
      std::ostringstream out;
      out << what << " " << value << " is outside [" << min << ", " << max << "]";
      m_scan.fail_binary(out.str());
    }
    return value;
  }
  /// Unsigned size_t of a binary 4.1 block, as a count or tag in [min, max].
  long long binary_size(const char* what, long long min, long long max) {
    const unsigned long long value = m_scan.binary<unsigned long long>(what);
    if (value > static_cast<unsigned long long>(max) || static_cast<long long>(value) < min) {
      std::ostringstream out;
      out << what << " " << value << " is outside [" << min << ", " << max << "]";
      m_scan.fail_binary(out.str());
    }
    return static_cast<long long>(value);
  }
  long long binary_int(const char* what, long long min, long long max) {
    return binary_integer(m_scan.binary<int>(what), what, min, max);
  }

  double coordinate(std::string_view token) {
    double value = 0.0;
    if (!parse_real(token, value))
      m_scan.fail("coordinate '" + std::string(token.substr(0, 40)) + "' is not a number");
    if (const auto reason = out_of_range(Quantity::Coordinate, value)) m_scan.fail(*reason);
    return value;
  }
  /// A value of an entity's bounding box: any number (Gmsh writes ±1.8e308 for an empty box).
  void box_value(std::string_view token) {
    double value = 0.0;
    if (!parse_real(token, value) || std::isnan(value))
      m_scan.fail("entity bounding box value '" + std::string(token.substr(0, 40)) +
                  "' is not a number");
  }
  double binary_coordinate() {
    const double value = m_scan.binary<double>("coordinate");
    if (const auto reason = out_of_range(Quantity::Coordinate, value)) m_scan.fail_binary(*reason);
    return value;
  }

  void require_tokens(const std::vector<std::string_view>& tokens, std::size_t n,
                      const std::string& what) {
    if (tokens.size() != n) {
      std::ostringstream out;
      out << what << " has " << tokens.size() << " values, expected " << n;
      m_scan.fail(out.str());
    }
  }

  void add_node(long long id, bool binary) {
    if (!m_nodes.insert(id).second) {
      const std::string message = "node " + std::to_string(id) + " is defined twice";
      binary ? m_scan.fail_binary(message) : m_scan.fail(message);
    }
  }
  void add_element(long long id, bool binary) {
    if (!m_elements.insert(id).second) {
      const std::string message = "element " + std::to_string(id) + " is defined twice";
      binary ? m_scan.fail_binary(message) : m_scan.fail(message);
    }
  }
  void element_node(long long node, long long element, bool binary) {
    if (m_nodes.count(node)) return;
    const std::string message = "element " + std::to_string(element) + " uses node " +
                                std::to_string(node) + ", which $Nodes does not define";
    binary ? m_scan.fail_binary(message) : m_scan.fail(message);
  }
  int element_type(long long type, bool binary) {
    const int n = nodes_of_type(type);
    if (n == 0) {
      const std::string message =
          "element type " + std::to_string(type) +
          " is not supported; carbody reads 15 (point), 1 (2-node line), 2 (3-node triangle) "
          "and 3 (4-node quad): mesh with Mesh.ElementOrder = 1, no volumes";
      binary ? m_scan.fail_binary(message) : m_scan.fail(message);
    }
    return n;
  }

  // --- sections --------------------------------------------------------------------------------
  void read_format() {
    std::string_view line;
    while (m_scan.next_line(line) && trim(line).empty()) {
    }
    if (trim(line) != "$MeshFormat")
      m_scan.fail("not a Gmsh .msh file: the first line must be $MeshFormat");
    const auto tokens = m_scan.tokens("the $MeshFormat line 'version file-type data-size'");
    require_tokens(tokens, 3, "the $MeshFormat line");
    if (tokens[0] != "2.2" && tokens[0] != "4.1")
      m_scan.fail("MSH version " + std::string(tokens[0].substr(0, 20)) +
                  " is not read by carbody (2.2 or 4.1; save with Mesh.MshFileVersion = 4.1)");
    m_version4 = tokens[0] == "4.1";
    m_binary = integer(tokens[1], "file type", 0, 1) == 1;
    integer(tokens[2], "data size", 8, 8);
    if (m_binary && m_scan.binary<int>("endianness mark") != 1)
      m_scan.fail_binary("big-endian binary .msh files are not supported");
    m_scan.expect_end("MeshFormat");
  }

  void physical_names() {
    const auto count = m_scan.tokens("the number of physical names");
    require_tokens(count, 1, "the $PhysicalNames count line");
    const long long n = integer(count[0], "number of physical names", 0, kMaxSmallCount);
    for (long long i = 0; i < n; ++i) {
      std::string_view line;
      if (!m_scan.next_line(line)) m_scan.fail("the file ends inside $PhysicalNames");
      if (line.size() > kMaxHeaderLine)
        m_scan.fail("physical name line longer than " + std::to_string(kMaxHeaderLine) +
                    " characters");
      const std::size_t open = line.find('"');
      const std::size_t close = open == std::string_view::npos ? open : line.find('"', open + 1);
      if (close == std::string_view::npos)
        m_scan.fail("a physical name line is 'dim tag \"name\"' (the name in double quotes)");
      const auto numbers = split(line.substr(0, open));
      require_tokens(numbers, 2, "the physical name line before the name");
      integer(numbers[0], "physical group dimension", 0, 3);
      integer(numbers[1], "physical tag", 1, kMaxId);
      if (!trim(line.substr(close + 1)).empty()) m_scan.fail("text after the quoted physical name");
    }
  }

  void entities() {
    long long counts[4];
    if (m_binary) {
      for (long long& c : counts) c = binary_size("number of entities", 0, kMaxSmallCount);
    } else {
      const auto tokens = m_scan.tokens("the $Entities counts");
      require_tokens(tokens, 4, "the $Entities count line");
      for (int d = 0; d < 4; ++d)
        counts[d] = integer(tokens[d], "number of entities", 0, kMaxSmallCount);
    }
    for (int dim = 0; dim < 4; ++dim) {
      for (long long i = 0; i < counts[dim]; ++i) m_binary ? entity_binary(dim) : entity_ascii(dim);
    }
  }

  void entity_ascii(int dim) {
    const auto t = m_scan.tokens("an entity line");
    const std::size_t n_coordinates = dim == 0 ? 3 : 6;
    if (t.size() < 2 + n_coordinates) m_scan.fail("entity line too short");
    const long long tag = integer(t[0], "entity tag", 1, kMaxId);
    for (std::size_t k = 1; k <= n_coordinates; ++k) box_value(t[k]);
    std::size_t k = 1 + n_coordinates;
    const long long n_physical = integer(t[k++], "number of physical tags", 0, kMaxSmallCount);
    if (t.size() < k + n_physical + (dim > 0 ? 1 : 0))
      m_scan.fail("entity line has fewer physical tags than its count says");
    for (long long p = 0; p < n_physical; ++p) integer(t[k++], "physical tag", -kMaxId, kMaxId);
    if (dim > 0) {
      const long long n_bounding =
          integer(t[k++], "number of bounding entities", 0, kMaxSmallCount);
      require_tokens(t, k + n_bounding, "the entity line");
      for (long long b = 0; b < n_bounding; ++b) {
        const long long bound = integer(t[k++], "bounding entity tag", -kMaxId, kMaxId);
        if (!m_entities[dim - 1].count(bound < 0 ? -bound : bound))
          m_scan.fail("bounding entity " + std::to_string(bound) + " of dimension " +
                      std::to_string(dim - 1) + " is not declared");
      }
    } else {
      require_tokens(t, k, "the point entity line");
    }
    if (!m_entities[dim].insert(tag).second)
      m_scan.fail("entity " + std::to_string(tag) + " of dimension " + std::to_string(dim) +
                  " is declared twice");
  }

  void entity_binary(int dim) {
    const long long tag = binary_int("entity tag", 1, kMaxId);
    for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) {
      if (std::isnan(m_scan.binary<double>("entity bounding box")))
        m_scan.fail_binary("entity bounding box is not a number");
    }
    const long long n_physical = binary_size("number of physical tags", 0, kMaxSmallCount);
    m_scan.require_bytes(n_physical, sizeof(int), "physical tags");
    for (long long p = 0; p < n_physical; ++p) binary_int("physical tag", -kMaxId, kMaxId);
    if (dim > 0) {
      const long long n_bounding = binary_size("number of bounding entities", 0, kMaxSmallCount);
      m_scan.require_bytes(n_bounding, sizeof(int), "bounding entities");
      for (long long b = 0; b < n_bounding; ++b) {
        const long long bound = binary_int("bounding entity tag", -kMaxId, kMaxId);
        if (!m_entities[dim - 1].count(bound < 0 ? -bound : bound))
          m_scan.fail_binary("bounding entity " + std::to_string(bound) + " is not declared");
      }
    }
    if (!m_entities[dim].insert(tag).second)
      m_scan.fail_binary("entity " + std::to_string(tag) + " is declared twice");
  }

  /// The four size_t of a 4.1 $Nodes or $Elements header: blocks, total, min tag, max tag.
  std::array<long long, 4> header4(const char* what) {
    std::array<long long, 4> h{};
    if (m_binary) {
      h[0] = binary_size("number of blocks", 0, kMaxSmallCount);
      h[1] = binary_size(what, 0, kMaxId);
      h[2] = binary_size("minimum tag", 0, kMaxId);
      h[3] = binary_size("maximum tag", 0, kMaxId);
    } else {
      const auto t = m_scan.tokens("the section header");
      require_tokens(t, 4, std::string("the ") + what + " header 'blocks total min-tag max-tag'");
      h[0] = integer(t[0], "number of blocks", 0, kMaxSmallCount);
      h[1] = integer(t[1], what, 0, kMaxId);
      h[2] = integer(t[2], "minimum tag", 0, kMaxId);
      h[3] = integer(t[3], "maximum tag", 0, kMaxId);
    }
    return h;
  }

  /// The entity of a 4.1 block: dimension, tag, and the third header value in [min3, max3].
  std::array<long long, 4> block_header4(const char* third, long long min3, long long max3,
                                         long long remaining) {
    std::array<long long, 4> b{};
    if (m_binary) {
      b[0] = binary_int("entity dimension", 0, 3);
      b[1] = binary_int("entity tag", 1, kMaxId);
      b[2] = binary_int(third, min3, max3);
      b[3] = binary_size("block size", 0, remaining);
    } else {
      const auto t = m_scan.tokens("a block header");
      require_tokens(t, 4, "the block header 'dim entity-tag " + std::string(third) + " count'");
      b[0] = integer(t[0], "entity dimension", 0, 3);
      b[1] = integer(t[1], "entity tag", 1, kMaxId);
      b[2] = integer(t[2], third, min3, max3);
      b[3] = integer(t[3], "block size (more than the header's total)", 0, remaining);
    }
    if (!m_entities[b[0]].count(b[1])) {
      const std::string message = "block on entity " + std::to_string(b[1]) + " of dimension " +
                                  std::to_string(b[0]) + ", which $Entities does not declare";
      m_binary ? m_scan.fail_binary(message) : m_scan.fail(message);
    }
    return b;
  }

  void check_totals(const std::array<long long, 4>& header, long long total, long long min_tag,
                    long long max_tag, const char* what) {
    std::ostringstream out;
    if (total != header[1]) {
      out << "the " << what << " blocks hold " << total << " entries, the header says "
          << header[1];
    } else if (total > 0 && (min_tag != header[2] || max_tag != header[3])) {
      out << "the " << what << " tags run from " << min_tag << " to " << max_tag
          << ", the header says " << header[2] << " to " << header[3];
    }
    if (!out.str().empty()) m_binary ? m_scan.fail_binary(out.str()) : m_scan.fail(out.str());
  }

  void nodes4() {
    const auto header = header4("number of nodes");
    long long total = 0, min_tag = kMaxId, max_tag = 0;
    for (long long block = 0; block < header[0]; ++block) {
      const auto b = block_header4("parametric flag", 0, 1, header[1] - total);
      const long long n = b[3];
      const std::size_t n_coordinates = 3 + (b[2] == 1 ? b[0] : 0);
      if (m_binary) m_scan.require_bytes(n, sizeof(std::size_t), "node tags");
      std::vector<long long> tags;
      for (long long i = 0; i < n; ++i) {
        long long tag;
        if (m_binary) {
          tag = binary_size("node tag", 1, kMaxId);
        } else {
          const auto t = m_scan.tokens("a node tag");
          require_tokens(t, 1, "a node tag line");
          tag = integer(t[0], "node tag", 1, kMaxId);
        }
        add_node(tag, m_binary);
        min_tag = std::min(min_tag, tag);
        max_tag = std::max(max_tag, tag);
      }
      if (m_binary) m_scan.require_bytes(n * n_coordinates, sizeof(double), "node coordinates");
      for (long long i = 0; i < n; ++i) {
        if (m_binary) {
          for (std::size_t k = 0; k < n_coordinates; ++k) {
            const double value = m_scan.binary<double>("coordinate");
            if (k < 3) {
              if (const auto reason = out_of_range(Quantity::Coordinate, value))
                m_scan.fail_binary(*reason);
            } else if (!std::isfinite(value)) {
              m_scan.fail_binary("parametric coordinate is not finite");
            }
          }
        } else {
          const auto t = m_scan.tokens("node coordinates");
          require_tokens(t, n_coordinates, "a node coordinate line");
          for (std::size_t k = 0; k < n_coordinates; ++k) coordinate(t[k]);
        }
      }
      total += n;
    }
    check_totals(header, total, min_tag, max_tag, "$Nodes");
  }

  void elements4() {
    const auto header = header4("number of elements");
    long long total = 0, min_tag = kMaxId, max_tag = 0;
    for (long long block = 0; block < header[0]; ++block) {
      const auto b = block_header4("element type", 1, 1000, header[1] - total);
      const int n_nodes = element_type(b[2], m_binary);
      if (dimension_of_type(b[2]) != b[0]) {
        const std::string message = "element type " + std::to_string(b[2]) +
                                    " in a block of an entity of dimension " + std::to_string(b[0]);
        m_binary ? m_scan.fail_binary(message) : m_scan.fail(message);
      }
      if (m_binary) m_scan.require_bytes(b[3] * (1 + n_nodes), sizeof(std::size_t), "elements");
      for (long long i = 0; i < b[3]; ++i) {
        long long tag;
        if (m_binary) {
          tag = binary_size("element tag", 1, kMaxId);
          add_element(tag, true);
          for (int k = 0; k < n_nodes; ++k)
            element_node(binary_size("element node", 1, kMaxId), tag, true);
        } else {
          const auto t = m_scan.tokens("an element line");
          require_tokens(t, 1 + n_nodes,
                         "an element line of type " + std::to_string(b[2]) + " (tag and " +
                             std::to_string(n_nodes) + " nodes)");
          tag = integer(t[0], "element tag", 1, kMaxId);
          add_element(tag, false);
          for (int k = 0; k < n_nodes; ++k)
            element_node(integer(t[1 + k], "element node", 1, kMaxId), tag, false);
        }
        min_tag = std::min(min_tag, tag);
        max_tag = std::max(max_tag, tag);
      }
      total += b[3];
    }
    check_totals(header, total, min_tag, max_tag, "$Elements");
  }

  long long count2(const char* what) {
    const auto t = m_scan.tokens(what);
    require_tokens(t, 1, std::string("the line of ") + what);
    return integer(t[0], what, 0, kMaxId);
  }

  void nodes2() {
    const long long n = count2("number of nodes");
    if (m_binary) m_scan.require_bytes(n, sizeof(int) + 3 * sizeof(double), "nodes");
    for (long long i = 0; i < n; ++i) {
      if (m_binary) {
        add_node(binary_int("node id", 1, kMaxId), true);
        for (int k = 0; k < 3; ++k) binary_coordinate();
      } else {
        const auto t = m_scan.tokens("a node line");
        require_tokens(t, 4, "a node line 'id x y z'");
        add_node(integer(t[0], "node id", 1, kMaxId), false);
        for (int k = 1; k < 4; ++k) coordinate(t[k]);
      }
    }
  }

  /// The tags of a 2.2 element: physical, elementary, then a partition count and the partitions.
  void tags2(const std::vector<long long>& tags, bool binary) {
    std::string problem;
    for (std::size_t k = 0; k < tags.size() && k < 2; ++k) {
      if (tags[k] < 0 || tags[k] > kMaxId) problem = "a physical or elementary tag must be >= 0";
    }
    if (tags.size() >= 3 && tags[2] != static_cast<long long>(tags.size()) - 3)
      problem = "the partition count (third tag) does not match the number of tags";
    for (std::size_t k = 3; k < tags.size(); ++k) {
      if (tags[k] == 0 || tags[k] < -kMaxId || tags[k] > kMaxId)
        problem = "a partition tag must be a non-zero integer";
    }
    if (!problem.empty()) binary ? m_scan.fail_binary(problem) : m_scan.fail(problem);
  }

  void elements2() {
    const long long n = count2("number of elements");
    if (!m_binary) {
      for (long long i = 0; i < n; ++i) {
        const auto t = m_scan.tokens("an element line");
        if (t.size() < 3) m_scan.fail("an element line is 'id type n-tags tags... nodes...'");
        const long long id = integer(t[0], "element id", 1, kMaxId);
        const int n_nodes = element_type(integer(t[1], "element type", 1, 1000), false);
        const long long n_tags = integer(t[2], "number of tags", 0, kMaxElementTags);
        require_tokens(t, 3 + n_tags + n_nodes,
                       "element " + std::to_string(id) + " (" + std::to_string(n_tags) +
                           " tags and " + std::to_string(n_nodes) + " nodes)");
        std::vector<long long> tags;
        for (long long k = 0; k < n_tags; ++k)
          tags.push_back(integer(t[3 + k], "element tag", -kMaxId, kMaxId));
        tags2(tags, false);
        add_element(id, false);
        for (int k = 0; k < n_nodes; ++k)
          element_node(integer(t[3 + n_tags + k], "element node", 1, kMaxId), id, false);
      }
      return;
    }
    long long read = 0;
    while (read < n) {
      const int n_nodes = element_type(binary_int("element type", 1, 1000), true);
      const long long count = binary_int("elements in block", 1, n - read);
      const long long n_tags = binary_int("number of tags", 0, kMaxElementTags);
      m_scan.require_bytes(count * (1 + n_tags + n_nodes), sizeof(int), "elements");
      for (long long e = 0; e < count; ++e) {
        const long long id = binary_int("element id", 1, kMaxId);
        std::vector<long long> tags;
        for (long long k = 0; k < n_tags; ++k) tags.push_back(m_scan.binary<int>("element tag"));
        tags2(tags, true);
        add_element(id, true);
        for (int k = 0; k < n_nodes; ++k)
          element_node(binary_int("element node", 1, kMaxId), id, true);
      }
      read += count;
    }
  }

  MshScanner m_scan;
  bool m_version4 = false;
  bool m_binary = false;
  std::set<long long> m_entities[4];
  std::unordered_set<long long> m_nodes;
  std::unordered_set<long long> m_elements;
};

}  // namespace

void check_msh_content(const std::string& content, const std::string& path) {
  MshChecker(content, path).run();
}

void check_msh_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  CARBODY_REQUIRE(in, path << ": cannot open the mesh file");
  std::ostringstream content;
  content << in.rdbuf();
  CARBODY_REQUIRE(in || in.eof(), path << ": error while reading the mesh file");
  check_msh_content(content.str(), path);
}

}  // namespace carbody
