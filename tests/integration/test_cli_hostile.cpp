// The second hostile round: nothing lost, nothing hijacked. Scratch files that
// cannot be planted, lost standard output reported, a closed stderr that does
// not kill a job, and no folder left by a failed run.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "curvy/gcode/reader.hpp"
#include "curvy/io/mesh_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Result = curvy::test::CliResult;

// Runs a shell command line (its stdout and stderr as the line itself redirects them).
Result shell(const std::string& cmd) { return curvy::test::run_command(cmd); }

std::string cli() { return curvy::test::cli_path().string(); }

struct Folder {
  fs::path dir = curvy::test::temp_dir("cli-hostile");
  std::string box = (dir / "box.stl").string();
  Folder() { curvy::write_stl(curvy::test::make_box(10, 10, 5), box); }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
  // A small G-code with supports (the T shape's bar overhangs).
  std::string gcode() const {
    const std::string t = (dir / "t.stl").string(), g = (dir / "t.gcode").string();
    curvy::write_stl(curvy::test::make_t_shape(), t);
    const auto r = curvy::test::run_cli("slice " + t + " -o " + g + " --supports -q");
    EXPECT_EQ(r.code, 0) << r.out;
    return g;
  }
};

}  // namespace

// The old scratch file had a predictable name in TMPDIR and followed symlinks:
// a link planted there had the JSON written into whatever it pointed to.
TEST(CliHostile, AnalyzeScratchFileCannotBePlanted) {
  const Folder f;
  const std::string g = f.gcode();
  const fs::path tmp = f.dir / "tmpdir";
  fs::create_directories(tmp);
  std::ofstream(f.dir / "victim.txt") << "keep me";
  const Result r = shell("TMPDIR=" + tmp.string() + " sh -c 'ln -s " + f / "victim.txt" + " " + tmp.string() +
                         "/curvy-analyze-rows.$$; exec " + cli() + " analyze --json " + g + " -q' 2>&1");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"layers\""), std::string::npos) << r.out.substr(0, 400);
  EXPECT_EQ(curvy::test::read_file(f.dir / "victim.txt"), "keep me");
  size_t left = 0;
  for (const auto& e : fs::directory_iterator(tmp)) left += fs::is_symlink(e.symlink_status()) ? 0 : 1;
  EXPECT_EQ(left, 0u) << "the scratch file is left in TMPDIR";
}

// Output that never arrives (a full disk, a closed stdout) is a failed run with a
// message, and with stdout closed the JSON must not go into a scratch file.
TEST(CliHostile, LostStandardOutputIsAnError) {
  const Folder f;
  const std::string g = f.gcode();
  for (const std::string& args : {"analyze -q " + g, "analyze -q --json " + g, "analyze -q --layers " + g,
                                  std::string("config --json"), std::string("config --dump")}) {
    for (const std::string& lose : {std::string(">/dev/full"), std::string(">&-")}) {
      const Result r = shell(cli() + " " + args + " 2>&1 " + lose);
      EXPECT_EQ(r.code, 1) << args << " " << lose << "\n" << r.out;
      EXPECT_NE(r.out.find("cannot write to standard output"), std::string::npos) << args << " " << lose << "\n"
                                                                                << r.out;
    }
  }
}

// `curvy slice ... 2>&1 | head -1`: the job ends normally, with its G-code, when
// the progress stream is closed (SIGPIPE is ignored; EPIPE ends the progress lines).
TEST(CliHostile, AClosedProgressStreamDoesNotStopTheJob) {
  const Folder f;
  const std::string out = f / "o.gcode";
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const std::string exe = cli();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGPIPE, SIG_DFL);  // as a shell starts it
    ::close(pipe_fds[0]);        // the reader is gone before the first progress line
    ::dup2(pipe_fds[1], 2);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 1);
    ::execl(exe.c_str(), "curvy", "slice", f.box.c_str(), "-o", out.c_str(), "--supports",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(curvy::test::read_file(out).find(";LAYER_CHANGE"), std::string::npos);
}

// A --debug-dir folder that the run made is not left behind, empty, when it fails.
TEST(CliHostile, AFailedRunRemovesTheDebugFolderItMade) {
  const Folder f;
  std::ofstream(f.dir / "bad.stl") << "solid x\nfacet normal 0 0 1\nnot an stl\n";
  const Result r = curvy::test::run_cli("slice " + f / "bad.stl" + " -o " + f / "o.gcode" +
                                        " --supports --debug-layers 3 --debug-dir " + f / "dbg/deeper");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_FALSE(fs::exists(f.dir / "dbg")) << r.out;
  // A folder that existed before stays.
  fs::create_directories(f.dir / "mine");
  const Result r2 = curvy::test::run_cli("slice " + f / "bad.stl" + " -o " + f / "o.gcode" +
                                         " --supports --debug-layers 3 --debug-dir " + f / "mine");
  EXPECT_EQ(r2.code, 1) << r2.out;
  EXPECT_TRUE(fs::is_directory(f.dir / "mine"));
}

namespace {
// Points of the extruding moves of the object layers between z0 and z1 that lie wholly inside
// the square of half-size `r` around the centre of those layers' extrusions
// (sampled every 0.2 mm along each move): how much is printed there.
size_t moves_in_centre(const curvy::ParsedGcode& g, double z0, double z1, double r) {
  curvy::BBox3d box;
  for (const auto& m : g.moves)
    if (m.extrudes() && m.to.z > z0 && m.to.z < z1) box.add(m.to);
  const curvy::Vec3d c = box.center();
  size_t n = 0;
  auto in = [&](const curvy::Vec3d& p) { return std::abs(p.x - c.x) < r && std::abs(p.y - c.y) < r; };
  for (const auto& m : g.moves)
    if (m.extrudes() && m.to.z > z0 && m.to.z < z1) {
      const int steps = 1 + int(m.xy_length() / 0.2);
      for (int i = 0; i <= steps; ++i) n += in(m.from + (m.to - m.from) * (double(i) / steps)) ? 1 : 0;
    }
  return n;
}
}  // namespace

// A 20 mm cube with an inward-facing 10 mm inner shell is hollow: the G-code is
// not the solid cube's, and nothing is extruded inside the cavity.
TEST(CliHostile, AHollowCubeKeepsItsCavity) {
  const Folder f;
  curvy::TriangleMesh inner = curvy::test::make_box(10, 10, 10, {5, 5, 5});
  for (auto& t : inner.faces) std::swap(t[1], t[2]);
  curvy::write_stl(curvy::test::merge({curvy::test::make_box(20, 20, 20), inner}), f / "hollow.stl");
  curvy::write_stl(curvy::test::make_box(20, 20, 20), f / "solid.stl");
  for (const char* m : {"hollow", "solid"}) {
    const Result r = curvy::test::run_cli("slice " + f / (std::string(m) + ".stl") + " -o " + f / (std::string(m) + ".gcode") + " -q");
    ASSERT_EQ(r.code, 0) << r.out;
  }
  EXPECT_NE(curvy::test::read_file(f.dir / "hollow.gcode"), curvy::test::read_file(f.dir / "solid.gcode"));
  const auto hollow = curvy::parse_gcode_file(f.dir / "hollow.gcode");
  const auto solid = curvy::parse_gcode_file(f.dir / "solid.gcode");
  EXPECT_GT(moves_in_centre(solid, 7, 13, 3), 0u) << "the solid cube's infill";
  EXPECT_EQ(moves_in_centre(hollow, 7, 13, 3), 0u) << "extruded inside the cavity";
}

// Control characters from the command line or a file never reach the terminal
// raw: an ESC[31m inside a --set key, an option or a file name is shown as \x1b.
TEST(CliHostile, ControlCharactersInMessagesAreEscaped) {
  const Folder f;
  const std::string esc = "\x1b[31m";
  std::ofstream(f.dir / ("bad" + esc + ".stl")) << "solid x\n" << esc << "facet\n";
  for (const std::string& args :
       {"slice " + f.box + " -o " + f / "o.gcode --set 'pr" + esc + "int.x=1'",
        "slice " + f.box + " -o " + f / "o.gcode --se" + esc, "slice '" + f / ("bad" + esc + ".stl") + "' -o " + f / "o.gcode",
        "slice " + f.box + " -o " + f / "o.gcode --set 'print.layer_height=" + esc + "'"}) {
    const Result r = curvy::test::run_cli(args);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "raw ESC in: " << r.out;
    EXPECT_NE(r.out.find("\\x1b[31m"), std::string::npos) << r.out;
  }
}

// Everything extruded must lie on the bed: a skirt 100 mm from a centred 30 mm
// plate runs off a 220 mm bed, so the run fails with a message and writes nothing.
TEST(CliHostile, ASkirtOffTheBedIsRefused) {
  const Folder f;
  curvy::write_stl(curvy::test::make_box(30, 30, 2), f / "plate.stl");
  const Result off = curvy::test::run_cli("slice " + f / "plate.stl" + " -o " + f / "o.gcode" +
                                          " -q --set print.skirt_loops=2 --set print.skirt_distance=100");
  EXPECT_EQ(off.code, 1) << off.out;
  EXPECT_NE(off.out.find("beyond the 220 x 220 mm bed"), std::string::npos) << off.out;
  EXPECT_NE(off.out.find("print.skirt_distance"), std::string::npos) << off.out;
  EXPECT_FALSE(fs::exists(f.dir / "o.gcode"));
  const Result near = curvy::test::run_cli("slice " + f / "plate.stl" + " -o " + f / "o.gcode" +
                                           " -q --set print.skirt_loops=2 --set print.skirt_distance=3");
  EXPECT_EQ(near.code, 0) << near.out;
}
