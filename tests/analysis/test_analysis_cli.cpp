// `curvy analyze` and `curvy preview` from the command line: output, exit codes, messages.
#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {
namespace fs = std::filesystem;

using Result = curvy::test::CliResult;
Result run(const std::string& args, bool merge = true) { return curvy::test::run_cli(args, merge); }

const fs::path kData = CURVY_ANALYSIS_TEST_DATA;

TEST(AnalysisCli, AnalyzeJsonOnPeerGcode) {
  const Result r = run("analyze " + (kData / "cura_u.gcode").string() + " --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["slicer"], "CuraEngine");
  EXPECT_GT(j["total"]["support"]["length_mm"].get<double>(), 1000);
  EXPECT_GT(j["support_layers"].get<int>(), 10);
  for (const char* k : {"perimeter_unsupported_fraction_by_length", "infill_unsupported_fraction_by_length"}) {
    const double v = j["total"]["spans"][k].get<double>();
    EXPECT_GE(v, 0) << k;
    EXPECT_LE(v, 1) << k;
    EXPECT_TRUE(j["per_layer"][0]["spans"].contains(k)) << k;
  }
}

// Our own G-code read back: the analysis' time estimate (from the file's M201/M204/M205)
// is the writer's, and the support's fragmentation figures are there for every slicer.
TEST(AnalysisCli, TimeOfOurOwnGcodeIsTheWritersAndFragmentationIsReported) {
  const fs::path dir = curvy::test::temp_dir("analysis_cli_time");
  const std::string model = (curvy::test::shared_models_dir() / "u_overhang.obj").string();
  const Result s = run("slice " + model + " -q --set support.mode=curvy -o " + (dir / "u.gcode").string() +
                       " --stats " + (dir / "u.json").string());
  ASSERT_EQ(s.code, 0) << s.out;
  const auto stats = nlohmann::json::parse(curvy::test::read_file(dir / "u.json"));
  const Result r = run("analyze " + (dir / "u.gcode").string() + " --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const double ours = stats["print_time_s"].get<double>(), read = j["total"]["time_s"].get<double>();
  EXPECT_NEAR(read, ours, 0.01 * ours);
  EXPECT_GT(j["support_paths_per_layer"].get<double>(), 0);
  EXPECT_GT(j["support_mean_path_mm"].get<double>(), 0);
  const double support_time =
      j["total"]["support"]["time_s"].get<double>() + j["total"]["support"]["travel_time_s"].get<double>();
  EXPECT_NEAR(j["support_time_fraction"].get<double>(), support_time / read, 1e-3);
  EXPECT_GT(j["total"]["support"]["travels"].get<int>(), 0);
  const Result peer = run("analyze " + (kData / "prusa_u.gcode").string(), false);
  ASSERT_EQ(peer.code, 0) << peer.out;
  EXPECT_NE(peer.out.find("per support layer"), std::string::npos) << peer.out;
  EXPECT_NE(peer.out.find("moves into support paths"), std::string::npos) << peer.out;
}

TEST(AnalysisCli, TableAndDmax) {
  const Result r = run("analyze " + (kData / "prusa_u.gcode").string() + " --d-max 0.5 --layers");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("PrusaSlicer"), std::string::npos);
  EXPECT_NE(r.out.find("over d_max=0.50"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("crossing angles"), std::string::npos);
  EXPECT_NE(r.out.find("by length      perimeter"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("perim"), std::string::npos) << r.out;  // --layers column
}

TEST(AnalysisCli, BadGcodeExitsOneWithTheLine) {
  const fs::path bad = curvy::test::temp_dir("analysis_cli") / "bad.gcode";
  std::ofstream(bad) << "G1 X0 Y0\nG1 X1 Y1 E0.1\nG2 X3 Y3 R0.1\n";  // R too small for the chord
  const Result r = run("analyze " + bad.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bad.gcode:3"), std::string::npos) << r.out;
  const Result missing = run("analyze /nonexistent/x.gcode");
  EXPECT_EQ(missing.code, 1) << missing.out;
}

TEST(AnalysisCli, PreviewWritesPngAndRejectsMissingLayer) {
  const fs::path dir = curvy::test::temp_dir("analysis_cli_preview");
  const std::string g = (kData / "prusa_u.gcode").string();
  const Result ok = run("preview " + g + " --layer 30 --below --travel --width 320 -o " + (dir / "l.png").string());
  ASSERT_EQ(ok.code, 0) << ok.out;
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load((dir / "l.png").string().c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 320);
  EXPECT_GT(h, 50);
  stbi_image_free(px);
  const Result svg = run("preview " + g + " --layer 30 -o " + (dir / "l.svg").string());
  EXPECT_EQ(svg.code, 0) << svg.out;
  EXPECT_TRUE(fs::exists(dir / "l.svg"));
  const Result bad = run("preview " + g + " --layer 999 -o " + (dir / "x.png").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("61 layers"), std::string::npos) << bad.out;
  const Result ext = run("preview " + g + " --layer 1 -o " + (dir / "x.jpg").string());
  EXPECT_EQ(ext.code, 1);
}

}  // namespace
