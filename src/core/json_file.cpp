#include <carbody/core/error.hpp>
#include <carbody/core/file_system.hpp>
#include <carbody/core/json_file.hpp>
#include <fstream>
#include <sstream>

namespace carbody {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  CARBODY_REQUIRE(regular_file_exists(path),
                  path << ": " << what << " not found (or not a regular file)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  CARBODY_REQUIRE(in.good() || in.eof(), path << ": cannot read the " << what);
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& error) {
    CARBODY_REQUIRE(false, path << ": the " << what << " is not valid JSON: " << error.what());
  }
  return {};
}

}  // namespace carbody
