// Files named for another format are read by what their content shows, with a
// note that says so; a gzip file is refused with how to decompress it; a
// binary STL whose header happens to start like another format stays an STL.
#include <gtest/gtest.h>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "io_samples.hpp"
#include "io_test_util.hpp"
#include "test_support.hpp"

namespace curvy {
namespace test {
void write_test_3mf(const std::filesystem::path& path);  // test_3mf.cpp: three 10 mm cubes
}  // namespace test

namespace {

namespace fs = std::filesystem;
using test::write_bytes;
using namespace test::samples;

std::string cube_obj() {
  std::string s = "# a unit cube\no cube\n";
  for (uint32_t i = 0; i < 8; ++i) {
    const Vec3d c = corner(i);
    s += "v " + std::to_string(c.x) + " " + std::to_string(c.y) + " " + std::to_string(c.z) + "\n";
  }
  for (const auto& q : kQuads)
    s += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " + std::to_string(q[2] + 1) + " " +
         std::to_string(q[3] + 1) + "\n";
  return s;
}

struct Read {
  TriangleMesh mesh;
  std::vector<std::string> notes;
};

Read read(const fs::path& p) {
  Read r;
  MeshReadOptions ro;
  ro.notes = &r.notes;
  r.mesh = load_mesh(p, ro);
  return r;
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

void expect_note(const Read& r, const std::string& text) {
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find(text), std::string::npos) << r.notes[0];
}

// Used to be "binary STL header says 774905904 triangles ... but the file has 220 bytes".
TEST(Sniff, AnObjNamedStlIsReadAsObjAndSaidSo) {
  const fs::path p = test::temp_dir("sniff") / "cube.stl";
  write_bytes(p, cube_obj());
  const Read r = read(p);
  EXPECT_EQ(r.mesh.faces.size(), 12u);
  EXPECT_EQ(r.mesh.vertices.size(), 8u);
  expect_note(r, "this looks like an OBJ file named .stl; read it as such");
}

TEST(Sniff, A3mfNamedStlIsReadAs3mfAndSaidSo) {
  const fs::path p = test::temp_dir("sniff") / "cubes.stl";
  test::write_test_3mf(p);
  const Read r = read(p);
  EXPECT_EQ(r.mesh.faces.size(), 36u);
  expect_note(r, "this looks like a 3MF (zip) file named .stl");
}

// Used to be "the OBJ file contains no faces".
TEST(Sniff, AnStlNamedObjIsReadAsStlAndSaidSo) {
  const fs::path ascii = test::temp_dir("sniff") / "ascii.obj";
  write_bytes(ascii, cube_triangles_ascii_stl());
  const Read a = read(ascii);
  EXPECT_EQ(a.mesh.faces.size(), 12u);
  expect_note(a, "this looks like an ASCII STL file named .obj");
  const fs::path binary = test::temp_dir("sniff") / "binary.obj";
  write_bytes(binary, cube_binary_stl("made by the test"));
  const Read b = read(binary);
  EXPECT_EQ(b.mesh.faces.size(), 12u);
  expect_note(b, "this looks like a binary STL file named .obj");
}

TEST(Sniff, APlyNamedObjAndAnObjWithoutExtensionAreRead) {
  const fs::path ply = test::temp_dir("sniff") / "cube.obj";
  write_bytes(ply, cube_ply("binary_little_endian"));
  const Read a = read(ply);
  EXPECT_EQ(a.mesh.faces.size(), 12u);
  EXPECT_EQ(a.mesh.quality.size(), 8u);
  expect_note(a, "this looks like a PLY file named .obj");
  const fs::path bare = test::temp_dir("sniff") / "cube";
  write_bytes(bare, cube_obj());
  expect_note(read(bare), "this looks like an OBJ file named without an extension");
}

// A gzipped STL used to be read as a binary STL of 774905904 triangles.
TEST(Sniff, AGzipFileIsRefusedWithHowToDecompressIt) {
  const fs::path p = test::temp_dir("sniff") / "cube.stl";
  write_bytes(p, std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", 10) + std::string(200, 'x'));
  const std::string e = error_of(p);
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("this looks like a gzip-compressed file named .stl"), std::string::npos) << e;
  EXPECT_NE(e.find("decompress it first"), std::string::npos) << e;
}

// Any 80 bytes may start a binary STL; its size fits its count, so the name holds.
TEST(Sniff, ABinaryStlWhoseHeaderStartsLikeAnotherFormatStaysAnStl) {
  for (const std::string header : {"solid cube", "ply", "PK\x03\x04", "v 1 2 3", "\x1f\x8b"}) {
    SCOPED_TRACE(header);
    const fs::path p = test::temp_dir("sniff") / "cube.stl";
    std::string s = cube_binary_stl("");
    std::copy(header.begin(), header.end(), s.begin());
    if (header == "ply" || header == "v 1 2 3") s[header.size()] = '\n';
    write_bytes(p, s);
    const Read r = read(p);
    EXPECT_EQ(r.mesh.faces.size(), 12u);
    EXPECT_TRUE(r.notes.empty()) << r.notes.front();
  }
}

// A file of no plain format keeps its name's reader and that reader's message.
TEST(Sniff, TextOfNoKnownFormatKeepsTheExtensionsReader) {
  const fs::path p = test::temp_dir("sniff") / "notes.obj";
  write_bytes(p, "hello\nthis is not a mesh\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("OBJ"), std::string::npos) << e;
  EXPECT_EQ(e.find("looks like"), std::string::npos) << e;
  const fs::path q = test::temp_dir("sniff") / "notes.txt";
  write_bytes(q, "hello\n");
  EXPECT_NE(error_of(q).find("unknown extension '.txt'"), std::string::npos);
}

// When the sniffed reader fails, its message says why that reader was chosen.
TEST(Sniff, AFailureOfTheSniffedReaderSaysWhyItWasChosen) {
  const fs::path p = test::temp_dir("sniff") / "broken.stl";
  write_bytes(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("face 0 refers to vertex 9"), std::string::npos) << e;
  EXPECT_NE(e.find("(this looks like an OBJ file named .stl, so it was read as one)"), std::string::npos) << e;
}

}  // namespace
}  // namespace curvy
