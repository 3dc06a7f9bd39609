// Issue 9, hostile input: the CLI must never lose user data (an output naming an
// input, a failed run, a device node, odd names) and must turn bad files into
// exit 1 with a clear message, never a crash or an internal error.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include <fstream>
#include <map>
#include <sstream>

#include "curvy/io/mesh_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Result = curvy::test::CliResult;
Result run(const std::string& args) { return curvy::test::run_cli(args); }


// Every regular file in `dir` (recursively) with its content.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (fs::is_symlink(e.symlink_status())) m[e.path().string()] = "-> " + fs::read_symlink(e.path()).string();
    else if (e.is_regular_file()) m[e.path().string()] = curvy::test::read_file(e.path());
  return m;
}

struct Folder {
  fs::path dir = curvy::test::temp_dir("cli-files");
  std::string box = (dir / "box.stl").string();
  Folder() { curvy::write_stl(curvy::test::make_box(10, 10, 5), box); }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

// A run that must fail with `code` and `message`, doing no work and changing no file.
void expect_refused(const Folder& f, const std::string& args, const std::string& message, int code = 1) {
  const auto before = snapshot(f.dir);
  const Result r = run(args);
  EXPECT_EQ(r.code, code) << args << "\n" << r.out;
  EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  EXPECT_EQ(r.out.find("slicing"), std::string::npos) << "no work before the check: " << args << "\n" << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << args << "\n" << r.out;
  EXPECT_EQ(snapshot(f.dir), before) << "files changed: " << args;
}

}  // namespace

TEST(CliFiles, OutputNamingAnInputIsRefused) {
  const Folder f;
  const std::string refuse = "refusing to overwrite the input";
  expect_refused(f, "slice " + f.box + " -o " + f.box, refuse);
  expect_refused(f, "slice " + f.box + " -o " + f / "./box.stl", refuse);
  fs::create_directories(f.dir / "sub");
  expect_refused(f, "slice " + f.box + " -o " + f / "sub/../box.stl", refuse);
  fs::create_symlink(f.box, f.dir / "link.gcode");
  expect_refused(f, "slice " + f.box + " -o " + f / "link.gcode", refuse);
  fs::create_hard_link(f.box, f.dir / "hard.gcode");
  expect_refused(f, "slice " + f.box + " -o " + f / "hard.gcode", refuse);
  expect_refused(f, "slice " + f.box + " -o " + f / "o.gcode" + " --stats " + f.box, refuse);
  expect_refused(f, "slice " + f.box + " -o " + f / "o.gcode" + " --stats " + f / "./link.gcode", refuse);
  std::ofstream(f.dir / "c.json") << "{\"print\": {\"perimeters\": 3}}\n";
  expect_refused(f, "slice " + f.box + " --config " + f / "c.json" + " -o " + f / "c.json", refuse);
  std::ofstream(f.dir / "q.ply") << "not read before the check\n";
  expect_refused(f, "slice " + f.box + " --quality " + f / "q.ply" + " -o " + f / "q.ply", refuse);
  // Two outputs of one run.
  expect_refused(f, "slice " + f.box + " -o " + f / "o.gcode" + " --stats " + f / "./o.gcode",
                 "is the same file as -o");
  // Every command that writes.
  expect_refused(f, "place " + f.box + " -o " + f.box, refuse);
  expect_refused(f, "place " + f.box + " -o " + f / "o.stl --config " + f / "o.stl", refuse);
  expect_refused(f, "orient " + f.box + " -o " + f / "./box.stl", refuse);
  expect_refused(f, "orient " + f.box + " --report " + f.box, refuse);
  expect_refused(f, "orient " + f.box + " --report " + f / "r.json -o " + f / "r.json", "the same file as --report");
  expect_refused(f, "render " + f.box + " --quality " + f / "q.png -o " + f / "q.png", refuse);
  curvy::write_ply(curvy::test::make_box(10, 10, 5), f / "box.ply");
  expect_refused(f, "saliency " + f / "box.ply" + " -o " + f / "box.ply", refuse);
  std::ofstream(f.dir / "p.svg") << "G1 X1 Y1\n";
  expect_refused(f, "preview " + f / "p.svg" + " --layer 0 -o " + f / "p.svg", refuse);
}

// -o naming a symlink to an unrelated file replaces the link, never the file it
// points to (which may belong to anything); a dangling link is replaced too.
TEST(CliFiles, OutputThroughASymlinkReplacesTheLinkNotItsTarget) {
  const Folder f;
  std::ofstream(f.dir / "unrelated.txt") << "keep me";
  fs::create_symlink(f.dir / "unrelated.txt", f.dir / "o.gcode");
  fs::create_symlink(f.dir / "missing.txt", f.dir / "dangling.stl");
  const auto r = curvy::test::run_cli("slice " + f.box + " -o " + f / "o.gcode");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(curvy::test::read_file(f.dir / "unrelated.txt"), "keep me");
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(f.dir / "o.gcode")));
  EXPECT_NE(curvy::test::read_file(f.dir / "o.gcode").find(";LAYER_CHANGE"), std::string::npos);
  const auto p = curvy::test::run_cli("place " + f.box + " -o " + f / "dangling.stl");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(f.dir / "dangling.stl")));
  EXPECT_FALSE(fs::exists(f.dir / "missing.txt"));
  EXPECT_GT(fs::file_size(f.dir / "dangling.stl"), 84u);
}

TEST(CliFiles, AFailedRunLeavesEveryExistingOutputUntouched) {
  const Folder f;
  std::ofstream(f.dir / "o.gcode") << "previous";
  expect_refused(f, "slice " + f.box + " -o " + f / "o.gcode" + " --stats /nonexistent-folder/s.json",
                 "does not exist");
  EXPECT_EQ(curvy::test::read_file(f.dir / "o.gcode"), "previous");
  // A run that succeeds writes both.
  const Result ok = run("slice " + f.box + " -o " + f / "o.gcode" + " --stats " + f / "s.json");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(curvy::test::read_file(f.dir / "o.gcode"), "previous");
  EXPECT_TRUE(fs::exists(f.dir / "s.json"));
  for (const auto& e : fs::directory_iterator(f.dir))
    EXPECT_EQ(e.path().extension() == ".tmp", false) << "temporary left: " << e.path();
}

TEST(CliFiles, OutputsThatAreNotRegularFilesAreRefused) {
  const Folder f;
  for (const std::string& o : {std::string("/dev/null"), f / "sub"}) {
    fs::create_directories(f.dir / "sub");
    expect_refused(f, "slice " + f.box + " -o " + o, "not a regular file");
    const Result r = run("slice " + f.box + " -o " + f / "o.gcode --stats " + o);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("not a regular file"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("writable"), std::string::npos) << "does not blame permissions: " << r.out;
    EXPECT_EQ(r.out.find("permission"), std::string::npos) << "does not blame permissions: " << r.out;
  }
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  ASSERT_EQ(::mkfifo((f.dir / "fifo.gcode").c_str(), 0600), 0);
  expect_refused(f, "slice " + f.box + " -o " + f / "fifo.gcode", "a named pipe, not a regular file");
  EXPECT_TRUE(fs::is_fifo(f.dir / "fifo.gcode"));
}

TEST(CliFiles, LongNamesWorkAndEmptyNamesFailFirst) {
  const Folder f;
  const std::string name = std::string(234, 'a') + ".gcode";  // 240 bytes: valid on every common file system
  const Result r = run("slice " + f.box + " -o " + f / name + " --stats " + f / (std::string(235, 's') + ".json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(curvy::test::read_file(f.dir / name).find("G1"), std::string::npos);
  expect_refused(f, "slice " + f.box + " -o ''", "empty");
  expect_refused(f, "slice " + f.box + " -o " + f / "o.gcode --stats ''", "empty");
  expect_refused(f, "place " + f.box + " -o ''", "empty");
  expect_refused(f, "orient " + f.box + " --report ''", "empty");
  expect_refused(f, "slice " + f.box + " -o " + f / (std::string(300, 'b') + ".gcode"), "255");
}

TEST(CliFiles, DirectoriesAsInputsAreAClearError) {
  const Folder f;
  fs::create_directories(f.dir / "d.gcode");
  fs::create_directories(f.dir / "d.stl");
  fs::create_directories(f.dir / "d.3mf");
  fs::create_directories(f.dir / "d.json");
  const std::string dir = " is a directory";
  expect_refused(f, "analyze " + f / "d.gcode", dir);
  expect_refused(f, "preview " + f / "d.gcode --layer 0 -o " + f / "p.png", dir);
  expect_refused(f, "slice " + f / "d.stl -o " + f / "o.gcode", dir);
  expect_refused(f, "slice " + f / "d.3mf -o " + f / "o.gcode", dir);
  expect_refused(f, "slice " + f.box + " --quality " + f / "d.stl -o " + f / "o.gcode", dir);
  expect_refused(f, "slice " + f.box + " --config " + f / "d.json -o " + f / "o.gcode", dir);
  expect_refused(f, "config --json --config " + f / "d.json", dir);
  expect_refused(f, "config --json --profile " + f / "d.json", dir);
  expect_refused(f, "place " + f / "d.3mf -o " + f / "o.stl", dir);
  expect_refused(f, "saliency " + f / "d.stl -o " + f / "o.ply", dir);
  expect_refused(f, "orient " + f / "d.stl", dir);
  expect_refused(f, "render " + f / "d.stl -o " + f / "o.png", dir);
}

TEST(CliFiles, SettingsFilesThatAreNotSmallRegularFiles) {
  const Folder f;
  expect_refused(f, "config --json --config /dev/zero", "not a regular file");
  expect_refused(f, "config --json --config /dev/urandom", "not a regular file");
  {
    std::ofstream big(f.dir / "big.json");
    big << "{\"print\": {\"name\": \"" << std::string(17u << 20, 'x') << "\"}}";
  }
  expect_refused(f, "config --json --config " + f / "big.json", "16 MiB");
}

TEST(CliFiles, HostileSettingsJson) {
  const Folder f;
  std::ofstream(f.dir / "deep.json") << std::string(100000, '[') << std::string(100000, ']');
  expect_refused(f, "config --json --config " + f / "deep.json", "nested deeper than 64 levels");
  {
    std::ofstream o(f.dir / "deep_obj.json");
    for (int i = 0; i < 100000; ++i) o << "{\"a\":";
    o << "1";
    for (int i = 0; i < 100000; ++i) o << "}";
  }
  expect_refused(f, "config --json --config " + f / "deep_obj.json", "nested deeper than 64 levels");
  std::ofstream(f.dir / "big_number.json") << "{\"print\": {\"layer_height\": 1e999}}";
  expect_refused(f, "slice " + f.box + " -o " + f / "o.gcode --config " + f / "big_number.json", "print.layer_height");
  expect_refused(f, "config --json --config " + f / "big_number.json", "out of range");
  std::ofstream(f.dir / "flat_number.json") << "{\"print.infill_density\": -1e999}";
  expect_refused(f, "config --json --config " + f / "flat_number.json", "print.infill_density");
  // Nesting within the limit still works as before.
  std::ofstream(f.dir / "ok.json") << "{\"print\": {\"perimeters\": 4}}";
  const Result ok = run("config --json --config " + f / "ok.json");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

TEST(CliFiles, HugeBadValuesAreCutInMessages) {
  const Folder f;
  {
    std::ofstream o(f.dir / "array.json");
    o << "{\"model\": {\"rotate_deg\": [";
    for (int i = 0; i < 200000; ++i) o << (i ? "," : "") << "1.5";
    o << "]}}";
  }
  {
    std::ofstream o(f.dir / "enum.json");
    o << "{\"support\": {\"mode\": \"" << std::string(1u << 20, 'x') << "\"}}";
  }
  {
    std::ofstream o(f.dir / "key.json");
    o << "{\"print\": {\"" << std::string(1u << 20, 'k') << "\": 1}}";
  }
  for (const char* file : {"array.json", "enum.json", "key.json"}) {
    const Result r = run("config --json --config " + f / file);
    EXPECT_EQ(r.code, 1) << file;
    EXPECT_LT(r.out.size(), 1000u) << file << ": " << r.out.substr(0, 300);
    EXPECT_NE(r.out.find("characters)"), std::string::npos) << file << ": " << r.out.substr(0, 300);
  }
  const Result r = run("config --json --set " + std::string(100000, 'a'));
  EXPECT_EQ(r.code, 1);
  EXPECT_LT(r.out.size(), 1000u) << r.out.substr(0, 300);
}

TEST(CliFiles, ExtremeCoordinatesGiveUsableAdvice) {
  const Folder f;
  auto tetra = [&](const std::string& name, const char* big) {
    std::ofstream o(f.dir / name);
    o << "v 0 0 0\nv " << big << " 0 0\nv 0 " << big << " 0\nv 0 0 " << big << "\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    return f / name;
  };
  {  // 1e20 mm: no scale >= 1e-6 fits; never "model.scale=0", never 20 digits
    const Result r = run("place " + tetra("far.obj", "1e20") + " -o " + f / "o.stl");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(r.out.find("model.scale=0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1e+20 mm in X"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("units"), std::string::npos) << r.out;
  }
  {  // 1e308: the size overflows
    const Result r = run("place " + tetra("huge.obj", "1e308") + " -o " + f / "o.stl --set model.scale=10");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("overflow"), std::string::npos) << r.out;
  }
  {  // a huge angle is taken modulo 360
    const Result r = run("place " + f.box + " -o " + f / "o.stl --set model.rotate_deg=[1e308,0,0]");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  }
  {  // a suggestion that needs more than 3 decimals is not rounded to 0
    const Result r = run("place " + tetra("big.obj", "1e7") + " -o " + f / "o.stl");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("model.scale=2.2e-05"), std::string::npos) << r.out;
  }
}

TEST(CliFiles, FloatOptionsRejectNanAndInfinity) {
  const Folder f;
  std::ofstream(f.dir / "g.gcode") << "G1 X1 Y1\n";
  for (const char* v : {"nan", "NaN", "inf", "-inf", "infinity", "1e999"})
    for (const char* opt : {"--d-max", "--inside-tolerance", "--carry-window", "--filament-diameter"}) {
      const Result r = run("analyze " + f / "g.gcode " + opt + " " + v);
      EXPECT_EQ(r.code, 1) << opt << " " << v << ": " << r.out;
      EXPECT_NE(r.out.find(opt), std::string::npos) << opt << " " << v << ": " << r.out;
    }
}

TEST(CliFiles, InputWithoutMovesIsNotGcode) {
  const Folder f;
  {
    std::ofstream r(f.dir / "random.bin", std::ios::binary);
    unsigned x = 12345;
    for (int i = 0; i < 100000; ++i) {
      x = x * 1103515245u + 12345u;
      r.put(char(x >> 24));
    }
  }
  std::ofstream(f.dir / "empty.gcode") << "";
  std::ofstream(f.dir / "comments.gcode") << "; just a comment\nM104 S200\n";
  for (const std::string& in : {f.box, f / "random.bin", f / "empty.gcode", f / "comments.gcode"}) {
    const Result r = run("analyze " + in);
    EXPECT_EQ(r.code, 1) << in << ": " << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
    if (in != f / "random.bin") {  // random bytes may also fail earlier, on a line that looks like a command
      EXPECT_NE(r.out.find("not G-code"), std::string::npos) << in << ": " << r.out;
    }
  }
  expect_refused(f, "preview " + f.box + " --layer 0 -o " + f / "p.png", "not G-code");
}

// A signal at any moment of a run, SIGKILL included, leaves either the old
// output or the whole new one, and no temporary: nameless ones vanish with the
// process, named ones are removed by the handlers or, after a SIGKILL in the
// instant of the renames, by the next run in the folder.
TEST(CliFiles, ASignalAtAnyMomentLeavesNoTemporary) {
  const Folder f;
  const std::string model = (curvy::test::data_dir() / "models" / "gazebo.stl").string();
  const fs::path ref = f.dir / "ref.gcode";
  const std::string args = " --set print.layer_height=0.1 --set print.first_layer_height=0.1 -q";
  ASSERT_EQ(run("slice " + model + " -o " + ref.string() + args).code, 0);
  const std::string whole = curvy::test::read_file(ref);
  const std::string cli = curvy::test::cli_path().string();
  int n = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGKILL})
    for (int delay_us : {2000, 30000, 80000}) {
      const fs::path out = f.dir / ("o" + std::to_string(n++) + ".gcode");
      const pid_t pid = ::fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        const int null_fd = ::open("/dev/null", O_WRONLY);
        ::dup2(null_fd, 1);
        ::dup2(null_fd, 2);
        ::execl(cli.c_str(), "curvy", "slice", model.c_str(), "-o", out.string().c_str(), "--set",
                "print.layer_height=0.1", "--set", "print.first_layer_height=0.1", static_cast<char*>(nullptr));
        ::_exit(127);
      }
      ::usleep(useconds_t(delay_us));
      ::kill(pid, sig);
      int status = 0;
      ASSERT_EQ(::waitpid(pid, &status, 0), pid);
      if (WIFSIGNALED(status)) {
        EXPECT_EQ(WTERMSIG(status), sig);
      }
      if (fs::exists(out)) {
        EXPECT_EQ(curvy::test::read_file(out), whole) << "half a file after signal " << sig;
      }
    }
  ASSERT_EQ(run("slice " + f.box + " -o " + f / "last.gcode -q").code, 0);  // sweeps stale temporaries
  for (const auto& e : fs::directory_iterator(f.dir))
    EXPECT_EQ(e.path().filename().string().rfind(".curvy-", 0), std::string::npos) << "left " << e.path();
}
