#include <unistd.h>

#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace carbody {

namespace {

/// A temporary output file that removes itself unless it was renamed to its final name.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : m_path(std::move(path)) {}
  ~TemporaryFile() {
    if (m_committed) return;
    std::error_code ignored;
    std::filesystem::remove(m_path, ignored);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::string& path() const { return m_path; }
  /// Renames the temporary to `target`; true on success.
  bool commit(const std::string& target, std::error_code& error) {
    std::filesystem::rename(m_path, target, error);
    m_committed = !error;
    return m_committed;
  }

 private:
  std::string m_path;
  bool m_committed = false;
};

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  TemporaryFile temporary(path + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(temporary.path(), std::ios::binary | std::ios::trunc);
    CARBODY_REQUIRE(out, "cannot open '" << temporary.path()
                                         << "' for writing: " << std::strerror(errno)
                                         << " (is the output directory writable?)");
    write(out);
    out.flush();
    CARBODY_REQUIRE(out, "error while writing '" << temporary.path() << "' (disk full?)");
    out.close();
    CARBODY_REQUIRE(!out.fail(), "error while closing '" << temporary.path() << "' (disk full?)");
  }
  std::error_code error;
  CARBODY_REQUIRE(temporary.commit(path, error), "cannot rename '" << temporary.path() << "' to '"
                                                                   << path
                                                                   << "': " << error.message());
}

void write_path_atomically(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write,
                           const std::string& temporary_extension) {
  TemporaryFile temporary(path + ".tmp." + std::to_string(::getpid()) + temporary_extension);
  write(temporary.path());
  std::error_code error;
  CARBODY_REQUIRE(temporary.commit(path, error), "cannot rename '" << temporary.path() << "' to '"
                                                                   << path
                                                                   << "': " << error.message());
}

void check_output_directory(const std::string& directory) {
  namespace fs = std::filesystem;
  CARBODY_REQUIRE(!directory.empty(), "--out '': the output directory name is empty");
  CARBODY_REQUIRE(directory.size() < PATH_MAX, "--out '" << directory.substr(0, 80)
                                                         << "...': the path is longer than "
                                                         << PATH_MAX - 1 << " characters");
  for (const auto& part : fs::path(directory)) {
    CARBODY_REQUIRE(part.string().size() <= NAME_MAX,
                    "--out '" << directory << "': a path component is longer than " << NAME_MAX
                              << " characters");
  }
  // The directory itself or, when it does not exist yet, its nearest existing parent.
  fs::path existing = directory;
  std::error_code error;
  while (!fs::exists(existing, error) && existing.has_relative_path() &&
         existing.has_parent_path() && existing.parent_path() != existing)
    existing = existing.parent_path();
  if (!fs::exists(existing, error)) existing = ".";
  const bool is_target = existing == fs::path(directory);
  CARBODY_REQUIRE(fs::is_directory(existing, error),
                  "--out '" << directory
                            << "': " << (is_target ? "" : "'" + existing.string() + "' ")
                            << "names an existing file, not a directory");
  CARBODY_REQUIRE(::access(existing.c_str(), W_OK | X_OK) == 0,
                  "--out '" << directory << "': "
                            << (is_target ? "the output directory" : "'" + existing.string() + "'")
                            << " is not writable: " << std::strerror(errno));
}

void prepare_output_directory(const std::string& directory) {
  check_output_directory(directory);
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  CARBODY_REQUIRE(!error, "--out '" << directory << "': cannot create the output directory: "
                                    << error.message());
}

}  // namespace carbody
