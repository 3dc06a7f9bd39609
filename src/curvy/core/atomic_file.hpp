#pragma once
// Writing output files so that a reader never sees half a file: write to a
// temporary file beside the target, flush, then rename over it. An OutputSet
// groups the outputs of one run so that they are checked before any work and
// renamed into place only when the whole run has succeeded.
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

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
/// The temporary has a short name (".curvy-PID-N.tmp"), so any valid `path`
/// works, and is removed by the handlers of install_signal_cleanup().
/// A `path` that is a symbolic link to an unrelated regular file: the link is
/// replaced by the new file, and the file it pointed to is left as it was (as
/// `mv` and PrusaSlicer's export do; writing through the link would change a
/// file the user did not name). A link to an input is refused (OutputSet), a
/// link to a device or folder too (check_output_path).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write,
                           bool binary = false);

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
  /// Renames every pending temporary to its target. Throws Error(Io).
  void commit();

  /// Called by write_file_atomically(): `tmp` is complete and waits for commit().
  void defer(const std::filesystem::path& tmp, const std::filesystem::path& target, int slot);
  /// The active set, or nullptr.
  static OutputSet* active();

 private:
  struct File {
    std::filesystem::path path, key;
    std::string what;
  };
  struct Pending {
    std::filesystem::path tmp, target;
    int slot;
  };
  std::vector<File> inputs_, outputs_;
  std::vector<Pending> pending_;
  OutputSet* previous_ = nullptr;
};

/// Removes every temporary file that write_file_atomically() has open or pending.
/// Async-signal-safe (only unlink()), for signal handlers.
void remove_temporaries_signal_safe() noexcept;

/// SIGINT, SIGTERM and SIGHUP remove the temporaries, then end the process by
/// the same signal (signals that are ignored, e.g. under nohup, stay ignored).
void install_signal_cleanup();

}  // namespace curvy
