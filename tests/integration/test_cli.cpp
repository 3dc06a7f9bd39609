// The CLI as a user meets it: help on every command, exit codes, clear errors,
// no half-written outputs, the stats file.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvy/io/mesh_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Result = curvy::test::CliResult;
Result run(const std::string& args) { return curvy::test::run_cli(args); }


std::string model(const std::string& name) { return (curvy::test::data_dir() / "models" / name).string(); }

}  // namespace

TEST(Cli, HelpOnEveryCommand) {
  for (const char* c : {"--help", "slice --help", "config --help", "place --help"}) {
    const Result r = run(c);
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c << ": " << r.out;
  }
  EXPECT_EQ(run("").code, 1);
}

TEST(Cli, SliceWritesGcodeAndStats) {
  const auto dir = curvy::test::temp_dir("cli");
  const Result r = run("slice " + model("gazebo.stl") + " -o " + (dir / "g.gcode").string() + " --stats " +
                       (dir / "s.json").string() + " --set print.layer_height=0.3 --set print.first_layer_height=0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(curvy::test::read_file(dir / "s.json"));
  for (const char* k : {"layers", "filament_mm", "filament_g", "print_time_s", "extrusion_mm_by_type", "timings_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["layers"].get<int>(), 133);  // 40 mm at 0.3 mm: mids 0.15 .. 39.75
  EXPECT_GT(j["filament_mm"].get<double>(), 100);
  EXPECT_GT(j["extrusion_mm_by_type"]["External perimeter"].get<double>(), 0);
  EXPECT_NE(curvy::test::read_file(dir / "g.gcode").find(";TYPE:External perimeter"), std::string::npos);
}

TEST(Cli, BadInputIsExitOneWithAClearMessageAndNoOutput) {
  const auto dir = curvy::test::temp_dir("cli-bad");
  const fs::path out = dir / "o.gcode";
  {
    const Result r = run("slice /nonexistent/model.stl -o " + out.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("/nonexistent/model.stl"), std::string::npos) << r.out;
  }
  {
    std::ofstream(dir / "broken.stl") << "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 zero\n";
    const Result r = run("slice " + (dir / "broken.stl").string() + " -o " + out.string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("broken.stl"), std::string::npos) << r.out;
  }
  {
    const Result r = run("slice " + model("gazebo.stl") + " -o " + out.string() + " --set print.infill_density=2");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("print.infill_density"), std::string::npos) << r.out;
  }
  {
    const Result r = run("slice " + model("gazebo.stl") + " -o " + out.string() + " --set model.scale=10");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("model.scale"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(out)) << "nothing written on failure";
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension(), ".stl") << e.path();
}

// A 3MF that declares more model data than --max-triangles allows is refused unread:
// exit 1, the limit and how to raise it named, no output.
TEST(Cli, ThreeMfAboveTheTriangleLimitIsRefused) {
  const auto dir = curvy::test::temp_dir("cli");
  curvy::test::write_declared_size_zip(dir / "bomb.3mf", 4000000000u);
  for (const std::string cmd : {"slice", "place"}) {
    const std::string out = (dir / (cmd == "slice" ? "o.gcode" : "o.stl")).string();
    const Result r = run(cmd + " " + (dir / "bomb.3mf").string() + " --max-triangles 1000000 -o " + out);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("limit of 1000000 triangles"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--max-triangles"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
  const Result s = run("saliency " + (dir / "bomb.3mf").string() + " --max-triangles 1000000 -o " +
                       (dir / "q.ply").string());
  EXPECT_EQ(s.code, 1) << s.out;
  EXPECT_NE(s.out.find("not unpacked"), std::string::npos) << s.out;
}

TEST(Cli, MissingOutputFolderFailsBeforeSlicing) {
  const Result r = run("slice " + model("gazebo.stl") + " -o /nonexistent-folder/o.gcode");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("slicing"), std::string::npos) << "no work before the check: " << r.out;
}

TEST(Cli, FailureKeepsThePreviousOutput) {
  const auto dir = curvy::test::temp_dir("cli-keep");
  const fs::path out = dir / "o.gcode";
  std::ofstream(out) << "previous";
  const Result r = run("slice " + model("gazebo.stl") + " -o " + out.string() + " --set print.perimetres=3");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("did you mean 'print.perimeters'"), std::string::npos) << r.out;
  EXPECT_EQ(curvy::test::read_file(out), "previous");
}

TEST(Cli, ConfigDumpListsKeysAndJsonRoundTrips) {
  const Result d = run("config --dump");
  ASSERT_EQ(d.code, 0);
  for (const char* k : {"printer.bed_x", "print.infill_angle_deg", "model.up", "support.mode"})
    EXPECT_NE(d.out.find(k), std::string::npos) << k;
  const auto dir = curvy::test::temp_dir("cli-cfg");
  const Result j = run("config --json --set print.perimeters=5");
  ASSERT_EQ(j.code, 0);
  std::ofstream(dir / "c.json") << j.out;
  const Result again = run("config --json --config " + (dir / "c.json").string());
  EXPECT_EQ(again.out, j.out);
  EXPECT_NE(j.out.find("\"perimeters\": 5"), std::string::npos);
}

TEST(Cli, ProfilesByName) {
  const Result r = run("config --json --profile prusa_mk3s");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"bed_x\": 250"), std::string::npos);
  const Result bad = run("config --profile no_such_printer");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("generic_marlin_220"), std::string::npos) << bad.out;
}

TEST(Cli, SliceWithAMatchingQualityFile) {
  const auto dir = curvy::test::temp_dir("cli-quality");
  const std::string t = (dir / "t.stl").string(), q = (dir / "q.ply").string();
  curvy::write_stl(curvy::test::make_t_shape(), t);
  ASSERT_EQ(run("saliency " + t + " -o " + q).code, 0);
  // Matched in the model's own coordinates, so scaling and orienting afterwards are fine.
  const Result r = run("slice " + t + " --quality " + q + " -o " + (dir / "t.gcode").string() + " --stats " +
                       (dir / "s.json").string() + " --set model.scale=1.5 --set orient.mode=auto");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("quality from file " + q), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(curvy::test::read_file(dir / "s.json"));
  EXPECT_EQ(j["quality_source"], "file " + q);
  EXPECT_GT(j["layers"].get<int>(), 0);
}

TEST(Cli, SliceWithAMismatchedQualityFileIsExitOne) {
  const auto dir = curvy::test::temp_dir("cli-quality-bad");
  const std::string t = (dir / "t.stl").string(), out = (dir / "t.gcode").string();
  curvy::write_stl(curvy::test::make_t_shape(), t);
  {  // another mesh: another vertex count
    const std::string box = (dir / "box.stl").string(), q = (dir / "box_q.ply").string();
    curvy::write_stl(curvy::test::make_box(10, 10, 10), box);
    ASSERT_EQ(run("saliency " + box + " -o " + q).code, 0);
    const Result r = run("slice " + t + " --quality " + q + " -o " + out);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("box_q.ply"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("vertices"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("curvy saliency"), std::string::npos) << r.out;  // what to do
  }
  {  // the same mesh, placed and turned by 'curvy orient -o': positions do not match the model file
    const std::string rot = (dir / "rot.ply").string();
    ASSERT_EQ(run("orient " + t + " --set orient.omega=0 -o " + rot + " --set model.scale=2").code, 0);
    const Result r = run("slice " + t + " --quality " + rot + " -o " + out);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("rot.ply"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("same position"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(out)) << "nothing written on failure";
}

// `--supports` gives the curvy pattern (support moves in the G-code, a "curvy"
// section in the stats); `--debug-layers` writes a PNG and an SVG per layer
// with support and says which asked-for layers had none; it refuses to run
// without the curvy pattern or without --debug-dir, before any work.
TEST(Cli, SupportsAndDebugPictures) {
  const auto dir = curvy::test::temp_dir("cli-curvy");
  const std::string u = (curvy::test::shared_models_dir() / "u_overhang.obj").string();
  const std::string out = (dir / "u.gcode").string(), stats = (dir / "u.json").string();
  const Result r = run("slice " + u + " -o " + out + " --supports --set quality.source=uniform --stats " + stats +
                       " --debug-layers 20,999 --debug-dir " + (dir / "pics").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(curvy::test::read_file(out).find(";TYPE:Support material"), std::string::npos);
  const auto j = nlohmann::json::parse(curvy::test::read_file(stats));
  ASSERT_TRUE(j.contains("curvy"));
  EXPECT_GT(j["curvy"]["streamlines"].get<int>(), 0);
  EXPECT_GT(j["curvy"]["paths"].get<int>(), 0);
  const std::string png = curvy::test::read_file(dir / "pics" / "layer_20.png"), svg = curvy::test::read_file(dir / "pics" / "layer_20.svg");
  EXPECT_EQ(png.substr(0, 4), std::string("\x89PNG"));
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(r.out.find("layer 999 has no support"), std::string::npos) << r.out;

  const std::string out2 = (dir / "v.gcode").string();
  const Result zig = run("slice " + u + " -o " + out2 + " --set support.mode=zigzag --debug-layers 20 --debug-dir " +
                         (dir / "pics2").string());
  EXPECT_EQ(zig.code, 1);
  EXPECT_NE(zig.out.find("--debug-layers draws the curvy pattern"), std::string::npos) << zig.out;
  EXPECT_FALSE(fs::exists(out2));
  const Result nodir = run("slice " + u + " -o " + out2 + " --supports --debug-layers 20");
  EXPECT_EQ(nodir.code, 1);
  EXPECT_NE(nodir.out.find("--debug-dir"), std::string::npos) << nodir.out;
  EXPECT_FALSE(fs::exists(out2));
  fs::remove_all(dir);
}

// Issue 9, injection: text that goes into a G-code comment must stay one line.
// A newline in printer.name (from --set, where \n is a line break, or a JSON
// config) is refused, exit 1, naming the key; the templates still take several lines.
TEST(Cli, NoLineBreaksIntoGcodeComments) {
  const auto dir = curvy::test::temp_dir("cli-inject");
  const std::string out = (dir / "x.gcode").string();
  const Result r = run("slice " + model("castle.stl") + " -o " + out + " --set 'printer.name=x\\nG1 Z-50'");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("printer.name"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("one line"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  {
    std::ofstream cfg(dir / "c.json");
    cfg << R"({"printer": {"name": "x\rG1 Z-50"}})";
  }
  const Result j = run("slice " + model("castle.stl") + " -o " + out + " --config " + (dir / "c.json").string());
  EXPECT_EQ(j.code, 1) << j.out;
  EXPECT_NE(j.out.find("printer.name"), std::string::npos) << j.out;
  EXPECT_FALSE(fs::exists(out));
  // A multi-line template is fine (\n in --set is a line break there).
  const Result ok = run("slice " + model("castle.stl") + " -o " + out + " -q --set 'printer.name=my printer'" +
                        " --set 'printer.end_gcode=M104 S0\\nM140 S0\\nM84'");
  ASSERT_EQ(ok.code, 0) << ok.out;
  const std::string g = curvy::test::read_file(out);
  EXPECT_NE(g.find("\nM140 S0\n"), std::string::npos);
  std::istringstream lines(g);
  for (std::string line; std::getline(lines, line);) EXPECT_NE(line.rfind("G1 Z-50", 0), 0u) << line;
  fs::remove_all(dir);
}

// Issue 9, empty results: a model thinner than one layer (every vertex at one
// z, or scaled to a micrometre) is exit 1 with the height and what to check,
// not "0 layers" and an empty print.
TEST(Cli, ModelThinnerThanALayerIsAnError) {
  const auto dir = curvy::test::temp_dir("cli-thin");
  {
    std::ofstream obj(dir / "flat.obj");
    obj << "v 0 0 5\nv 10 0 5\nv 10 10 5\nv 0 10 5\nf 1 2 3\nf 1 3 4\nf 1 3 2\nf 1 4 3\n";
  }
  const std::string out = (dir / "x.gcode").string();
  const Result flat = run("slice " + (dir / "flat.obj").string() + " -o " + out);
  EXPECT_EQ(flat.code, 1) << flat.out;
  EXPECT_NE(flat.out.find("its height is 0 mm, less than half the first layer"), std::string::npos) << flat.out;
  EXPECT_NE(flat.out.find("model.scale"), std::string::npos) << flat.out;
  EXPECT_FALSE(fs::exists(out));
  const Result tiny = run("slice " + model("castle.stl") + " -o " + out + " --set model.scale=0.001");
  EXPECT_EQ(tiny.code, 1) << tiny.out;
  EXPECT_NE(tiny.out.find("has no volume to print: its height is"), std::string::npos) << tiny.out;
  EXPECT_FALSE(fs::exists(out));
  // One rule for every thin model, and a message that names the thin dimension:
  // a 0.001 mm plate is refused like the tiny castle (it printed one layer), a
  // needle is too thin in X and Y, not in its 20 mm height.
  curvy::write_stl(curvy::test::make_box(20, 20, 0.001), dir / "plate.stl");
  const Result plate = run("slice " + (dir / "plate.stl").string() + " -o " + out);
  EXPECT_EQ(plate.code, 1) << plate.out;
  EXPECT_NE(plate.out.find("its height is 0.001 mm"), std::string::npos) << plate.out;
  curvy::write_stl(curvy::test::make_box(0.01, 0.01, 20), dir / "needle.stl");
  const Result needle = run("slice " + (dir / "needle.stl").string() + " -o " + out);
  EXPECT_EQ(needle.code, 1) << needle.out;
  EXPECT_NE(needle.out.find("its footprint is 0.01 x 0.01 mm"), std::string::npos) << needle.out;
  EXPECT_EQ(needle.out.find("less than"), std::string::npos) << needle.out;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}
