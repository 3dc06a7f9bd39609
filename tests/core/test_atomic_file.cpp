// Outputs are written atomically: a failed write leaves the old file intact.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "test_support.hpp"

using namespace curvy;

static std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, WritesAndReplaces) {
  const auto dir = curvy::test::temp_dir("atomic");
  const auto f = dir / "out.txt";
  write_file_atomically(f, [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(slurp(f), "first");
  write_file_atomically(f, [](std::ostream& o) { o << "second"; });
  EXPECT_EQ(slurp(f), "second");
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
  EXPECT_EQ(slurp(f), "keep me");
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
