#pragma once
// Writing output files so that a reader never sees half a file: write to a
// temporary file beside the target, flush, then rename over it.
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>

namespace curvy {

/// Throws Error(Io) when the folder `path` would be written into does not exist,
/// so long work can fail before it starts rather than at the end.
void check_output_folder(const std::filesystem::path& path);

/// Calls write(stream) on a temporary file next to `path` and renames it to
/// `path` on success. On any exception the temporary is removed and the
/// previous content of `path` (if any) is left untouched. Throws Error(Io).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write,
                           bool binary = false);

}  // namespace curvy
