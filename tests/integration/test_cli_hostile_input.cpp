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

namespace {
// The command's result and how long it took, in seconds.
std::pair<Result, double> timed_cli(const std::string& args) {
  const auto t0 = std::chrono::steady_clock::now();
  Result r = curvy::test::run_cli(args);
  return {r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

std::string model(const std::string& file) { return (curvy::test::shared_models_dir() / file).string(); }
}  // namespace

// Settings in range that ran 900 s (castle, a 15 um pitch) and 1200 s / 6.7 GB
// (armadillo x120 at 0.02 mm layers) without finishing: refused at once, naming
// the estimate and the settings to change.
TEST(CliHostileInput, RunawayCurvyWorkIsRefusedAtOnce) {
  const fs::path dir = curvy::test::temp_dir("cli-hostile-work");
  const std::string out = " -o " + (dir / "o.gcode").string();
  for (const std::string& args :
       {"slice " + model("castle.stl") + out +
            " --set support.mode=curvy --set support.d_max=0.3 --set support.d_min_ratio=0.05"
            " --set quality.source=uniform --set quality.uniform_value=1",
        "slice " + model("armadillo.obj") + out +
            " --supports --set model.scale=120 --set model.up=y --set print.layer_height=0.02"
            " --set print.first_layer_height=0.02"}) {
    SCOPED_TRACE(args);
    const auto [r, secs] = timed_cli(args);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_LT(secs, 20.0);  // about 0.1 s alone; the machine may be busy
    EXPECT_NE(r.out.find("the curvy pattern would trace about "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("more than support.max_work = 5e+07; raise support.max_work"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "o.gcode"));
  }
}

// The castle at Q = 1 passes the estimate from the mesh under 300 000 points (about
// 225 000) but not the exact one from the support regions (about 348 000): the
// check before the pattern refuses it; raising support.max_work lets it through.
TEST(CliHostileInput, TheWorkBudgetIsCheckedOnTheSupportRegionsAndCanBeRaised) {
  const fs::path dir = curvy::test::temp_dir("cli-hostile-work");
  const std::string args = "slice " + model("castle.stl") + " -o " + (dir / "o.gcode").string() +
                           " --supports --set quality.source=uniform --set quality.uniform_value=1";
  const Result low = curvy::test::run_cli(args + " --set support.max_work=3e5");
  EXPECT_EQ(low.code, 1) << low.out;
  EXPECT_NE(low.out.find("support.max_work = 3e+05"), std::string::npos) << low.out;
  // The layers with support (219), not every layer of the model (250) as the mesh's estimate counts.
  EXPECT_NE(low.out.find("over 219 layers"), std::string::npos) << "not refused on the regions: " << low.out;
  const Result raised = curvy::test::run_cli(args + " --set support.max_work=1e6 -q");
  EXPECT_EQ(raised.code, 0) << raised.out;
}
