#include "curvy/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "curvy/core/error.hpp"

namespace curvy {

namespace fs = std::filesystem;

namespace {

OutputSet* g_active = nullptr;

fs::path folder_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

// One file however it is named: ./x, a/../x and symlinks resolve to the same key.
fs::path identity_key(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  fs::path k = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : k;
}

bool same_file(const fs::path& a, const fs::path& ka, const fs::path& b, const fs::path& kb) {
  if (ka == kb) return true;
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;  // hard links
}

}  // namespace

void check_output_folder(const fs::path& path) {
  const fs::path dir = folder_of(path);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(ErrorKind::Io, "cannot write '" + path.string() + "': folder '" + dir.string() +
                                   "' does not exist; create it or choose another output path");
  }
}

void check_output_path(const fs::path& path, const std::string& what) {
  if (path.empty()) throw Error(ErrorKind::BadInput, what + ": the output file name is empty");
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw Error(ErrorKind::BadInput, what + " '" + path.string() + "': give a file name, not a folder");
  if (name.size() > 255)
    throw Error(ErrorKind::BadInput, what + " '" + path.string() + "': the file name is " +
                                         std::to_string(name.size()) + " bytes long; the limit is 255");
  check_output_folder(path);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symlinks: what would be replaced
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    const char* kind = fs::is_directory(st)       ? "a folder"
                       : fs::is_character_file(st) ? "a character device"
                       : fs::is_block_file(st)     ? "a block device"
                       : fs::is_fifo(st)           ? "a named pipe"
                       : fs::is_socket(st)         ? "a socket"
                                                   : "not a regular file";
    throw Error(ErrorKind::BadInput, "refusing to write " + what + " '" + path.string() + "': it exists and is " +
                                         kind + ", not a regular file; choose a file name");
  }
  const fs::path dir = folder_of(path);
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw Error(ErrorKind::Io, "cannot write '" + path.string() + "': folder '" + dir.string() +
                                   "' is not writable; check its permissions or choose another folder");
}

namespace {

mode_t process_umask() {
  static const mode_t m = [] {
    std::ifstream st("/proc/self/status");
    std::string line;
    while (std::getline(st, line))
      if (line.rfind("Umask:", 0) == 0) return mode_t(std::stoul(line.substr(6), nullptr, 8));
    const mode_t u = ::umask(022);  // no /proc: read it the racy way, once
    ::umask(u);
    return u;
  }();
  return m;
}

// The new file's mode: the old file's when it replaces one (a private 0600
// output stays private), else what creating it afresh gives (0666 & ~umask).
mode_t output_mode(const fs::path& target) {
  struct stat st{};
  if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
  return 0666 & ~process_umask();
}

Error io_error(const std::string& what, const fs::path& path, int e, const std::string& tail = "") {
  return Error(ErrorKind::Io, what + " '" + path.string() + "': " + std::strerror(e) + tail);
}

const char* kNothingChanged = "; no output of this run was changed";

// The mode set, the name given, the descriptor closed (NFS reports write errors at close).
void finish_temporary(PendingOutput& p) {
  if (::fchmod(p.tmp.fd, output_mode(p.target)) != 0) throw io_error("cannot set the mode of", p.target, errno);
  name_temporary(p.tmp);
  const int fd = p.tmp.fd;
  p.tmp.fd = -1;
  if (::close(fd) != 0) throw io_error("writing", p.target, errno, " (disk full?)");
}

// One target of a commit and what has been done to it so far.
struct CommitStep {
  PendingOutput* p = nullptr;
  fs::path backup;     ///< the old file's second name; empty when there was none
  bool moved = false;  ///< no hard links here: the old file itself was renamed to `backup`
  bool done = false;   ///< the temporary is now the target
};

// Keeps the old target under a backup name: a hard link, so the target never
// disappears; where hard links are refused, the target is moved aside.
void keep_old(CommitStep& s) {
  const fs::path& target = s.p->target;
  struct stat st{};
  if (::lstat(target.c_str(), &st) != 0) return;  // nothing to keep
  s.backup = make_fresh(folder_of(target), ".old", "a backup of '" + target.string() + "'", [&](const fs::path& b) {
    if (::link(target.c_str(), b.c_str()) == 0) return 0;
    if (errno == EEXIST) return EEXIST;
    if (::lstat(b.c_str(), &st) == 0) return EEXIST;
    if (::rename(target.c_str(), b.c_str()) != 0) return errno;
    s.moved = true;
    return 0;
  });
}

// Undoes every step: old files back under their names, new ones removed.
void roll_back(std::vector<CommitStep>& steps) noexcept {
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    const fs::path& target = it->p->target;
    if (it->done || it->moved) {
      if (!it->backup.empty()) ::rename(it->backup.c_str(), target.c_str());
      else ::unlink(target.c_str());
    } else if (!it->backup.empty()) {
      ::unlink(it->backup.c_str());
    }
  }
}

void commit_steps(std::vector<CommitStep>& steps) {
  for (CommitStep& s : steps) check_output_path(s.p->target, "'" + s.p->target.filename().string() + "'");
  for (CommitStep& s : steps) finish_temporary(*s.p);
  try {
    for (CommitStep& s : steps) keep_old(s);
    for (CommitStep& s : steps) {
      if (::rename(s.p->tmp.name.c_str(), s.p->target.c_str()) != 0)
        throw io_error("cannot replace", s.p->target, errno, kNothingChanged);
      s.done = true;
      unregister_temporary(s.p->tmp.slot);
      s.p->tmp = TempFile{};
    }
  } catch (...) {
    roll_back(steps);
    throw;
  }
  for (CommitStep& s : steps)
    if (!s.backup.empty()) ::unlink(s.backup.c_str());
}

}  // namespace

void commit_outputs(std::vector<PendingOutput>& pending) {
  const SignalBlock block;  // a handler in the middle would leave half the outputs replaced
  std::vector<CommitStep> steps;
  for (PendingOutput& p : pending) steps.push_back(CommitStep{&p, {}, false, false});
  try {
    commit_steps(steps);
  } catch (const Error& e) {
    for (PendingOutput& p : pending) discard_temporary(p.tmp);
    pending.clear();
    const std::string m = e.what();
    if (m.find(kNothingChanged) != std::string::npos) throw;
    throw Error(e.kind(), m + kNothingChanged);
  } catch (...) {
    for (PendingOutput& p : pending) discard_temporary(p.tmp);
    pending.clear();
    throw;
  }
  pending.clear();
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write, bool binary) {
  (void)binary;  // POSIX files have no text mode
  check_output_folder(path);
  OutputSet* set = OutputSet::active();
  if (!set) check_output_path(path, "output");
  else if (!set->declares(path)) set->add_output(path, "'" + path.filename().string() + "'");
  TempFile tmp = create_temporary(folder_of(path));
  try {
    {
      FdOStream out(tmp.fd);
      write(out);
      out.flush();
      if (!out)
        throw io_error("writing", path, out.error() ? out.error() : EIO,
                       " (disk full or over a file size limit?); the old file, if any, is unchanged");
    }
    std::vector<PendingOutput> one;
    one.push_back({tmp, path});
    tmp = TempFile{};  // owned by `one` now
    if (set) set->defer(std::move(one.front().tmp), path);
    else commit_outputs(one);
  } catch (...) {
    discard_temporary(tmp);
    throw;
  }
}

OutputSet::OutputSet() : previous_(g_active) { g_active = this; }

OutputSet::~OutputSet() {
  for (PendingOutput& p : pending_) discard_temporary(p.tmp);
  g_active = previous_;
}

OutputSet* OutputSet::active() { return g_active; }

void OutputSet::add_input(const fs::path& path, const std::string& what) {
  if (path.empty()) return;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(ErrorKind::BadInput, what + " '" + path.string() + "' is a directory, not a file");
  inputs_.push_back({path, identity_key(path), what});
}

void OutputSet::add_output(const fs::path& path, const std::string& what) {
  const fs::path key = path.empty() ? fs::path() : identity_key(path);
  for (const File& o : outputs_)
    if (o.path == path || (!path.empty() && same_file(path, key, o.path, o.key))) {
      if (o.what == what) return;  // declared twice (e.g. --debug-layers 40,40)
      throw Error(ErrorKind::BadInput, "refusing to write two outputs to one file: " + what + " '" + path.string() +
                                           "' is the same file as " + o.what + " '" + o.path.string() + "'");
    }
  check_output_path(path, what);
  for (const File& in : inputs_)
    if (same_file(path, key, in.path, in.key))
      throw Error(ErrorKind::BadInput, "refusing to overwrite the input: " + what + " '" + path.string() +
                                           "' is the same file as " + in.what + " '" + in.path.string() + "'");
  outputs_.push_back({path, key, what});
}

bool OutputSet::declares(const fs::path& path) const {
  for (const File& o : outputs_)
    if (o.path == path) return true;
  return false;
}

void OutputSet::defer(TempFile&& tmp, const fs::path& target) { pending_.push_back({std::move(tmp), target}); }

void OutputSet::commit() {
  commit_outputs(pending_);
  pending_.clear();
}

}  // namespace curvy
