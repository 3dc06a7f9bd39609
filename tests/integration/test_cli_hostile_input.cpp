// Hostile input files at the command line: quality outside [0, 1], files named
// for another format, and settings in range that would make runaway work.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "curvy/io/mesh_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Result = curvy::test::CliResult;

/// An ASCII PLY of `m` with a per-vertex quality of `type` whose value is `q(i)`.
template <class Q>
void write_quality_ply(const curvy::TriangleMesh& m, const fs::path& p, const std::string& type, Q q) {
  std::ofstream out(p);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty " << type << " quality\nelement face "
      << m.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < m.vertices.size(); ++i)
    out << m.vertices[i].x << ' ' << m.vertices[i].y << ' ' << m.vertices[i].z << ' ' << q(i) << '\n';
  for (const auto& f : m.faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
}

}  // namespace

// Q of 7 used to be clamped to 1 silently; a byte Q is read as 0..255 and said so.
TEST(CliHostileInput, QualityOutsideZeroOneIsRefusedAndBytesAreSaidSo) {
  const fs::path dir = curvy::test::temp_dir("cli-hostile-q");
  const std::string box = (dir / "box.stl").string();
  curvy::write_stl(curvy::test::make_box(10, 10, 5), box);
  const curvy::TriangleMesh m = curvy::load_mesh(box);
  write_quality_ply(m, dir / "seven.ply", "float", [](size_t i) { return i == 3 ? 7.0 : 0.5; });
  const Result bad = curvy::test::run_cli("slice " + box + " --quality " + (dir / "seven.ply").string() + " -o " +
                                          (dir / "o.gcode").string());
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find("seven.ply', line 14: vertex 3 has quality 7, outside [0, 1]"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(dir / "o.gcode"));
  write_quality_ply(m, dir / "bytes.ply", "uchar", [](size_t i) { return i % 2 ? 200 : 10; });
  const Result ok = curvy::test::run_cli("slice " + box + " --quality " + (dir / "bytes.ply").string() + " -o " +
                                         (dir / "o.gcode").string() + " --supports");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("bytes.ply: the per-vertex quality is stored as bytes (uchar); read 0..255 as 0..1"),
            std::string::npos)
      << ok.out;
}

// An OBJ and a 3MF named .stl, and a gzipped STL, used to get "binary STL header says
// 774905904 triangles ... but the file has 220 bytes".
TEST(CliHostileInput, FilesAreIdentifiedByContentNotOnlyByName) {
  const fs::path dir = curvy::test::temp_dir("cli-hostile-sniff");
  const curvy::TriangleMesh box = curvy::test::make_box(10, 10, 5);
  {
    std::ofstream obj(dir / "box.stl");
    for (const auto& v : box.vertices) obj << "v " << v.x << ' ' << v.y << ' ' << v.z << '\n';
    for (const auto& f : box.faces) obj << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  }
  const std::string out = (dir / "o.gcode").string();
  const Result obj = curvy::test::run_cli("slice " + (dir / "box.stl").string() + " -o " + out);
  EXPECT_EQ(obj.code, 0) << obj.out;
  EXPECT_NE(obj.out.find("box.stl': this looks like an OBJ file named .stl; read it as such"), std::string::npos)
      << obj.out;
  curvy::write_stl(box, dir / "real.stl");
  ASSERT_EQ(std::system(("gzip -c " + (dir / "real.stl").string() + " > " + (dir / "gz.stl").string()).c_str()), 0);
  const Result gz = curvy::test::run_cli("slice " + (dir / "gz.stl").string() + " -o " + out + "2");
  EXPECT_EQ(gz.code, 1) << gz.out;
  EXPECT_NE(gz.out.find("this looks like a gzip-compressed file named .stl; curvy reads uncompressed files: "
                        "decompress it first"),
            std::string::npos)
      << gz.out;
}
