#include "curvy/core/atomic_file.hpp"

#include <atomic>
#include <csignal>
#include <cstring>
#include <system_error>
#include <unistd.h>

#include "curvy/core/error.hpp"

namespace curvy {

namespace fs = std::filesystem;

namespace {

// Temporaries in progress, for the signal handlers: fixed slots so that the
// handler only reads plain memory and calls unlink(). state 0 free, 1 being
// filled, 2 holds a path. Without a free slot a write still works, it is only
// not cleaned up on a signal.
constexpr int kSlots = 256;
constexpr size_t kPathBytes = 4096;
struct TempSlot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
TempSlot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

int register_temporary(const fs::path& tmp) {
  std::error_code ec;
  fs::path abs = fs::absolute(tmp, ec);
  if (ec) abs = tmp;
  const std::string s = abs.string();
  if (s.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

void cleanup_and_die(int sig) {
  remove_temporaries_signal_safe();
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered when the handler returns: the process ends by `sig`
}

OutputSet* g_active = nullptr;

fs::path folder_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

// A short, unused name in `dir`: ".curvy-PID-N.tmp" (the target's own name may be 255 bytes).
fs::path temporary_name(const fs::path& dir) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  for (;;) {
    const fs::path p = dir / (".curvy-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp");
    if (!fs::exists(fs::symlink_status(p, ec))) return p;
  }
}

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

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write, bool binary) {
  check_output_folder(path);
  OutputSet* set = OutputSet::active();
  if (!set) check_output_path(path, "output");
  else if (!set->declares(path)) set->add_output(path, "'" + path.filename().string() + "'");
  const fs::path tmp = temporary_name(folder_of(path));
  const int slot = register_temporary(tmp);
  std::error_code ec;
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
      if (!out) {
        throw Error(ErrorKind::Io, "cannot create a temporary file in '" + folder_of(path).string() +
                                       "' for '" + path.string() + "'");
      }
      write(out);
      out.flush();
      if (!out) {
        throw Error(ErrorKind::Io, "writing '" + path.string() + "' failed (disk full?)");
      }
    }
    if (set) {
      set->defer(tmp, path, slot);
      return;
    }
    fs::rename(tmp, path, ec);
    if (ec) {
      throw Error(ErrorKind::Io, "cannot rename '" + tmp.string() + "' to '" + path.string() +
                                     "': " + ec.message());
    }
    unregister_temporary(slot);
  } catch (...) {
    fs::remove(tmp, ec);
    unregister_temporary(slot);
    throw;
  }
}

OutputSet::OutputSet() : previous_(g_active) { g_active = this; }

OutputSet::~OutputSet() {
  std::error_code ec;
  for (const Pending& p : pending_) {
    fs::remove(p.tmp, ec);
    unregister_temporary(p.slot);
  }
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

void OutputSet::defer(const fs::path& tmp, const fs::path& target, int slot) { pending_.push_back({tmp, target, slot}); }

void OutputSet::commit() {
  std::error_code ec;
  while (!pending_.empty()) {
    const Pending p = pending_.front();
    fs::rename(p.tmp, p.target, ec);
    if (ec)
      throw Error(ErrorKind::Io, "cannot rename '" + p.tmp.string() + "' to '" + p.target.string() +
                                     "': " + ec.message());
    unregister_temporary(p.slot);
    pending_.erase(pending_.begin());
  }
}

void remove_temporaries_signal_safe() noexcept {
  for (TempSlot& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
}

void install_signal_cleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old{};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa{};
    sa.sa_handler = cleanup_and_die;
    sigemptyset(&sa.sa_mask);
    for (int other : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&sa.sa_mask, other);
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace curvy
