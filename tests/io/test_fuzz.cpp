// Truncation and corruption: for each format, many truncated and randomly
// corrupted copies of a valid file. load_mesh (and validation of whatever
// loads) must succeed or throw curvy::Error; nothing else, no crash, no hang.
#include <gtest/gtest.h>

#include <random>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "io_samples.hpp"
#include "io_test_util.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

namespace fs = std::filesystem;

/// Loads and validates; returns "" on success or Error, otherwise what went wrong.
std::string try_load(const fs::path& p) {
  try {
    TriangleMesh m = load_mesh(p);
    validate_and_repair(m, p.string());
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) return "empty error message";
  } catch (const std::exception& e) {
    return std::string("non-curvy exception: ") + e.what();
  } catch (...) {
    return "unknown exception";
  }
  return "";
}

void fuzz(const std::string& name, const std::string& valid) {
  SCOPED_TRACE(name);
  const fs::path dir = test::temp_dir("fuzz");
  const fs::path p = dir / name;
  test::write_bytes(p, valid);
  ASSERT_EQ(try_load(p), "");
  ASSERT_NO_THROW(load_mesh(p)) << "the unmodified file must load";
  std::vector<size_t> lengths;
  for (size_t k = 0; k < 37; ++k) lengths.push_back(valid.size() * k / 37);
  for (size_t n : {1, 2, 5, 79, 80, 81, 83, 84, 85, 100}) lengths.push_back(std::min(n, valid.size()));
  for (size_t n = 1; n <= 3; ++n) lengths.push_back(valid.size() - n);
  for (size_t len : lengths) {
    test::write_bytes(p, valid.substr(0, len));
    EXPECT_EQ(try_load(p), "") << "truncated to " << len << " of " << valid.size() << " bytes";
  }
  std::mt19937 rng(12345);  // fixed seed: failures reproduce
  for (int round = 0; round < 60; ++round) {
    std::string bad = valid;
    const int flips = 1 + round % 4;
    for (int i = 0; i < flips; ++i) {
      const size_t at = std::uniform_int_distribution<size_t>(0, bad.size() - 1)(rng);
      bad[at] = char(std::uniform_int_distribution<int>(0, 255)(rng));
    }
    test::write_bytes(p, bad);
    EXPECT_EQ(try_load(p), "") << "corruption round " << round;
  }
}

TEST(Fuzz, AsciiStl) { fuzz("a.stl", test::samples::cube_triangles_ascii_stl()); }
TEST(Fuzz, BinaryStl) { fuzz("b.stl", test::read_bytes(test::shared_models_dir() / "bunny_lowpoly.stl")); }
TEST(Fuzz, BinaryStlSolidHeader) { fuzz("c.stl", test::samples::cube_binary_stl("solid binary")); }
TEST(Fuzz, Obj) { fuzz("u.obj", test::read_bytes(test::shared_models_dir() / "u_overhang.obj")); }
TEST(Fuzz, PlyAscii) { fuzz("a.ply", test::samples::cube_ply("ascii")); }
TEST(Fuzz, PlyBinaryLE) { fuzz("le.ply", test::samples::cube_ply("binary_little_endian")); }
TEST(Fuzz, PlyBinaryBE) { fuzz("be.ply", test::samples::cube_ply("binary_big_endian")); }

TEST(Fuzz, ThreeMf) {
  const fs::path src = test::temp_dir("fuzz3mf") / "cubes.3mf";
  test::write_test_3mf(src);
  fuzz("f.3mf", test::read_bytes(src));
}

}  // namespace
}  // namespace curvy
