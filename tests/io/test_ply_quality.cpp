// The PLY reader's per-vertex quality: values outside [0, 1] are refused (not
// clamped), a byte quality is read as 0..255 and said so, and vertices at one
// position that disagree on Q are merged with a warning that says how.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "io_samples.hpp"
#include "io_test_util.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

namespace fs = std::filesystem;
using test::put;
using test::write_bytes;

/// A tetrahedron (vertices 0-3) plus, per extra entry of `q`, a copy of vertex 0 at
/// its position used by no face; quality of type `type` ("float" or "uchar").
std::string tetra_ply(const std::string& format, const std::string& type, const std::vector<double>& q) {
  const Vec3d v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const uint32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  std::string s = "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(q.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty " + type +
                  " quality\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < q.size(); ++i) {
    const Vec3d& p = v[i < 4 ? i : 0];
    if (ascii) {
      char line[160];
      std::snprintf(line, sizeof line, "%g %g %g %.9g\n", p.x, p.y, p.z, q[i]);
      s += line;
      continue;
    }
    for (double c : {p.x, p.y, p.z}) put<float>(s, float(c), big);
    if (type == "uchar") put<uint8_t>(s, uint8_t(q[i]), big);
    else put<float>(s, float(q[i]), big);
  }
  for (const auto& t : f) {
    if (ascii) {
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
      continue;
    }
    put<uint8_t>(s, 3, big);
    for (uint32_t k : t) put<int32_t>(s, int32_t(k), big);
  }
  return s;
}

std::string error_of(const fs::path& p) {
  try {
    load_mesh(p);
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput)) << e.what();
    return e.what();
  }
  ADD_FAILURE() << p << " was read";
  return {};
}

class PlyQuality : public ::testing::TestWithParam<std::string> {};

// -0.5, 7 and 1e38 used to be clamped to 0, 1 and 1 without a word.
TEST_P(PlyQuality, OutsideZeroOneIsRefusedNamingTheVertexAndWhatToDo) {
  for (double bad : {-0.5, 7.0, 1e38}) {
    SCOPED_TRACE(bad);
    const fs::path p = test::temp_dir("plyq") / "bad.ply";
    write_bytes(p, tetra_ply(GetParam(), "float", {0.5, 0.25, bad, 1.0}));
    const std::string e = error_of(p);
    EXPECT_NE(e.find(p.string()), std::string::npos) << e;
    EXPECT_NE(e.find("vertex 2 has quality"), std::string::npos) << e;
    EXPECT_NE(e.find("outside [0, 1]"), std::string::npos) << e;
    EXPECT_NE(e.find("rescale"), std::string::npos) << e;
    EXPECT_NE(e.find(GetParam() == "ascii" ? "line 13" : "byte"), std::string::npos) << e;
  }
}

TEST_P(PlyQuality, ZeroAndOneAreKeptExactly) {
  const fs::path p = test::temp_dir("plyq") / "edge.ply";
  write_bytes(p, tetra_ply(GetParam(), "float", {0.0, 1.0, 0.5, 0.25}));
  std::vector<std::string> notes;
  MeshReadOptions ro;
  ro.notes = &notes;
  const TriangleMesh m = load_mesh(p, ro);
  EXPECT_EQ(m.quality, (std::vector<float>{0.f, 1.f, 0.5f, 0.25f}));
  EXPECT_TRUE(notes.empty()) << notes.front();
}

// A byte quality is the 0..255 scale colour channels use: read as v / 255, with a note.
TEST_P(PlyQuality, UcharIsReadAsBytesScaledToZeroOneAndSaidSo) {
  const fs::path p = test::temp_dir("plyq") / "bytes.ply";
  write_bytes(p, tetra_ply(GetParam(), "uchar", {0, 200, 255, 51}));
  std::vector<std::string> notes;
  MeshReadOptions ro;
  ro.notes = &notes;
  const TriangleMesh m = load_mesh(p, ro);
  ASSERT_EQ(m.quality.size(), 4u);
  EXPECT_FLOAT_EQ(m.quality[0], 0.f);
  EXPECT_FLOAT_EQ(m.quality[1], 200.f / 255.f);
  EXPECT_FLOAT_EQ(m.quality[2], 1.f);
  EXPECT_FLOAT_EQ(m.quality[3], 0.2f);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find(p.string()), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("uchar"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("value / 255"), std::string::npos) << notes[0];
}

// Two copies of vertex 0 at its position, one with another Q: welded into vertex 0,
// whose Q (listed first) is kept, and the user is told both values and the rule.
TEST_P(PlyQuality, DuplicatePositionsWithConflictingQualityAreMergedWithAWarning) {
  const fs::path p = test::temp_dir("plyq") / "dup.ply";
  write_bytes(p, tetra_ply(GetParam(), "float", {0.25, 0.5, 0.5, 0.5, 0.25, 0.75}));
  std::vector<std::string> notes;
  MeshReadOptions ro;
  ro.notes = &notes;
  const TriangleMesh m = load_mesh(p, ro);
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_FLOAT_EQ(m.quality[0], 0.25f);
  ASSERT_EQ(notes.size(), 1u);
  const std::string& n = notes[0];
  EXPECT_NE(n.find("warning"), std::string::npos) << n;
  EXPECT_NE(n.find("1 vertices lie at the position of an earlier vertex"), std::string::npos) << n;
  EXPECT_NE(n.find("(0, 0, 0): 0.25 and 0.75"), std::string::npos) << n;
  EXPECT_NE(n.find("keeping the earlier vertex's quality"), std::string::npos) << n;
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PlyQuality,
                         ::testing::Values("ascii", "binary_little_endian", "binary_big_endian"));

}  // namespace
}  // namespace curvy
