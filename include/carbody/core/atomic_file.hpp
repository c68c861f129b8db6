#pragma once
/// Outputs are never half-written: content goes to `path.tmp.<pid>` and is renamed over `path`
/// only once it is complete; the temporary is removed on every other way out (an exception from
/// the writer, a failed write, a failed rename).
///
/// Environment failures (an output directory that cannot be created or written, a path too long,
/// a full disk, `--out` naming a file) are the user's to fix, like bad input: they throw InputError
/// naming the path (exit code 2), the same in every subcommand.
#include <functional>
#include <ostream>
#include <string>

namespace carbody {

/// Calls `write(stream)` on a temporary file next to `path`, then renames it to `path`.
/// Throws InputError naming the path if the file cannot be written; whatever `write` throws is
/// passed on. In every failure `path` keeps its earlier content (or stays absent) and no temporary
/// is left behind.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

/// The same for a library that writes by file name (VTK, Gmsh): `write(temporary)` must write
/// the whole file at `temporary` (`path.tmp.<pid>` + `temporary_extension`, for libraries that
/// pick the format from the extension) and throw when it cannot; the file is then renamed to
/// `path`. The same guarantees; a failed rename is an InputError naming both paths.
void write_path_atomically(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write,
                           const std::string& temporary_extension = "");

/// Checks an output directory without touching the file system, so that a run stops before any
/// work when its output could not be written. Throws InputError naming `directory` when it is empty
/// (`--out ""`), longer than the system allows, names an existing file, or is not writable (its
/// nearest existing parent, when it does not exist yet).
void check_output_directory(const std::string& directory);

/// check_output_directory(), then creates the directory (with its parents) if needed; called
/// right before the first file is written. Throws InputError naming `directory` on failure.
void prepare_output_directory(const std::string& directory);

}  // namespace carbody
