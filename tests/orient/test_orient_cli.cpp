// `curvy orient`, `curvy saliency` and `curvy slice` with orient.mode=auto, as a user meets them.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvy/io/mesh_io.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/quality/quality_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace curvy;

namespace {

using CliRun = test::CliResult;
CliRun run(const std::string& args) { return test::run_cli(args); }

std::string model(const std::string& name) { return (test::shared_models_dir() / name).string(); }

}  // namespace

TEST(OrientCli, ReportHoldsTheObjectiveAtItsAngles) {
  const auto dir = test::temp_dir("orient-cli");
  const std::string rep = (dir / "r.json").string();
  const CliRun r = run("orient " + model("cactus.obj") + " --set model.scale=50 --set model.up=y --set orient.omega=0.5 --set orient.objective=paper --report " +
                    rep + " -o " + (dir / "rot.ply").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(rep);
  const auto j = nlohmann::json::parse(in);
  for (const char* k : {"alpha_deg", "beta_deg", "cost", "cost_initial", "evaluations", "seconds"})
    ASSERT_TRUE(j.contains(k)) << k;
  EXPECT_LE(j["cost"].get<double>(), j["cost_initial"].get<double>());
  // Recompute the objective from the library at the reported angles.
  Settings s;
  s.model.scale = 50;
  s.model.up = ModelUp::Y;
  s.orient.omega = 0.5;
  SliceJobResult job;
  const TriangleMesh m = load_placed_mesh(model("cactus.obj"), s, job);
  const auto q = resolve_quality(m, s.quality);
  const OrientObjective obj(m, q.values, 0.5, 1.0, 45);
  EXPECT_NEAR(obj(deg_to_rad(j["alpha_deg"].get<double>()), deg_to_rad(j["beta_deg"].get<double>())),
              j["cost"].get<double>(), 1e-9);
  // The rotated mesh rests on the bed and keeps its quality.
  const TriangleMesh rot = load_mesh(dir / "rot.ply");
  EXPECT_NEAR(rot.bbox().min.z, 0.0, 1e-4);
  EXPECT_EQ(rot.quality.size(), rot.vertices.size());
}

TEST(OrientCli, SaliencyFileFeedsOrient) {
  const auto dir = test::temp_dir("saliency-cli");
  const std::string sal = (dir / "s.ply").string();
  const CliRun a = run("saliency " + model("spot.obj") + " -o " + sal);
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_EQ(load_mesh(sal).quality.size(), load_mesh(sal).vertices.size());
  const CliRun b = run("orient " + model("spot.obj") + " --set model.scale=35 --set model.up=y --quality " + sal +
                    " --report " + (dir / "r.json").string());
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("quality from file"), std::string::npos) << b.out;
}

TEST(OrientCli, BadInputIsExitOneWithAClearMessage) {
  const auto dir = test::temp_dir("orient-bad");
  {
    const CliRun r = run("orient /nonexistent/m.stl --report " + (dir / "r.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("/nonexistent/m.stl"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "r.json"));
  }
  {
    const CliRun r = run("orient " + model("u_overhang.obj") + " --set orient.omega=2");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("orient.omega"), std::string::npos) << r.out;
  }
  {
    // A quality file written for another model.
    const std::string sal = (dir / "other.ply").string();
    ASSERT_EQ(run("saliency " + model("pinion.obj") + " -o " + sal).code, 0);
    const CliRun r = run("orient " + model("u_overhang.obj") + " --quality " + sal);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("other.ply"), std::string::npos) << r.out;
  }
  {
    const CliRun r = run("saliency " + model("u_overhang.obj") + " -o " + (dir / "s.stl").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find(".ply"), std::string::npos) << r.out;
  }
  EXPECT_EQ(run("orient --help").code, 0);
  EXPECT_EQ(run("saliency --help").code, 0);
  EXPECT_EQ(run("saliency").code, 1);
}

TEST(OrientCli, SliceWithAutoOrientSaysWhatItDid) {
  const auto dir = test::temp_dir("orient-slice");
  const CliRun r = run("slice " + model("u_overhang.obj") + " -o " + (dir / "g.gcode").string() +
                    " --set orient.mode=auto --set orient.omega=0 --set quality.source=uniform --stats " +
                    (dir / "s.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "s.json");
  const auto j = nlohmann::json::parse(in);
  bool said = false;
  for (const auto& m : j["messages"]) said = said || m.get<std::string>().find("orient: stable pose alpha=") == 0;
  EXPECT_TRUE(said) << j["messages"].dump();
  EXPECT_TRUE(j["timings_s"].contains("orient"));
}

// Issue 9, orientation that fits: a 150 mm pyramid stands best upright (no
// overhang), which is taller than a 100 mm printer. `orient.mode=auto` takes
// the best orientation that fits and says so; the G-code stays under the
// height limit. When no orientation fits, the error says that, exit 1.
TEST(OrientCli, TakesTheBestOrientationThatFits) {
  const auto dir = test::temp_dir("orient-fit");
  {
    std::ofstream obj(dir / "pyramid.obj");
    obj << "v 0 0 0\nv 20 0 0\nv 20 20 0\nv 0 20 0\nv 10 10 150\n"
           "f 1 3 2\nf 1 4 3\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
  }
  const std::string in = (dir / "pyramid.obj").string(), out = (dir / "p.gcode").string();
  const CliRun r = run("slice " + in + " -o " + out + " --set orient.mode=auto --set printer.max_z=100");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("does not fit the build volume; took the best orientation that fits"), std::string::npos) << r.out;
  std::ifstream g(out);
  double max_z = 0;
  for (std::string line; std::getline(g, line);)
    if (line.rfind(";Z:", 0) == 0) max_z = std::max(max_z, std::stod(line.substr(3)));
  EXPECT_GT(max_z, 10.0);
  EXPECT_LE(max_z, 100.0);
  const CliRun none = run("slice " + in + " -o " + (dir / "q.gcode").string() +
                          " --set orient.mode=auto --set printer.max_z=100 --set printer.bed_x=15 --set printer.bed_y=15");
  EXPECT_EQ(none.code, 1) << none.out;
  EXPECT_NE(none.out.find("no orientation of the model fits the build volume"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(dir / "q.gcode"));
  fs::remove_all(dir);
}
