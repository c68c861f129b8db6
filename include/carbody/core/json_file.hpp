#pragma once
/// JSON outputs (summary.json, dva and study summaries): serialised completely before the file is
/// opened, then written atomically (core/atomic_file.hpp). Strings that are not valid UTF-8 (a card
/// name or comment of a Latin-1 deck echoed in the notes) have each invalid byte replaced by
/// U+FFFD, so serialising never throws halfway. JSON inputs (a reduced body, an earlier run's
/// summary.json) are read by read_json_file only.
#include <carbody/core/atomic_file.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace carbody {

/// `document` as text, indented by `indent`, invalid UTF-8 replaced by U+FFFD.
inline std::string json_text(const nlohmann::json& document, int indent = 2) {
  return document.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

/// Writes `document` and a final newline to `path` atomically.
inline void write_json_file(const std::string& path, const nlohmann::json& document) {
  const std::string text = json_text(document);
  write_file_atomically(path, [&](std::ostream& out) { out << text << "\n"; });
}

/// The JSON document in the regular file `path` (`what` names it in messages: "reduced body").
/// InputError naming the path when it is missing or not a regular file (a directory, a device:
/// read through a stream, a directory made the JSON parser throw std::ios_base::failure, found by
/// the fuzzer), unreadable, or not valid JSON.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace carbody
