#include "curvy/core/temp_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <set>
#include <string>

#include "curvy/core/error.hpp"

namespace curvy {

namespace fs = std::filesystem;

// ---- stream buffer on a descriptor ----

FdStreamBuf::FdStreamBuf(int fd) : fd_(fd), out_(1 << 16), in_(1 << 16) {
  setp(out_.data(), out_.data() + out_.size());
}

FdStreamBuf::~FdStreamBuf() { flush_out(); }

bool FdStreamBuf::flush_out() {
  const char* p = pbase();
  size_t left = size_t(pptr() - pbase());
  while (left > 0 && error_ == 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = n < 0 ? errno : EIO;
      break;
    }
    p += n;
    left -= size_t(n);
  }
  setp(out_.data(), out_.data() + out_.size());
  return error_ == 0;
}

FdStreamBuf::int_type FdStreamBuf::overflow(int_type c) {
  if (!flush_out()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize FdStreamBuf::xsputn(const char* s, std::streamsize n) {
  std::streamsize done = 0;
  while (done < n) {
    if (pptr() == epptr() && !flush_out()) return done;
    const std::streamsize room = std::min<std::streamsize>(epptr() - pptr(), n - done);
    std::memcpy(pptr(), s + done, size_t(room));
    pbump(int(room));
    done += room;
  }
  return done;
}

int FdStreamBuf::sync() { return flush_out() ? 0 : -1; }

FdStreamBuf::int_type FdStreamBuf::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  for (;;) {
    const ssize_t n = ::read(fd_, in_.data(), in_.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error_ = errno;
    if (n <= 0) return traits_type::eof();
    setg(in_.data(), in_.data(), in_.data() + n);
    return traits_type::to_int_type(*gptr());
  }
}

// ---- the signal handlers' list of named temporaries ----

namespace {

// Fixed slots so that a handler only reads plain memory and calls unlink().
// state 0 free, 1 being filled, 2 holds a path. Without a free slot a write still
// works; its temporary is only left to the stale-file sweep of a later run.
constexpr int kSlots = 256;
constexpr size_t kPathBytes = 4096;
struct TempSlot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
TempSlot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP,    SIGQUIT, SIGUSR1,
                                   SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU};

void cleanup_and_die(int sig) {
  remove_temporaries_signal_safe();
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered when the handler returns: the process ends by `sig`
}

std::string errno_text(int e) { return std::strerror(e); }

// 12 characters of [a-z0-9] from the kernel's random source (the clock and a
// counter where it fails): not guessable from the PID as the old names were.
std::string random_tag() {
  static std::atomic<unsigned long> counter{0};
  unsigned char bytes[12];
  if (::getrandom(bytes, sizeof bytes, GRND_NONBLOCK) != ssize_t(sizeof bytes)) {
    unsigned long x = static_cast<unsigned long>(::time(nullptr)) * 2654435761ul + counter++ * 40503ul;
    for (unsigned char& b : bytes) b = static_cast<unsigned char>((x = x * 6364136223846793005ul + 1) >> 33);
  }
  static const char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string s;
  for (unsigned char b : bytes) s += kAlphabet[b % 36];
  return s;
}

const std::string& prefix() {
  static const std::string p = ".curvy-" + std::to_string(::getpid()) + "-";
  return p;
}

// Whether O_TMPFILE files can be given a name later (linkat through /proc).
bool can_link_unnamed() {
  static const bool ok = ::access("/proc/self/fd", X_OK) == 0;
  return ok;
}

}  // namespace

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

void remove_temporaries_signal_safe() noexcept {
  for (TempSlot& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
}

int keep_off_standard_fds(int fd) {
  if (fd < 0 || fd > 2) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return moved;
}

void reserve_standard_fds() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int n = ::open("/dev/null", O_RDONLY);  // takes the lowest free number: `fd`
    if (n >= 0 && n != fd) ::close(n);
  }
}

fs::path make_fresh(const fs::path& dir, const char* suffix, const std::string& what,
                    const std::function<int(const fs::path&)>& make) {
  for (int attempt = 0;; ++attempt) {
    const fs::path p = dir / (prefix() + random_tag() + suffix);
    const int e = make(p);
    if (e == 0) return p;
    if (e != EEXIST || attempt > 100)
      throw Error(ErrorKind::Io, "cannot create " + what + " in '" + dir.string() + "': " + errno_text(e));
  }
}

TempFile create_temporary(const fs::path& dir) {
  remove_stale_temporaries(dir);
  TempFile t;
  t.dir = dir;
  const fs::path where = dir.empty() ? fs::path(".") : dir;
  if (can_link_unnamed()) t.fd = keep_off_standard_fds(::open(where.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600));
  if (t.fd >= 0) return t;
  // No O_TMPFILE here (NFS, old kernels): a named file, O_EXCL so a planted
  // symlink or file is never opened, registered so a signal removes it.
  t.name = make_fresh(where, ".tmp", "a temporary file", [&](const fs::path& p) {
    t.fd = keep_off_standard_fds(::open(p.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC | O_NOFOLLOW, 0600));
    return t.fd >= 0 ? 0 : errno;
  });
  t.slot = register_temporary(t.name);
  return t;
}

void name_temporary(TempFile& t) {
  if (!t.name.empty()) return;
  const std::string proc = "/proc/self/fd/" + std::to_string(t.fd);
  const fs::path where = t.dir.empty() ? fs::path(".") : t.dir;
  t.name = make_fresh(where, ".tmp", "a temporary file", [&](const fs::path& p) {
    return ::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, p.c_str(), AT_SYMLINK_FOLLOW) == 0 ? 0 : errno;
  });
  t.slot = register_temporary(t.name);
}

void discard_temporary(TempFile& t) noexcept {
  if (t.fd >= 0) ::close(t.fd);
  t.fd = -1;
  if (!t.name.empty()) ::unlink(t.name.c_str());
  t.name.clear();
  unregister_temporary(t.slot);
  t.slot = -1;
}

int open_scratch_file() {
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec);
  if (ec) throw Error(ErrorKind::Io, "no folder for temporary files: " + ec.message() + "; check TMPDIR");
  int fd = keep_off_standard_fds(::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600));
  if (fd >= 0) return fd;
  const fs::path p = make_fresh(dir, ".tmp", "a scratch file (check TMPDIR)", [&](const fs::path& q) {
    fd = keep_off_standard_fds(::open(q.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC | O_NOFOLLOW, 0600));
    return fd >= 0 ? 0 : errno;
  });
  ::unlink(p.c_str());  // open, so still usable; nameless, so nothing to hijack or leave
  return fd;
}

namespace {

// "<pid>" of ".curvy-<pid>-<tag><suffix>", or 0 when `name` is not one of ours.
long temporary_owner(const std::string& name, const std::string& suffix) {
  static const std::string head = ".curvy-";
  if (name.compare(0, head.size(), head) != 0 || name.size() <= head.size() + suffix.size()) return 0;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return 0;
  size_t i = head.size();
  long pid = 0;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && pid < (1l << 31)) pid = pid * 10 + (name[i++] - '0');
  return i > head.size() && i < name.size() && name[i] == '-' ? pid : 0;
}

bool process_is_gone(long pid) { return ::kill(pid_t(pid), 0) != 0 && errno == ESRCH; }

}  // namespace

size_t remove_stale_temporaries(const fs::path& dir) {
  static std::mutex m;
  static std::set<std::string> swept;
  const fs::path where = dir.empty() ? fs::path(".") : dir;
  {
    std::error_code ec;
    const fs::path key = fs::weakly_canonical(fs::absolute(where, ec), ec);
    std::lock_guard<std::mutex> lock(m);
    if (!swept.insert(key.string()).second) return 0;
  }
  DIR* d = ::opendir(where.c_str());
  if (!d) return 0;
  size_t removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    const long tmp_pid = temporary_owner(name, ".tmp"), old_pid = temporary_owner(name, ".old");
    const long pid = tmp_pid ? tmp_pid : old_pid;
    if (pid <= 0 || pid == long(::getpid()) || !process_is_gone(pid)) continue;
    struct stat st{};
    if (::fstatat(::dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode)) continue;
    if (st.st_uid != ::geteuid()) continue;  // someone else's: not ours to judge
    // A backup that is the only name of its data is an old output a killed
    // commit had moved aside: kept, never deleted.
    if (old_pid && st.st_nlink < 2) continue;
    if (::unlinkat(::dirfd(d), e->d_name, 0) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

void install_signal_cleanup() {
  for (int sig : kCleanupSignals) {
    struct sigaction old{};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa{};
    sa.sa_handler = cleanup_and_die;
    sigemptyset(&sa.sa_mask);
    for (int other : kCleanupSignals) sigaddset(&sa.sa_mask, other);
    ::sigaction(sig, &sa, nullptr);
  }
  // A closed pipe or a file size limit then fails the write, which is reported
  // (or, for progress on stderr, just stops it) instead of killing the process.
  ::signal(SIGPIPE, SIG_IGN);
  ::signal(SIGXFSZ, SIG_IGN);
}

SignalBlock::SignalBlock() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : kCleanupSignals) sigaddset(&set, sig);
  ::pthread_sigmask(SIG_BLOCK, &set, &old_);
}

SignalBlock::~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

}  // namespace curvy
