// Outputs are written atomically: a failed write leaves the old file intact.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "test_support.hpp"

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
