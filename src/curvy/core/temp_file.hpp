#pragma once
// Temporary and scratch files that nobody else can hijack or find half-written:
// created with O_EXCL (or unnamed, O_TMPFILE), mode 0600, never on fd 0-2, and
// named only while they must be, so that a signal (or, for unnamed ones, even
// SIGKILL) leaves nothing behind. Named ones are ".curvy-PID-RANDOM.tmp", so a
// later run can remove those of processes that no longer exist.
#include <csignal>
#include <filesystem>
#include <functional>
#include <istream>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace curvy {

/// A stream buffer on a file descriptor it does not own. A failed read or write
/// (disk full, EFBIG, EPIPE) sets the stream's badbit; error() keeps its errno.
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd);
  ~FdStreamBuf() override;
  FdStreamBuf(const FdStreamBuf&) = delete;
  FdStreamBuf& operator=(const FdStreamBuf&) = delete;
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override;
  int sync() override;
  int_type underflow() override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  bool flush_out();
  int fd_;
  int error_ = 0;
  std::vector<char> out_, in_;
};

/// An output stream on a descriptor it does not own (see FdStreamBuf).
class FdOStream : public std::ostream {
 public:
  explicit FdOStream(int fd) : std::ostream(nullptr), buf_(fd) { rdbuf(&buf_); }
  int error() const { return buf_.error(); }

 private:
  FdStreamBuf buf_;
};

/// An input stream on a descriptor it does not own.
class FdIStream : public std::istream {
 public:
  explicit FdIStream(int fd) : std::istream(nullptr), buf_(fd) { rdbuf(&buf_); }

 private:
  FdStreamBuf buf_;
};

/// A temporary file being written in a folder: unnamed (O_TMPFILE) where the file
/// system allows, else named ".curvy-PID-RANDOM.tmp" (O_EXCL, 0600).
struct TempFile {
  int fd = -1;
  std::filesystem::path dir;
  std::filesystem::path name;  ///< empty while unnamed
  int slot = -1;               ///< in the signal handlers' list, or -1
};

/// Creates a temporary in `dir`, first removing the stale temporaries of dead
/// processes there (once per folder and process). Throws Error(Io).
TempFile create_temporary(const std::filesystem::path& dir);
/// Gives an unnamed temporary a fresh ".curvy-PID-RANDOM.tmp" name in its folder
/// (linkat), so it can be renamed over a target. Throws Error(Io).
void name_temporary(TempFile& t);
/// Closes the descriptor (if open) and removes the name (if any). No throw.
void discard_temporary(TempFile& t) noexcept;
/// Calls make(p) on fresh ".curvy-PID-RANDOM<suffix>" paths in `dir` until it does
/// not fail with EEXIST; make returns 0 or an errno. Returns the path; throws
/// Error(Io) with `what` and the error otherwise.
std::filesystem::path make_fresh(const std::filesystem::path& dir, const char* suffix, const std::string& what,
                                 const std::function<int(const std::filesystem::path&)>& make);
/// Registers / forgets a named temporary for the signal handlers.
int register_temporary(const std::filesystem::path& p);
void unregister_temporary(int slot);

/// A read-write scratch file in TMPDIR that has no name at all (O_TMPFILE, or
/// created O_EXCL and unlinked at once), so it can neither be planted nor left
/// behind. Returns its descriptor (never 0-2, close-on-exec). Throws Error(Io).
int open_scratch_file();

/// Removes ".curvy-PID-*.tmp" files in `dir` whose process no longer runs (and
/// ".curvy-PID-*.old" backups that are only extra hard links). Returns how many.
size_t remove_stale_temporaries(const std::filesystem::path& dir);

/// Moves `fd` above 2 if it is 0-2, so a scratch file never becomes stdin/stdout/
/// stderr when those were closed. Returns the new descriptor (the old is closed).
int keep_off_standard_fds(int fd);
/// Opens /dev/null on whichever of fd 0-2 is closed: read-only, so a write to a
/// closed stdout or stderr still fails (and is reported) instead of landing in a
/// file opened later.
void reserve_standard_fds();

/// Removes every named temporary a write has open or pending. Async-signal-safe.
void remove_temporaries_signal_safe() noexcept;

/// Catchable terminating signals (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1/2,
/// SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU) remove the named temporaries, then end
/// the process by the same signal; ignored ones (nohup) stay ignored. SIGPIPE and
/// SIGXFSZ are ignored: the write then fails (EPIPE, EFBIG) and is reported.
void install_signal_cleanup();

/// Blocks the signals of install_signal_cleanup() while it lives, so that the
/// renames of one commit are not cut in half by a handler.
class SignalBlock {
 public:
  SignalBlock();
  ~SignalBlock();
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t old_;
};

}  // namespace curvy
