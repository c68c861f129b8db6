#include <carbody/core/file_system.hpp>
#include <filesystem>

namespace carbody {

bool path_exists(const std::string& path) noexcept {
  std::error_code error;
  return std::filesystem::exists(path, error);
}

bool regular_file_exists(const std::string& path) noexcept {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

}  // namespace carbody
