#pragma once
/// File-system queries that never throw. std::filesystem::exists(path) without an error_code
/// throws filesystem_error for a name the system rejects (longer than PATH_MAX, a component longer
/// than NAME_MAX, a component that is not a directory, no permission); a reader asking whether a
/// user's file is there must answer "no" instead, so that its InputError names the file.
#include <string>

namespace carbody {

/// True when `path` names an existing file or directory; false also for a name the system rejects.
bool path_exists(const std::string& path) noexcept;

/// True when `path` names an existing regular file (not a directory, device or FIFO).
bool regular_file_exists(const std::string& path) noexcept;

}  // namespace carbody
