#pragma once
/// JSON outputs (summary.json, dva and study summaries): serialised completely before the file is
/// opened, then written atomically (core/atomic_file.hpp). Strings that are not valid UTF-8 (a card
/// name or comment of a Latin-1 deck echoed in the notes) have each invalid byte replaced by
/// U+FFFD, so serialising never throws halfway.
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

}  // namespace carbody
