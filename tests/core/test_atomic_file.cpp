// Outputs are written atomically: a failed write leaves the old file intact.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "test_support.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace curvy;


TEST(AtomicFile, WritesAndReplaces) {
  const auto dir = curvy::test::temp_dir("atomic");
  const auto f = dir / "out.txt";
  write_file_atomically(f, [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(curvy::test::read_file(f), "first");
  write_file_atomically(f, [](std::ostream& o) { o << "second"; });
  EXPECT_EQ(curvy::test::read_file(f), "second");
}

TEST(AtomicFile, FailureKeepsOldContentAndLeavesNoTemporary) {
  const auto dir = curvy::test::temp_dir("atomic-fail");
  const auto f = dir / "out.txt";
  write_file_atomically(f, [](std::ostream& o) { o << "keep me"; });
  EXPECT_THROW(write_file_atomically(f, [](std::ostream& o) {
                 o << "half";
                 throw Error(ErrorKind::BadInput, "boom");
               }),
               Error);
  EXPECT_EQ(curvy::test::read_file(f), "keep me");
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1u);
}

TEST(AtomicFile, MissingFolderIsAClearError) {
  try {
    write_file_atomically("/nonexistent-folder/x.gcode", [](std::ostream& o) { o << "x"; });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
}

static size_t count_files(const std::filesystem::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(OutputSet, RenamesOnlyOnCommit) {
  const auto dir = curvy::test::temp_dir("outset");
  const auto a = dir / "a.txt", b = dir / "b.txt";
  write_file_atomically(a, [](std::ostream& o) { o << "old a"; });
  {
    OutputSet io;
    io.add_output(a, "-o");
    io.add_output(b, "--stats");
    write_file_atomically(a, [](std::ostream& o) { o << "new a"; });
    EXPECT_EQ(curvy::test::read_file(a), "old a") << "not before commit";
    write_file_atomically(b, [](std::ostream& o) { o << "new b"; });
    io.commit();
  }
  EXPECT_EQ(curvy::test::read_file(a), "new a");
  EXPECT_EQ(curvy::test::read_file(b), "new b");
  EXPECT_EQ(count_files(dir), 2u);
}

TEST(OutputSet, AFailureAfterTheFirstOutputReplacesNothing) {
  const auto dir = curvy::test::temp_dir("outset-fail");
  const auto a = dir / "a.txt";
  write_file_atomically(a, [](std::ostream& o) { o << "old a"; });
  try {
    OutputSet io;
    write_file_atomically(a, [](std::ostream& o) { o << "new a"; });
    write_file_atomically(dir / "b.txt", [](std::ostream& o) {
      o << "half";
      throw Error(ErrorKind::BadInput, "boom");
    });
    io.commit();
    FAIL();
  } catch (const Error&) {
  }
  EXPECT_EQ(curvy::test::read_file(a), "old a");
  EXPECT_EQ(count_files(dir), 1u) << "no temporary left";
}

TEST(OutputSet, RefusesInputsAndDuplicates) {
  const auto dir = curvy::test::temp_dir("outset-same");
  const auto in = dir / "model.stl";
  write_file_atomically(in, [](std::ostream& o) { o << "solid"; });
  std::filesystem::create_symlink(in, dir / "link.stl");
  OutputSet io;
  io.add_input(in, "the model");
  for (const auto& p : {in, dir / "./model.stl", dir / "link.stl", std::filesystem::path(dir.string() + "//model.stl")}) {
    try {
      io.add_output(p, "-o");
      FAIL() << p;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("refusing to overwrite the input"), std::string::npos) << e.what();
    }
  }
  io.add_output(dir / "o.gcode", "-o");
  EXPECT_THROW(io.add_output(dir / "./o.gcode", "--stats"), Error);
  EXPECT_THROW(io.add_output("", "--stats"), Error);
  EXPECT_THROW(io.add_output("/dev/null", "--stats"), Error);
  EXPECT_THROW(io.add_input(dir, "the model"), Error);
}

TEST(AtomicFile, TemporaryNamesAreShort) {
  const auto dir = curvy::test::temp_dir("atomic-long");
  const auto f = dir / (std::string(250, 'x') + ".txt");  // 254 bytes
  write_file_atomically(f, [](std::ostream& o) { o << "long"; });
  EXPECT_EQ(curvy::test::read_file(f), "long");
}

TEST(AtomicFile, ASignalWhileWritingRemovesTheTemporary) {
  const auto dir = curvy::test::temp_dir("atomic-signal");
  std::filesystem::path target = dir / "out.gcode";
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      install_signal_cleanup();
      OutputSet io;
      write_file_atomically(target, [&](std::ostream& o) {
        o << "half a file" << std::flush;
        ::raise(sig);
      });
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status)) << sig;
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(WTERMSIG(status), sig);
    }
    EXPECT_EQ(count_files(dir), 0u) << "signal " << sig << " left a file";
  }
}

// A run is one transaction: when one target cannot be replaced (it became a
// folder while the run worked), no other output is replaced either.
TEST(OutputSet, OneTargetThatCannotBeReplacedReplacesNone) {
  const auto dir = curvy::test::temp_dir("outset-txn");
  const auto a = dir / "a.gcode", b = dir / "s.json";
  write_file_atomically(a, [](std::ostream& o) { o << "old a"; });
  try {
    OutputSet io;
    io.add_output(a, "-o");
    io.add_output(b, "--stats");
    write_file_atomically(a, [](std::ostream& o) { o << "new a"; });
    write_file_atomically(b, [](std::ostream& o) { o << "new b"; });
    std::filesystem::create_directory(b);  // what `mkdir o/s.json` during the run does
    io.commit();
    FAIL() << "the commit must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no output of this run was changed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(curvy::test::read_file(a), "old a");
  EXPECT_TRUE(std::filesystem::is_directory(b));
  EXPECT_EQ(count_files(dir), 2u) << "no temporary or backup left";
}

// A replaced output keeps the old file's permissions (a private 0600 file stays private).
TEST(AtomicFile, ReplacingKeepsTheOldMode) {
  const auto dir = curvy::test::temp_dir("atomic-mode");
  const auto f = dir / "private.gcode";
  write_file_atomically(f, [](std::ostream& o) { o << "v1"; });
  std::filesystem::permissions(f, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  write_file_atomically(f, [](std::ostream& o) { o << "v2"; });
  struct stat st{};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(curvy::test::read_file(f), "v2");
  std::filesystem::permissions(f, std::filesystem::perms(0640));
  {
    OutputSet io;  // the deferred path too
    io.add_output(f, "-o");
    write_file_atomically(f, [](std::ostream& o) { o << "v3"; });
    io.commit();
  }
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

// While it is written, a temporary is either nameless or a private file (0600)
// with a name no other process can predict.
TEST(AtomicFile, TemporariesArePrivate) {
  const auto dir = curvy::test::temp_dir("atomic-private");
  const auto f = dir / "out.gcode";
  write_file_atomically(f, [&](std::ostream& o) {
    o << "x" << std::flush;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      struct stat st{};
      ASSERT_EQ(::lstat(e.path().c_str(), &st), 0);
      EXPECT_TRUE(S_ISREG(st.st_mode)) << e.path();
      EXPECT_EQ(st.st_mode & 0077, 0u) << e.path() << " is readable by others while written";
      EXPECT_EQ(e.path().filename().string().find(std::to_string(::getpid()) + "-0"), std::string::npos)
          << "a predictable name: " << e.path();
    }
  });
}

// Temporaries of processes that no longer exist (a SIGKILL, a power cut before
// O_TMPFILE) are removed by the next write into the folder; those of live
// processes, other names and only copies of old outputs are kept.
TEST(AtomicFile, StaleTemporariesOfDeadProcessesAreRemoved) {
  const auto dir = curvy::test::temp_dir("atomic-stale");
  const pid_t dead = ::fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);  // its PID now names no process
  const std::string d = std::to_string(dead), live = std::to_string(::getppid());
  for (const std::string& name : {".curvy-" + d + "-a1b2c3.tmp", ".curvy-" + live + "-a1b2c3.tmp",
                                 ".curvy-" + d + "-only.old", std::string("keep.tmp"), std::string(".curvy-notapid-x.tmp")})
    std::ofstream(dir / name) << "data";
  std::filesystem::create_hard_link(dir / "keep.tmp", dir / (".curvy-" + d + "-linked.old"));
  write_file_atomically(dir / "out.gcode", [](std::ostream& o) { o << "new"; });
  EXPECT_FALSE(std::filesystem::exists(dir / (".curvy-" + d + "-a1b2c3.tmp")));
  EXPECT_FALSE(std::filesystem::exists(dir / (".curvy-" + d + "-linked.old"))) << "an extra hard link only";
  EXPECT_TRUE(std::filesystem::exists(dir / (".curvy-" + live + "-a1b2c3.tmp"))) << "its process still runs";
  EXPECT_TRUE(std::filesystem::exists(dir / (".curvy-" + d + "-only.old"))) << "the only copy of an old output";
  EXPECT_TRUE(std::filesystem::exists(dir / "keep.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir / ".curvy-notapid-x.tmp"));
}

// Every catchable terminating signal removes the temporaries, SIGKILL leaves none
// either (the temporary has no name while it is written), and a file size limit
// (SIGXFSZ, `ulimit -f`) is a failed write with a message, the old file intact.
TEST(AtomicFile, SignalsAndKillLeaveNoTemporary) {
  const auto dir = curvy::test::temp_dir("atomic-signals");
  const auto target = dir / "out.gcode";
  for (int sig : {SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGKILL}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const struct rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);
      install_signal_cleanup();
      OutputSet io;
      write_file_atomically(target, [&](std::ostream& o) {
        o << std::string(1 << 20, 'x') << std::flush;
        ::raise(sig);
      });
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << sig;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(count_files(dir), 0u) << "signal " << sig << " left a file";
  }
  write_file_atomically(target, [](std::ostream& o) { o << "old"; });
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    install_signal_cleanup();
    const struct rlimit small{1 << 16, 1 << 16};
    ::setrlimit(RLIMIT_FSIZE, &small);
    try {
      write_file_atomically(target, [](std::ostream& o) { o << std::string(1 << 20, 'x'); });
    } catch (const Error& e) {
      ::_exit(std::string(e.what()).find("File too large") != std::string::npos ? 42 : 43);
    }
    ::_exit(44);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 42) << "43: another message, 44: no error";
  EXPECT_EQ(curvy::test::read_file(target), "old");
  EXPECT_EQ(count_files(dir), 1u);
}

// A scratch file never becomes stdin/stdout/stderr (closed by the caller, `>&-`),
// and has no name: nothing in TMPDIR can be planted for it or is left by it.
TEST(TempFile, ScratchFilesAreNamelessAndAboveTheStandardDescriptors) {
  const auto dir = curvy::test::temp_dir("scratch");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setenv("TMPDIR", dir.c_str(), 1);
    ::close(0);
    ::close(1);
    const int fd = open_scratch_file();
    const bool nameless = std::filesystem::is_empty(dir);
    ::_exit(fd > 2 && nameless ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}
