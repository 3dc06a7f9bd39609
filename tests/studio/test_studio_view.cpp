// What the Studio's window shows, under Xvfb: the planar-face tool on a roof of thin
// triangles (hover preview, then the click fills all of it), the layer cut capped,
// "needs support" and the brush rings in their own colours, the supports' status line,
// the panel in a small window (nothing cut off, it scrolls), and the file dialog driven
// with the keyboard (file name offered, Enter goes to a folder, the last folder and the
// recent files kept across runs).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "curvy/io/mesh_io.hpp"
#include "studio_harness.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace curvy {
namespace {

using test::read_json;
using test::run_studio;
using test::write_script;

/// Pixels of `img` in the 3D view (right of the panel) for which `pred(r, g, b)` holds.
size_t count_pixels(const test::Png& img, int panel_w, const std::function<bool(int, int, int)>& pred) {
  size_t n = 0;
  for (int y = 30; y < img.h; ++y)
    for (int x = panel_w; x < img.w; ++x) {
      const uint8_t* p = img.at(x, y);
      n += pred(p[0], p[1], p[2]);
    }
  return n;
}

/// Pixels that differ between two screenshots of the same size.
size_t changed_pixels(const test::Png& a, const test::Png& b) {
  size_t n = 0;
  for (size_t i = 0; i + 2 < a.rgb.size() && i + 2 < b.rgb.size(); i += 3)
    n += std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) + std::abs(a.rgb[i + 2] - b.rgb[i + 2]) > 40;
  return n;
}

// A flat roof of 3000 slivers 0.04 mm wide and 40 mm long, their corners half a micrometre
// off the plane: the planar-face tool, hovered and clicked with the window's pointer,
// previews and then fills the whole roof, and nothing below it.
TEST(StudioFill, PlanarFaceFillsAWholeRoofOfThinTriangles) {
  CURVY_SKIP_WITHOUT_XVFB();
  const fs::path dir = test::temp_dir("studio_planar");
  write_stl(test::make_sliver_roof_house(1500, 3, 5e-4), dir / "house.stl");
  const json script = json::array({
      json{{"open", (dir / "house.stl").string()}},
      json{{"paint", {{"points", {{0, 0, 0}}}, {"radius", 1e5}, {"value", 0.0}}}},
      json{{"view", {{"fit", true}, {"yaw_deg", 30}, {"pitch_deg", 65}}}},
      json{{"brush", {{"tool", "planar"}, {"value", 1.0}}}},
      json{{"pointer", {{"x", 300}, {"y", 400}, {"down", false}}}},  // over the panel
      json{{"wait_frames", 3}},
      json{{"screenshot", (dir / "before.png").string()}},
      json{{"pointer", {{"x", 810}, {"y", 400}, {"down", false}}}},  // hovering the roof
      json{{"wait_seconds", 0.3}},
      json{{"screenshot", (dir / "hover.png").string()}},
      json{{"pointer", {{"x", 810}, {"y", 400}, {"down", true}}}},
      json{{"wait_frames", 2}},
      json{{"pointer", {{"x", 810}, {"y", 400}, {"down", false}}}},
      json{{"wait_frames", 2}},
      json{{"pointer", {{"release", true}}}},
      json{{"save_quality", (dir / "filled.ply").string()}},
      json{{"screenshot", (dir / "filled.png").string()}},
  });
  const test::CliResult r = run_studio(write_script(dir, script));
  ASSERT_EQ(r.code, 0) << r.out;
  const TriangleMesh filled = load_mesh(dir / "filled.ply");
  ASSERT_EQ(filled.quality.size(), filled.vertices.size());
  size_t roof = 0, wrong = 0;
  for (size_t v = 0; v < filled.vertices.size(); ++v) {
    const bool on_roof = filled.vertices[v].z > 29;
    roof += on_roof;
    wrong += on_roof ? filled.quality[v] < 0.999f : filled.quality[v] > 0.01f;
  }
  EXPECT_EQ(roof, 2u * 1501u);
  EXPECT_EQ(wrong, 0u) << "the roof's vertices are filled, the others untouched";
  const test::Png before = test::read_png(dir / "before.png"), hover = test::read_png(dir / "hover.png");
  ASSERT_EQ(before.w, 1280);
  // The hover preview tints the roof: a large patch of the view changes before any click.
  EXPECT_GT(changed_pixels(before, hover), 20000u) << "no hover preview of the region";
}

// One session on the bunny: the layer cut's cap, "needs support" in orange, the brush
// rings in the colour they paint, and the status line while the supports are stale.
class StudioViewSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::have_xvfb()) return;
    dir_ = test::temp_dir("studio_view");
    auto shot = [&](const char* name) { return json{{"screenshot", (dir_ / name).string()}}; };
    auto state = [&](const char* name) { return json{{"ui_state", {{"out", (dir_ / name).string()}}}}; };
    const json stroke = json{{"paint", {{"points", {{0.1, 0.1, 0.0}, {0.12, 0.1, 0.0}}}, {"radius", 4}, {"value", 1.0}}}};
    const json script = json::array({
        json{{"set", {{"model.scale", 25}, {"model.up", "y"}, {"print.layer_height", 0.3},
                      {"print.first_layer_height", 0.3}}}},
        json{{"open", test::shared_model("bunny.obj").string()}},
        json{{"view", {{"fit", true}, {"yaw_deg", -60}, {"pitch_deg", 35}}}},
        json{{"generate", json::object()}},
        shot("uncut.png"),
        json{{"layer", 60}},
        shot("cut.png"),
        json{{"layer", -1}},
        json{{"view", {{"mode", "needs_support"}, {"pitch_deg", -20}}}},  // the overhangs, from below
        shot("needs_support.png"),
        json{{"view", {{"mode", "quality"}, {"pitch_deg", 35}}}},
        json{{"brush", {{"tool", "paint"}, {"radius", 6}, {"value", 1.0}}}},
        json{{"pointer", {{"x", 810}, {"y", 420}, {"down", false}}}},
        json{{"wait_frames", 3}},
        shot("ring_paint.png"),
        json{{"brush", {{"tool", "erase"}, {"radius", 6}}}},
        json{{"wait_frames", 3}},
        shot("ring_erase.png"),
        json{{"pointer", {{"release", true}}}},
        stroke,
        state("stale.json"),
        json{{"auto_generate", true}},
        stroke,
        state("regenerating.json"),
        json{{"wait_idle", json::object()}},
        json{{"wait_frames", 3}},
        state("regenerated.json"),
    });
    result_ = run_studio(write_script(dir_, script));
  }
  void SetUp() override {
    CURVY_SKIP_WITHOUT_XVFB();
    ASSERT_EQ(result_.code, 0) << result_.out;
  }
  static inline fs::path dir_;
  static inline test::CliResult result_;
};

/// The cap's hatched light grey: bright and without the quality colours' saturation.
bool cap_grey(int r, int g, int b) {
  return r > 110 && r < 215 && std::max({r, g, b}) - std::min({r, g, b}) < 20;  // not the layer's white
}

TEST_F(StudioViewSession, LayerCutIsCappedNotHollowOrSolidLooking) {
  const test::Png uncut = test::read_png(dir_ / "uncut.png"), cut = test::read_png(dir_ / "cut.png");
  ASSERT_EQ(cut.w, 1280);
  const size_t cap = count_pixels(cut, 340, cap_grey), before = count_pixels(uncut, 340, cap_grey);
  // The section through the bunny's body is thousands of pixels of cap; the uncut view has
  // next to none (the bed's lines and the panel's edge aside).
  EXPECT_GT(cap, 5000u) << "no cap on the cut";
  EXPECT_GT(cap, 5 * before + 2000) << "cap pixels: cut " << cap << ", uncut " << before;
}

TEST_F(StudioViewSession, NeedsSupportIsOrangeNotTheSupportsGreen) {
  const test::Png img = test::read_png(dir_ / "needs_support.png");
  auto orange = [](int r, int g, int b) { return r > 120 && r > g + 40 && g > b + 20; };
  EXPECT_GT(count_pixels(img, 340, orange), 1000u) << "the overhangs show orange";
  // PrusaSlicer's support green (analysis/preview's feature colour) is still the paths'.
  auto green = [](int r, int g, int b) { return g > 100 && g > r + 40 && g > b + 40; };
  EXPECT_GT(count_pixels(img, 340, green), 200u) << "the supports show green";
}

TEST_F(StudioViewSession, BrushRingHasThePaintValuesColourAndBlueForErase) {
  const test::Png paint = test::read_png(dir_ / "ring_paint.png"), erase = test::read_png(dir_ / "ring_erase.png");
  // Q = 1 is red: the ring 0.35 + 0.65 of it; erase is light blue (0.55, 0.8, 1.0).
  auto red_ring = [](int r, int g, int b) { return std::abs(r - 239) < 12 && std::abs(g - 122) < 14 && std::abs(b - 114) < 14; };
  auto blue_ring = [](int r, int g, int b) { return std::abs(r - 140) < 12 && std::abs(g - 204) < 12 && b > 240; };
  EXPECT_GT(count_pixels(paint, 340, red_ring), 30u);
  EXPECT_LT(count_pixels(paint, 340, blue_ring), 5u);
  EXPECT_GT(count_pixels(erase, 340, blue_ring), 30u);
  EXPECT_LT(count_pixels(erase, 340, red_ring), 5u);
}

TEST_F(StudioViewSession, StatusLineSaysRegeneratingWhileAutoRegenerationRuns) {
  EXPECT_EQ(read_json(dir_ / "stale.json").value("supports_status", std::string()),
            "changed since generated: press Generate");
  EXPECT_EQ(read_json(dir_ / "regenerating.json").value("supports_status", std::string()),
            "regenerating after the change ...");
  EXPECT_EQ(read_json(dir_ / "regenerated.json").value("supports_status", std::string("?")), "");
}

// Regeneration after each change never blocks painting: the next stroke is dragged with
// the window's pointer while the last one's supports are being made, it paints, and the
// supports drawn at the end are those of the last stroke.
TEST(StudioLiveFeedback, NextStrokePaintsWhileTheLastRegenerates) {
  CURVY_SKIP_WITHOUT_XVFB();
  const fs::path dir = test::temp_dir("studio_overlap");
  auto state = [&](const char* name) { return json{{"ui_state", {{"out", (dir / name).string()}}}}; };
  auto at = [](double x, bool down) { return json{{"pointer", {{"x", x}, {"y", 400}, {"down", down}}}}; };
  const json script = json::array({
      // 0.1 mm layers: the regeneration after a stroke must outlast the few frames of the
      // next stroke's start (at 0.2 mm it is fast enough to end first now and then).
      json{{"set", {{"model.scale", 40}, {"model.up", "y"}, {"print.layer_height", 0.1}}}},
      json{{"open", test::shared_model("bunny.obj").string()}},
      json{{"view", {{"fit", true}}}},
      json{{"generate", json::object()}},
      json{{"auto_generate", true}},
      // The pointer hovers first: the window draws at its full rate from here on, so the
      // second stroke begins a few frames (tens of ms) after the first one's mouse-up.
      json{{"brush", {{"tool", "paint"}, {"radius", 4}, {"value", 0.0}}}},
      at(790, false),
      json{{"paint", {{"points", {{0.1, 0.1, 0.0}, {0.12, 0.1, 0.0}}}, {"radius", 4}, {"value", 1.0}}}},
      state("first.json"),
      at(790, true),
      at(800, true),
      state("mid_stroke.json"),
      at(810, true),
      at(820, true),
      at(820, false),
      state("second.json"),
      json{{"pointer", {{"release", true}}}},
      json{{"wait_idle", json::object()}},
      json{{"wait_frames", 3}},
      state("final.json"),
  });
  const test::CliResult r = run_studio(write_script(dir, script));
  ASSERT_EQ(r.code, 0) << r.out;
  const json first = read_json(dir / "first.json"), mid = read_json(dir / "mid_stroke.json"),
             second = read_json(dir / "second.json"), last = read_json(dir / "final.json");
  EXPECT_TRUE(first.value("job_running", false)) << "the first stroke's regeneration runs: " << first;
  EXPECT_TRUE(mid.value("stroke_open", false)) << mid;
  EXPECT_TRUE(mid.value("job_running", false)) << "the second stroke is dragged while it runs: " << mid;
  EXPECT_GT(mid.value("quality_version", 0), first.value("quality_version", 0)) << "and it paints at once";
  EXPECT_GE(second.value("quality_version", 0), mid.value("quality_version", 0));
  EXPECT_FALSE(last.value("job_running", true));
  EXPECT_EQ(last.value("drawn_quality", 0), last.value("quality_version", 1)) << "the last stroke's supports: " << last;
}

// A small window: every section of the panel open, the fill tool's angle shown, the
// supports generated. Nothing reaches past the panel's right edge, and it scrolls to its end.
TEST(StudioSmallWindow, PanelFitsItsWidthAndScrolls) {
  CURVY_SKIP_WITHOUT_XVFB();
  const fs::path dir = test::temp_dir("studio_small");
  const json all = {"Display", "Brush", "Orientation", "Model", "Supports", "support settings",
                    "print settings", "Layers and stats", "Log"};
  const json script = json::array({
      json{{"set", {{"model.scale", 25}, {"model.up", "y"}, {"print.layer_height", 0.3},
                    {"print.first_layer_height", 0.3}}}},
      json{{"open", test::shared_model("bunny.obj").string()}},
      json{{"generate", json::object()}},
      json{{"brush", {{"tool", "fill"}}}},
      json{{"view", {{"panel", all}}}},
      json{{"wait_frames", 4}},
      json{{"ui_state", {{"out", (dir / "top.json").string()}}}},
      json{{"screenshot", (dir / "top.png").string()}},
      json{{"view", {{"panel_scroll", 1.0}}}},
      json{{"wait_frames", 4}},
      json{{"ui_state", {{"out", (dir / "bottom.json").string()}}}},
      json{{"screenshot", (dir / "bottom.png").string()}},
  });
  const test::CliResult r = run_studio(write_script(dir, script), "", "--size 800:500");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* name : {"top.json", "bottom.json"}) {
    const json s = read_json(dir / name);
    EXPECT_EQ(s["window"], json::array({800, 500}));
    const json p = s["panel"];
    EXPECT_LE(p.value("overflow_x", 1e9), 0.5) << name << ": the panel's content is wider than the panel: " << p;
    EXPECT_GT(p.value("scroll_max_y", 0.0), 200.0) << name << ": all sections open do not fit 500 px: " << p;
  }
  const json bottom = read_json(dir / "bottom.json")["panel"];
  EXPECT_NEAR(bottom.value("scroll_y", 0.0), bottom.value("scroll_max_y", -1.0), 1.0) << "scrolled to the end";
  const test::Png top = test::read_png(dir / "top.png");
  EXPECT_EQ(top.w, 800);
}

// The built-in file dialog with the keyboard (xdotool): Save quality offers the model's
// name in its folder and Enter takes it; Open starts in that folder, a folder typed and
// Enter goes there, a file name and Enter opens it. A second run offers the recent files
// and opens in the last folder.
TEST(StudioFileDialog, KeyboardDrivenDialogOffersNamesAndRemembersFolders) {
  CURVY_SKIP_WITHOUT_XVFB();
  if (std::system("command -v xdotool >/dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool is not installed";
  const fs::path dir = test::temp_dir("studio_dialog");
  const fs::path a = dir / "first", b = dir / "second", state = dir / "state";
  fs::create_directories(a);
  fs::create_directories(b);
  fs::create_directories(state);
  fs::copy_file(test::shared_model("bunny_lowpoly.stl"), a / "lowpoly.stl");
  fs::copy_file(test::shared_model("castle.stl"), b / "tower.stl");
  auto st = [&](const char* name) { return json{{"ui_state", {{"out", (dir / name).string()}}}}; };
  auto go = [&](const char* name) { return json{{"wait_file", (dir / name).string()}}; };
  const json first = json::array({
      json{{"open", (a / "lowpoly.stl").string()}},
      json{{"file_dialog", {{"for", "save_quality"}}}},
      json{{"wait_frames", 5}},
      st("save_offer.json"),
      go("go1"),
      json{{"wait_frames", 5}},
      st("saved.json"),
      json{{"file_dialog", {{"for", "open"}}}},
      json{{"wait_frames", 5}},
      st("open_offer.json"),
      go("go2"),
      json{{"wait_frames", 5}},
      st("navigated.json"),
      go("go3"),
      json{{"wait_frames", 5}},
      json{{"wait_idle", json::object()}},
      st("opened.json"),
  });
  const json second = json::array({
      st("second_start.json"),
      json{{"file_dialog", {{"for", "open"}}}},
      json{{"wait_frames", 5}},
      st("second_open.json"),
  });
  const fs::path s1 = write_script(dir, first, "first.json"), s2 = write_script(dir, second, "second.json");
  auto wait_for = [&](const char* name) {
    return "i=0; while [ ! -f \"" + (dir / name).string() + "\" ] && [ $i -lt 900 ]; do sleep 0.1; i=$((i+1)); done; sleep 0.3; ";
  };
  // Keys held over frames: ImGui reads key state once a frame.
  const std::string enter = "xdotool keydown Return sleep 0.3 keyup Return sleep 0.3; ";
  const std::string env = "CURVY_STUDIO_STATE_DIR=\"" + state.string() + "\" CURVY_STUDIO_FILE_DIALOG=builtin ";
  const std::string inner =
      env + "\"" + std::string(CURVY_STUDIO_PATH) + "\" --script \"" + s1.string() + "\" & pid=$!; " +
      wait_for("save_offer.json") + "wid=$(xdotool search --name 'Curvy Studio' | head -1); " +
      "xdotool windowfocus --sync $wid; sleep 0.3; " + enter + "touch \"" + (dir / "go1").string() + "\"; " +
      wait_for("open_offer.json") + "xdotool type --delay 30 \"" + b.string() + "\"; sleep 0.3; " + enter +
      "touch \"" + (dir / "go2").string() + "\"; " + wait_for("navigated.json") +
      "xdotool type --delay 30 tower.stl; sleep 0.3; " + enter + "touch \"" + (dir / "go3").string() + "\"; " +
      "wait $pid; echo first=$?; " + env + "\"" + std::string(CURVY_STUDIO_PATH) + "\" --script \"" + s2.string() +
      "\"; echo second=$?";
  std::ofstream(dir / "drive.sh") << inner << "\n";
  const test::CliResult r = test::run_shell("ulimit -c 0; LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s \"-screen 0 1280x800x24\" sh \"" +
                                            (dir / "drive.sh").string() + "\" 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("first=0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("second=0"), std::string::npos) << r.out;
  const json offer = read_json(dir / "save_offer.json")["file_dialog"];
  EXPECT_TRUE(offer.value("visible", false)) << offer;
  EXPECT_FALSE(offer.value("native", true)) << "tests use the built-in dialog";
  EXPECT_EQ(offer.value("path", std::string()), (a / "lowpoly_quality.ply").string()) << "the model's name offered";
  EXPECT_TRUE(fs::exists(a / "lowpoly_quality.ply")) << "Enter saved it";
  EXPECT_FALSE(read_json(dir / "saved.json")["file_dialog"].value("visible", true));
  EXPECT_EQ(fs::path(read_json(dir / "open_offer.json")["file_dialog"].value("folder", std::string())), a)
      << "Open starts in the folder last used";
  EXPECT_EQ(fs::path(read_json(dir / "navigated.json")["file_dialog"].value("folder", std::string())), b)
      << "a folder typed and Enter goes there";
  const json opened = read_json(dir / "opened.json");
  EXPECT_EQ(fs::path(opened.value("model", std::string())), b / "tower.stl") << opened;
  // The next run: Open recent lists both, newest first, and Open starts in the last folder.
  const json again = read_json(dir / "second_start.json");
  ASSERT_GE(again["recent"].size(), 2u) << again;
  EXPECT_EQ(fs::path(again["recent"][0].get<std::string>()), b / "tower.stl");
  EXPECT_EQ(fs::path(again["recent"][1].get<std::string>()), a / "lowpoly.stl");
  EXPECT_EQ(fs::path(read_json(dir / "second_open.json")["file_dialog"].value("folder", std::string())), b);
}

// Where the build has GTK 3, CURVY_STUDIO_FILE_DIALOG=native shows its file chooser
// (tests otherwise never get it): Ctrl+L, a path typed and Enter open the model.
TEST(StudioFileDialog, NativeGtkChooserOpensTheTypedFile) {
  CURVY_SKIP_WITHOUT_XVFB();
  if (std::system("command -v xdotool >/dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool is not installed";
  if (std::system(("ldd \"" + std::string(CURVY_STUDIO_PATH) + "\" | grep -q libgtk-3").c_str()) != 0)
    GTEST_SKIP() << "built without GTK 3 (libgtk-3-dev): the built-in dialog only";
  const fs::path dir = test::temp_dir("studio_gtk");
  fs::copy_file(test::shared_model("castle.stl"), dir / "tower.stl");
  const json script = json::array({
      json{{"file_dialog", {{"for", "open"}}}},
      json{{"wait_frames", 3}},
      json{{"wait_idle", json::object()}},
      json{{"ui_state", {{"out", (dir / "after.json").string()}}}},
  });
  const fs::path s = write_script(dir, script);
  // The chooser runs inside a frame (modal): it is up once its window exists.
  const std::string inner =
      "CURVY_STUDIO_FILE_DIALOG=native NO_AT_BRIDGE=1 GSETTINGS_BACKEND=memory \"" + std::string(CURVY_STUDIO_PATH) +
      "\" --script \"" + s.string() + "\" & pid=$!; i=0; while ! xdotool search --name 'Open model' >/dev/null 2>&1 " +
      "&& [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done; sleep 1; " +
      // No window manager: the chooser is focused by hand; a Studio still up after 60 s is killed.
      "wid=$(xdotool search --name 'Open model' | head -1); xdotool windowfocus --sync $wid; sleep 0.3; " +
      "xdotool key ctrl+l sleep 0.5 type --delay 30 \"" + (dir / "tower.stl").string() + "\"; sleep 0.5; " +
      "xdotool key Return; i=0; while kill -0 $pid 2>/dev/null && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done; " +
      "kill $pid 2>/dev/null; wait $pid";
  std::ofstream(dir / "drive.sh") << inner << "\n";
  const test::CliResult r = test::run_shell("ulimit -c 0; LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s \"-screen 0 1280x800x24\" sh \"" +
                                            (dir / "drive.sh").string() + "\" 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const json after = read_json(dir / "after.json");
  EXPECT_TRUE(after["file_dialog"].value("native", false)) << after;
  EXPECT_EQ(fs::path(after.value("model", std::string())), dir / "tower.stl") << after;
}

}  // namespace
}  // namespace curvy
