#include <algorithm>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/output_registry.hpp>
#include <filesystem>
#include <sstream>

namespace carbody {

std::string OutputDirectory::path(const std::string& file) const {
  return (std::filesystem::path(m_directory) / file).string();
}

void OutputDirectory::write(const std::string& file,
                            const std::function<void(std::ostream&)>& write) {
  const std::string target = path(file);
  write_file_atomically(target, write);
  m_written.push_back(target);
}

std::vector<std::string> parse_format_list(const std::string& list,
                                           const std::vector<std::string>& known,
                                           const std::string& option) {
  std::string names;
  for (const std::string& name : known) names += (names.empty() ? "" : ", ") + name;
  std::vector<std::string> formats;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    CARBODY_REQUIRE(std::find(known.begin(), known.end(), item) != known.end(),
                    option << ": unknown format '" << item << "' in '" << list
                           << "' (use a comma list of " << names << ")");
    if (std::find(formats.begin(), formats.end(), item) == formats.end()) formats.push_back(item);
  }
  CARBODY_REQUIRE(!formats.empty(), option << ": empty list (use a comma list of " << names << ")");
  return formats;
}

}  // namespace carbody
