#pragma once
// Writing output files so that a reader never sees half a file: write to a
// temporary file beside the target (unnamed where the file system allows), then
// rename it over the target. An OutputSet groups the outputs of one run so that
// they are checked before any work and replaced together, or not at all, when
// the whole run has succeeded.
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "curvy/core/temp_file.hpp"

namespace curvy {

/// Throws Error(Io) when the folder `path` would be written into does not exist,
/// so long work can fail before it starts rather than at the end.
void check_output_folder(const std::filesystem::path& path);

/// Every check that can be made on an output before writing it: a non-empty
/// file name of at most 255 bytes, an existing, writable folder, and no existing
/// file there that is not a regular file (a device, folder or pipe). `what`
/// names the output in messages (e.g. "-o"). Throws Error.
void check_output_path(const std::filesystem::path& path, const std::string& what);

/// Calls write(stream) on a temporary file next to `path` and renames it to
/// `path` on success. On any exception the temporary is removed and the
/// previous content of `path` (if any) is left untouched. Throws Error(Io).
/// While an OutputSet is active, the rename waits for OutputSet::commit().
/// The temporary is unnamed (O_TMPFILE) until the rename, else it has a short
/// random name (".curvy-PID-RANDOM.tmp", O_EXCL, 0600; see temp_file.hpp), so
/// any valid `path` works. The new file keeps the mode of the file it replaces.
/// A `path` that is a symbolic link to an unrelated regular file: the link is
/// replaced by the new file, and the file it pointed to is left as it was (as
/// `mv` and PrusaSlicer's export do; writing through the link would change a
/// file the user did not name). A link to an input is refused (OutputSet), a
/// link to a device or folder too (check_output_path).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write,
                           bool binary = false);

/// A complete temporary that waits to be renamed over `target`.
struct PendingOutput {
  TempFile tmp;
  std::filesystem::path target;
};

/// Replaces every target by its temporary, or none: each target is checked
/// first, the old files are kept under backup names until every rename has
/// succeeded, and a failed rename puts back the ones already done. The
/// temporaries are consumed either way. Signals wait until it is done.
/// Throws Error(Io).
void commit_outputs(std::vector<PendingOutput>& pending);

/// The inputs and outputs of one run (one CLI command). While it lives it is
/// the active set: write_file_atomically() leaves its temporaries pending, and
/// commit() renames them all into place. Destroyed without commit() (an
/// exception), it removes every pending temporary, so no output is replaced.
/// One set is active at a time (sets nest; the innermost one is active).
class OutputSet {
 public:
  OutputSet();
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// A file the run reads. Throws Error(BadInput) when it is a directory.
  /// Missing files are left to the reader (which names them in its message).
  void add_input(const std::filesystem::path& path, const std::string& what);
  /// A file the run writes: check_output_path(), and refused when it is the same
  /// file (after ./, .., symlinks and hard links) as an input or another output.
  void add_output(const std::filesystem::path& path, const std::string& what);
  /// Whether add_output() was called with exactly this path.
  bool declares(const std::filesystem::path& path) const;
  /// Replaces every target by its pending temporary, or none (commit_outputs).
  /// Throws Error(Io).
  void commit();

  /// Called by write_file_atomically(): `tmp` is complete and waits for commit().
  void defer(TempFile&& tmp, const std::filesystem::path& target);
  /// The active set, or nullptr.
  static OutputSet* active();

 private:
  struct File {
    std::filesystem::path path, key;
    std::string what;
  };
  std::vector<File> inputs_, outputs_;
  std::vector<PendingOutput> pending_;
  OutputSet* previous_ = nullptr;
};

}  // namespace curvy
