// Readers tested against files written here byte by byte (not by our writers),
// plus writer round trips and the error contract (kind, file, place, element).
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "io_samples.hpp"
#include "io_test_util.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

namespace fs = std::filesystem;
using test::write_bytes;
using namespace test::samples;

/// Expects `fn` to throw curvy::Error of `kind` whose message contains every piece.
template <class Fn>
void expect_error(Fn fn, ErrorKind kind, std::initializer_list<std::string> pieces) {
  try {
    fn();
    ADD_FAILURE() << "no error thrown";
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(kind)) << e.what();
    for (const auto& p : pieces) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "'" << p << "' not in: " << e.what();
  }
}

void expect_unit_cube(TriangleMesh m, const std::string& name) {
  EXPECT_EQ(m.vertices.size(), 8u) << name;
  EXPECT_EQ(m.faces.size(), 12u) << name;
  const ValidationReport r = validate_and_repair(m, name);
  EXPECT_TRUE(r.closed()) << name;
  EXPECT_EQ(r.flipped_faces, 0u) << name;
  EXPECT_EQ(r.inverted_shells, 0u) << name;
  EXPECT_NEAR(m.volume(), 1.0, 1e-12) << name;
}

TEST(StlReader, AsciiCubeWeldsToEightVertices) {
  const fs::path p = test::temp_dir("stl") / "cube.stl";
  write_bytes(p, cube_triangles_ascii_stl());
  expect_unit_cube(load_mesh(p), p.string());
}

TEST(StlReader, BinaryWithSolidHeaderIsReadAsBinary) {
  const fs::path p = test::temp_dir("stl") / "cube.stl";
  write_bytes(p, cube_binary_stl("solid this header lies"));
  expect_unit_cube(load_mesh(p), p.string());
}

TEST(StlReader, BinaryWithShortBodyNamesTriangleAndByte) {
  const fs::path p = test::temp_dir("stl") / "short.stl";
  std::string s = cube_binary_stl("binary");
  s.resize(84 + 50 * 5 + 7);
  write_bytes(p, s);
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput, {p.string(), "byte", "12 triangles", "triangle 5"});
}

TEST(StlReader, AsciiBadNumberNamesLine) {
  const fs::path p = test::temp_dir("stl") / "bad.stl";
  std::string s = cube_triangles_ascii_stl();
  s.replace(s.find("vertex ") + 7, 1, "x");  // first vertex, line 4
  write_bytes(p, s);
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput, {p.string(), "line 4", "facet 0"});
}

TEST(StlReader, ExtensionIsCaseInsensitive) {
  const fs::path p = test::temp_dir("stl") / "CUBE.StL";
  write_bytes(p, cube_binary_stl("x"));
  expect_unit_cube(load_mesh(p), p.string());
}

TEST(ObjReader, QuadsNegativeIndicesSlashesAndIgnoredLines) {
  std::string s = "# cube\nmtllib cube.mtl\no cube\ng box\ns off\nusemtl red\n";
  for (uint32_t i = 0; i < 8; ++i) {
    const Vec3d c = corner(i);
    s += "v " + std::to_string(c.x) + " " + std::to_string(c.y) + " " + std::to_string(c.z) + "\n";
  }
  s += "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n";
  int form = 0;
  for (const auto& q : kQuads) {
    s += "f";
    for (uint32_t i : q) {
      const std::string idx = (form % 2) ? std::to_string(int(i) - 8) : std::to_string(i + 1);  // relative or absolute
      switch (form % 4) {
        case 0: s += " " + idx; break;
        case 1: s += " " + idx + "/1"; break;
        case 2: s += " " + idx + "//1"; break;
        default: s += " " + idx + "/2/1"; break;
      }
    }
    s += "\n";
    ++form;
  }
  const fs::path p = test::temp_dir("obj") / "cube.obj";
  write_bytes(p, s);
  expect_unit_cube(load_mesh(p), p.string());
}

TEST(ObjReader, OutOfRangeIndexNamesFaceLineAndCount) {
  const fs::path p = test::temp_dir("obj") / "bad.obj";
  write_bytes(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 9\n");
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput,
               {p.string(), "line 6", "face 1 refers to vertex 9 but the file has 4 vertices"});
}

TEST(PlyReader, OutOfRangeAsciiIndexNamesFaceAndLine) {
  const fs::path p = test::temp_dir("ply") / "bad.ply";
  write_bytes(p, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n");
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput,
               {p.string(), "line 13", "face 0 refers to vertex 5 but the file has 3 vertices"});
}

TEST(ObjReader, NoFacesIsAnError) {
  const fs::path p = test::temp_dir("obj") / "points.obj";
  write_bytes(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput, {p.string(), "no faces"});
}

class PlyFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(PlyFormats, CubeWithQualityAndSkippedElements) {
  const fs::path p = test::temp_dir("ply") / "cube.ply";
  write_bytes(p, cube_ply(GetParam()));
  TriangleMesh m = load_mesh(p);
  ASSERT_EQ(m.quality.size(), 8u);
  const float expected[8] = {0.f, 0.0625f, 0.25f, 0.5f, 0.75f, 1.f, 0.875f, 0.125f};
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(m.vertices[i], corner(i)) << GetParam();
    EXPECT_FLOAT_EQ(m.quality[i], expected[i]) << GetParam() << " vertex " << i;
  }
  expect_unit_cube(m, p.string());
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PlyFormats,
                         ::testing::Values("ascii", "binary_little_endian", "binary_big_endian"));

TEST(PlyReader, HugeVertexCountIsRejectedBeforeAllocating) {
  const fs::path p = test::temp_dir("ply") / "huge.ply";
  std::string s = cube_ply("binary_little_endian");
  s.replace(s.find("vertex 8"), 8, "vertex 4000000000000");
  write_bytes(p, s);
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput, {p.string(), "4000000000000 vertex elements"});
}

// Found by fuzz_quality: an extra element with no properties and a count of
// 4.8e12 made the ASCII reader loop over the count for hours. It takes no bytes: the
// file loads as if the element were not there, in every encoding.
TEST(PlyReader, ElementWithoutPropertiesAndAHugeCountTakesNoTime) {
  for (const char* enc : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(enc);
    const fs::path p = test::temp_dir("ply") / "empty_element.ply";
    std::string s = cube_ply(enc);
    s.insert(s.find("element vertex"), "element vErtex 4777777777777\n");
    write_bytes(p, s);
    const TriangleMesh m = load_mesh(p);
    EXPECT_EQ(m.vertices.size(), 8u);
    EXPECT_EQ(m.faces.size(), 12u);
  }
}

TEST(PlyReader, BadFaceIndexNamesFaceAndByte) {
  const fs::path p = test::temp_dir("ply") / "badface.ply";
  std::string s = cube_ply("binary_little_endian");
  const size_t face0 = s.find("end_header\n") + 11 + 8 * (4 + 8 + 4 + 2 + 1 + 4);
  s[face0 + 18 + 2] = char(100);  // face 1 (18 bytes per face), first index 4 -> 100
  write_bytes(p, s);
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput,
               {p.string(), "byte", "face 1 refers to vertex 100", "has 8 vertices"});
}

TEST(Writers, PlyRoundTripKeepsQuality) {
  TriangleMesh m = test::make_cylinder(5, 10, 24);
  for (size_t i = 0; i < m.vertices.size(); ++i) m.quality.push_back(float(i % 7) / 6.f);
  const fs::path p = test::temp_dir("rt") / "cyl.ply";
  write_ply(m, p);
  const TriangleMesh r = load_mesh(p);
  ASSERT_EQ(r.vertices.size(), m.vertices.size());
  ASSERT_EQ(r.faces, m.faces);
  ASSERT_EQ(r.quality.size(), m.quality.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    EXPECT_NEAR(norm(r.vertices[i] - m.vertices[i]), 0.0, 1e-5);
    EXPECT_FLOAT_EQ(r.quality[i], m.quality[i]);
  }
}

TEST(Writers, StlRoundTripKeepsShape) {
  const TriangleMesh m = test::make_t_shape();
  const fs::path p = test::temp_dir("rt") / "t.stl";
  write_stl(m, p);
  EXPECT_EQ(fs::file_size(p), 84 + 50 * m.faces.size());
  TriangleMesh r = load_mesh(p);
  EXPECT_EQ(r.faces.size(), m.faces.size());
  EXPECT_EQ(r.vertices.size(), m.vertices.size());
  EXPECT_NEAR(r.volume(), m.volume(), 1e-6 * m.volume());
  const ValidationReport rep = validate_and_repair(r, p.string());
  EXPECT_EQ(rep.shells, 2u);
  EXPECT_TRUE(rep.closed());
}

TEST(LoadMesh, MissingFileIsIoErrorWithPath) {
  const fs::path p = test::temp_dir("missing") / "nope.stl";
  expect_error([&] { load_mesh(p); }, ErrorKind::Io, {p.string()});
  expect_error([&] { load_mesh(p.parent_path() / "nope.3mf"); }, ErrorKind::Io, {"nope.3mf"});
}

TEST(LoadMesh, UnknownExtensionListsSupportedFormats) {
  const fs::path p = test::temp_dir("ext") / "model.step";
  write_bytes(p, "ISO-10303-21;");
  expect_error([&] { load_mesh(p); }, ErrorKind::BadInput, {p.string(), ".stl", ".obj", ".ply", ".3mf"});
}

// --max-triangles holds for every format, not only 3MF: the box's 12 triangles
// are refused under a limit of 11 (binary STL and PLY from their header counts,
// before anything is stored), and read under a limit of 12.
TEST(Readers, TriangleLimitAppliesToEveryFormat) {
  const fs::path dir = test::temp_dir("max-triangles");
  const TriangleMesh box = test::make_box(10, 10, 5);
  write_stl(box, dir / "box.stl");
  write_ply(box, dir / "box.ply");
  std::string obj, ascii = "solid box\n";
  for (const Vec3d& v : box.vertices) obj += "v " + std::to_string(v.x) + " " + std::to_string(v.y) + " " + std::to_string(v.z) + "\n";
  for (const Face& f : box.faces) {
    obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
    ascii += "facet normal 0 0 0\nouter loop\n";
    for (uint32_t v : f)
      ascii += "vertex " + std::to_string(box.vertices[v].x) + " " + std::to_string(box.vertices[v].y) + " " +
               std::to_string(box.vertices[v].z) + "\n";
    ascii += "endloop\nendfacet\n";
  }
  write_bytes(dir / "box.obj", obj);
  write_bytes(dir / "ascii.stl", ascii + "endsolid box\n");
  for (const char* name : {"box.stl", "ascii.stl", "box.obj", "box.ply"}) {
    MeshReadOptions opt;
    opt.max_triangles = 11;
    expect_error([&] { load_mesh(dir / name, opt); }, ErrorKind::BadInput,
                 {name, "more than the limit of 11 triangles", "--max-triangles"});
    opt.max_triangles = 12;
    EXPECT_EQ(load_mesh(dir / name, opt).faces.size(), 12u) << name;
  }
}

}  // namespace
}  // namespace curvy
