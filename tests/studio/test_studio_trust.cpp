// Curvy Studio a designer can trust, in the real window under Xvfb: painted work
// survives a SIGKILL (restarted with and without a model argument), Quit, Open
// and closing the window ask first, the title and notices tell what is saved,
// each model gets its own placement with advice on size and fit, a user's Cancel
// is no error, a fast drag paints a band, and the live-feedback figures exist.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "curvy/io/mesh_io.hpp"
#include "curvy/quality/quality_io.hpp"
#include "studio_harness.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace curvy {
namespace {

using test::read_json;
using test::run_studio;
using test::write_script;

// A stroke, autosaved; then the next stroke begins (the mouse held down on the model)
// and the app gets `kill -9` mid-stroke. The state folder is copied for each restart,
// since a restart that restores and exits cleanly removes the autosave.
class CrashRecovery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::have_xvfb()) return;
    dir_ = test::temp_dir("studio_kill");
    const fs::path state = dir_ / "state";
    fs::create_directories(state);
    const json crash = json::array({
        json{{"open", test::shared_model("bunny_lowpoly.stl").string()}},
        json{{"paint", {{"points", {{30, 0, 60}, {35, 0, 70}}}, {"radius", 30}, {"value", 1.0}}}},
        json{{"save_quality", (dir_ / "painted.ply").string()}},
        json{{"wait_autosave", json::object()}},
        json{{"pointer", {{"x", 810}, {"y", 420}, {"down", false}}}},
        json{{"wait_frames", 2}},
        json{{"pointer", {{"x", 810}, {"y", 420}, {"down", true}}}},
        json{{"wait_frames", 3}},
        json{{"pointer", {{"x", 830}, {"y", 430}, {"down", true}}}},
        json{{"wait_frames", 3}},
        json{{"ui_state", {{"out", (dir_ / "mid_stroke.json").string()}}}},
        json{{"crash", "kill"}},
    });
    crashed_ = run_studio(write_script(dir_, crash), "CURVY_STUDIO_STATE_DIR=\"" + state.string() + "\"");
    autosave_bytes_ = fs::exists(state / "autosave.json") ? fs::file_size(state / "autosave.json") : 0;
    for (const char* copy : {"state_plain", "state_model"}) fs::copy(state, dir_ / copy, fs::copy_options::recursive);
    // Waits before answering: an autosave of the model argument would be written meanwhile.
    auto restart = [&](const std::string& tag, const std::string& args) {
      fs::create_directories(dir_ / tag);
      const json script = json::array({
          json{{"wait_seconds", 3.5}},
          json{{"ui_state", {{"out", (dir_ / tag / "offer.json").string()}}}},
          json{{"restore", true}},
          json{{"save_quality", (dir_ / tag / "restored.ply").string()}},
          json{{"ui_state", {{"out", (dir_ / tag / "after.json").string()}}}},
      });
      return run_studio(write_script(dir_ / tag, script),
                        "CURVY_STUDIO_STATE_DIR=\"" + (dir_ / ("state_" + tag)).string() + "\"", args);
    };
    plain_ = restart("plain", "");
    with_model_ = restart("model", "\"" + test::shared_model("castle.stl").string() + "\"");
  }
  void SetUp() override { CURVY_SKIP_WITHOUT_XVFB(); }
  static inline fs::path dir_;
  static inline test::CliResult crashed_, plain_, with_model_;
  static inline uintmax_t autosave_bytes_ = 0;
};

TEST_F(CrashRecovery, KillMidStrokeKeepsTheFinishedStrokeWithAndWithoutAModelArgument) {
  EXPECT_NE(crashed_.code, 0) << crashed_.out;
  ASSERT_GT(autosave_bytes_, 0u) << crashed_.out;
  EXPECT_TRUE(read_json(dir_ / "mid_stroke.json").value("stroke_open", false)) << "killed mid-stroke";
  const std::vector<float> painted = load_mesh(dir_ / "painted.ply").quality;
  ASSERT_FALSE(painted.empty());
  for (const char* tag : {"plain", "model"}) {
    const test::CliResult& r = std::string(tag) == "plain" ? plain_ : with_model_;
    ASSERT_EQ(r.code, 0) << tag << ": " << r.out;
    EXPECT_TRUE(read_json(dir_ / tag / "offer.json").value("restore_offered", false)) << tag;
    // The finished stroke is back; the one open at the kill was never complete work.
    EXPECT_EQ(load_mesh(dir_ / tag / "restored.ply").quality, painted) << tag << ": the painting is back";
    const json after = read_json(dir_ / tag / "after.json");
    EXPECT_TRUE(after.value("modified", false)) << tag << ": restored work is not saved yet";
    EXPECT_NE(after.value("title", std::string()).find("bunny_lowpoly.stl*"), std::string::npos) << after.dump();
  }
}

// One session: unsaved-changes questions, title, notices, per-model placement and
// advice, a user's Cancel, and --size W:H.
class TrustSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::have_xvfb()) return;
    dir_ = test::temp_dir("studio_trust");
    auto state = [&](const char* name) { return json{{"ui_state", {{"out", (dir_ / name).string()}}}}; };
    const json paint = json{{"paint", {{"points", {{0, 0, 0}}}, {"radius", 1e4}, {"value", 1.0}}}};
    const json script = json::array({
        json{{"open", test::shared_model("bunny.obj").string()}},  // as it comes: 1.5 mm, no units
        state("tiny.json"),
        json{{"scale_offer", 1}},                      // inches
        json{{"scale_offer", "y_up"}},
        json{{"rotate", {{"x", 30}, {"y", 0}, {"z", 45}}}},
        state("bunny.json"),
        json{{"quit", json::object()}},
        state("quit_asked.json"),
        json{{"screenshot", (dir_ / "unsaved.png").string()}},
        json{{"unsaved", {{"answer", "cancel"}}}},
        state("quit_cancelled.json"),
        json{{"open", test::shared_model("castle.stl").string()}},
        state("open_asked.json"),
        json{{"unsaved", {{"answer", "save"}, {"path", (dir_ / "bunny_project.json").string()}}}},
        state("castle.json"),
        json{{"screenshot", (dir_ / "notice.png").string()}},
        json{{"set", {{"model.scale", 40}}}},
        state("too_big.json"),
        json{{"set", {{"model.scale", 1}, {"print.layer_height", 0.3}, {"print.first_layer_height", 0.3}}}},
        json{{"generate", {{"wait", false}}}},
        json{{"cancel", json::object()}},  // the next frame: long before the castle is done
        json{{"wait_frames", 3}},
        state("cancelled.json"),
        paint,
        json{{"close_window", json::object()}},
        state("close_asked.json"),
        json{{"unsaved", {{"answer", "discard"}}}},
        state("never_written.json"),  // the window closed before this action
    });
    result_ = run_studio(write_script(dir_, script), "", "--size 1100:720");
  }
  void SetUp() override {
    CURVY_SKIP_WITHOUT_XVFB();
    ASSERT_EQ(result_.code, 0) << result_.out;
  }
  static json state(const char* name) { return read_json(dir_ / name); }
  static inline fs::path dir_;
  static inline test::CliResult result_;
};

TEST_F(TrustSession, QuitOpenAndCloseAskFirstWhenWorkIsUnsaved) {
  EXPECT_TRUE(state("bunny.json").value("modified", false));
  EXPECT_TRUE(state("quit_asked.json").value("unsaved_dialog", false)) << "Quit asks first";
  EXPECT_FALSE(state("quit_cancelled.json").value("unsaved_dialog", true));
  EXPECT_TRUE(state("quit_cancelled.json").value("modified", false)) << "Cancel keeps the work";
  const json open = state("open_asked.json");
  EXPECT_TRUE(open.value("unsaved_dialog", false)) << "Open asks first";
  EXPECT_NE(open.value("model", std::string()).find("bunny.obj"), std::string::npos) << "nothing replaced yet";
  // Save wrote the project with the work, then opened the castle.
  const Project saved = load_project(dir_ / "bunny_project.json");
  EXPECT_EQ(saved.settings.model.rotate_deg, (std::array<double, 3>{30, 0, 45}));
  EXPECT_DOUBLE_EQ(saved.settings.model.scale, 25.4);
  EXPECT_NE(state("castle.json").value("model", std::string()).find("castle.stl"), std::string::npos);
  EXPECT_TRUE(state("close_asked.json").value("unsaved_dialog", false)) << "closing the window asks first";
  EXPECT_FALSE(fs::exists(dir_ / "never_written.json")) << "Discard closed the window";
  // The dialog is on screen: light text in the middle of the window.
  const test::Png img = test::read_png(dir_ / "unsaved.png");
  ASSERT_EQ(img.w, 1100);
  size_t text = 0;
  for (int y = img.h / 2 - 80; y < img.h / 2 + 80; ++y)
    for (int x = img.w / 2 - 250; x < img.w / 2 + 250; ++x) text += img.at(x, y)[0] > 200 && img.at(x, y)[2] > 200;
  EXPECT_GT(text, 100u) << "no dialog in the middle of the window";
}

TEST_F(TrustSession, TitleShowsTheFileAndUnsavedMarkerAndSavesShowANotice) {
  EXPECT_EQ(state("tiny.json").value("title", std::string()), "bunny.obj - Curvy Studio");
  EXPECT_EQ(state("bunny.json").value("title", std::string()), "bunny.obj* - Curvy Studio");
  const json castle = state("castle.json");
  EXPECT_EQ(castle.value("title", std::string()), "castle.stl - Curvy Studio");
  EXPECT_NE(castle.value("notice", std::string()).find("saved the project bunny_project.json"), std::string::npos)
      << castle.dump();
  EXPECT_EQ(castle["window"], json::array({1100, 720})) << "--size W:H";
}

TEST_F(TrustSession, EachModelGetsItsOwnPlacementAndAdvice) {
  const json tiny = state("tiny.json");
  EXPECT_NE(tiny.value("scale_hint", std::string()).find("no units"), std::string::npos) << tiny.dump();
  EXPECT_GE(tiny["scale_offers"].size(), 2u);
  EXPECT_TRUE(tiny.value("offer_y_up", false));
  const json bunny = state("bunny.json");
  EXPECT_DOUBLE_EQ(bunny.value("scale", 0.0), 25.4);
  EXPECT_EQ(bunny.value("up", std::string()), "y");
  EXPECT_EQ(bunny.value("scale_hint", std::string("?")), "") << "a fitting size needs no hint";
  // The castle (mm) comes in as its own file says, not at the bunny's scale, up or rotation.
  const json castle = state("castle.json");
  EXPECT_DOUBLE_EQ(castle.value("scale", 0.0), 1.0);
  EXPECT_EQ(castle.value("up", std::string()), "z");
  EXPECT_EQ(castle["rotate_deg"], json::array({0.0, 0.0, 0.0}));
  EXPECT_EQ(castle.value("fit_warning", std::string("?")), "");
  EXPECT_NE(state("too_big.json").value("fit_warning", std::string()).find("does not fit the bed"), std::string::npos);
}

TEST_F(TrustSession, UsersOwnCancelIsANoticeNotAnError) {
  const json c = state("cancelled.json");
  EXPECT_FALSE(c.value("error_dialog", true)) << c.dump();
  EXPECT_NE(c.value("notice", std::string()).find("cancelled"), std::string::npos) << c.dump();
}

}  // namespace
}  // namespace curvy

namespace curvy {
namespace {

// A 400 px drag in 0.3 s with xdotool, in 20 px mouse events with a 1 mm (7 px) brush:
// the painted band along it has no gaps. Q is 0 everywhere first, so every painted
// pixel changes colour.
constexpr int kDragY = 500, kDragX0 = 590, kDragX1 = 990;
TEST(StudioPainting, FastDragPaintsABandWithoutGaps) {
  CURVY_SKIP_WITHOUT_XVFB();
  if (std::system("command -v xdotool >/dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool is not installed";
  const fs::path dir = test::temp_dir("studio_drag");
  const json script = json::array({
      json{{"set", {{"model.scale", 40}, {"model.up", "y"}}}},
      json{{"open", test::shared_model("bunny.obj").string()}},
      json{{"paint", {{"points", {{0, 0, 0}}}, {"radius", 1e5}, {"value", 0.0}}}},
      json{{"view", {{"fit", true}}}},
      json{{"brush", {{"radius", 1.0}, {"value", 1.0}, {"strength", 0.6}}}},  // 1 mm: about 7 px here
      json{{"input", true}},
      json{{"wait_frames", 5}},
      json{{"screenshot", (dir / "before.png").string()}},
      json{{"wait_file", (dir / "go").string()}},
      json{{"wait_frames", 5}},
      json{{"screenshot", (dir / "after.png").string()}},
      // Then a value typed into the clipping-plane slider, and Ctrl+Q on the keyboard:
      // the painting is unsaved, so the window asks first.
      json{{"wait_file", (dir / "keyed").string()}},
      json{{"wait_frames", 5}},
      json{{"ui_state", {{"out", (dir / "ctrl_q.json").string()}}}},
  });
  const fs::path s = write_script(dir, script);
  std::string drag = "xdotool mousemove --window $wid " + std::to_string(kDragX0) + " " + std::to_string(kDragY) +
                     " sleep 0.3 mousedown 1";  // a user's hover before the press
  for (int k = 1; k <= 20; ++k)
    drag += " sleep 0.015 mousemove --window $wid " + std::to_string(kDragX0 + k * (kDragX1 - kDragX0) / 20) + " " +
            std::to_string(kDragY);
  drag += " mouseup 1";
  const std::string inner = "\"" + std::string(CURVY_STUDIO_PATH) + "\" --script \"" + s.string() + "\" & pid=$!; " +
                            "i=0; while [ ! -f \"" + (dir / "before.png").string() +
                            "\" ] && [ $i -lt 900 ]; do sleep 0.1; i=$((i+1)); done; sleep 0.5; " +
                            "wid=$(xdotool search --name 'Curvy Studio' | head -1); " +
                            // No window manager: the window is focused by hand, or the pointer, inside it
                            // since it was mapped, would reach ImGui only after the first click.
                            "xdotool windowfocus --sync $wid; " + drag + "; touch \"" +
                            (dir / "go").string() + "\"; " + "i=0; while [ ! -f \"" + (dir / "after.png").string() +
                            "\" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i+1)); done; sleep 0.3; " +
                            // Keys held over several frames: ImGui 1.86 reads key state once a frame, so a
                            // press and release between two frames of a loaded machine would be lost.
                            "xdotool mousemove --window $wid 120 181 sleep 0.2 keydown ctrl sleep 0.3 mousedown 1 "
                            "sleep 0.3 mouseup 1 sleep 0.3 keyup ctrl sleep 0.3 type 4534447; "
                            "xdotool keydown Return sleep 0.3 keyup Return sleep 0.3; "
                            "xdotool mousemove --window $wid 800 700 sleep 0.3 keydown ctrl+q sleep 0.4 keyup ctrl+q; "
                            "sleep 0.3; touch \"" + (dir / "keyed").string() +
                            "\"; wait $pid";
  std::ofstream(dir / "drag.sh") << inner << "\n";
  const test::CliResult r = test::run_shell("ulimit -c 0; LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s \"-screen 0 1280x800x24\" sh \"" +
                                            (dir / "drag.sh").string() + "\" 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const test::Png before = test::read_png(dir / "before.png"), after = test::read_png(dir / "after.png");
  ASSERT_EQ(before.w, 1280);
  ASSERT_EQ(after.w, 1280);
  // Along the drag (its ends aside, where the round dab starts and stops), every pixel changed.
  int changed = 0, longest_gap = 0, gap = 0, total = 0;
  for (int x = kDragX0 + 10; x <= kDragX1 - 10; ++x) {
    const uint8_t *a = before.at(x, kDragY), *b = after.at(x, kDragY);
    const int d = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
    ++total;
    if (d > 60) {
      ++changed;
      gap = 0;
    } else {
      longest_gap = std::max(longest_gap, ++gap);
    }
  }
  EXPECT_GT(changed, total * 95 / 100) << "the band along the drag has gaps";
  EXPECT_LT(longest_gap, 6) << "a gap of " << longest_gap << " px in the painted band";
  const json q = read_json(dir / "ctrl_q.json");
  EXPECT_TRUE(q.value("unsaved_dialog", false)) << "Ctrl+Q with unsaved painting asks first: " << q.dump();
  // 4534447 typed into the clipping-plane slider (Ctrl+click) stays in its range.
  EXPECT_NEAR(q.value("cut", -1.0), 0.95, 1e-6) << "the typed value is clamped to the slider's end: " << q.dump();
}

}  // namespace
}  // namespace curvy

namespace curvy {
namespace {

// measure_strokes through the window's input path with regeneration on: every
// stroke's new support layers are drawn, and the figures are written.
TEST(StudioLiveFeedback, MeasureStrokesWritesTheFigures) {
  CURVY_SKIP_WITHOUT_XVFB();
  const fs::path dir = test::temp_dir("studio_strokes");
  const json script = json::array({
      json{{"set", {{"model.scale", 25}, {"model.up", "y"}, {"print.layer_height", 0.3},
                    {"print.first_layer_height", 0.3}}}},
      json{{"open", test::shared_model("bunny.obj").string()}},
      json{{"view", {{"fit", true}}}},
      json{{"generate", json::object()}},
      json{{"measure_strokes", {{"n", 4}, {"out", (dir / "strokes.json").string()}}}},
      json{{"ui_state", {{"out", (dir / "after.json").string()}}}},
  });
  const test::CliResult r = run_studio(write_script(dir, script));
  ASSERT_EQ(r.code, 0) << r.out;
  const json m = read_json(dir / "strokes.json");
  EXPECT_EQ(m.value("strokes", 0), 4);
  EXPECT_EQ(m.value("drawn", 0) + m.value("unchanged", 0), 4) << m.dump();
  EXPECT_GE(m.value("drawn", 0), 3) << m.dump();
  for (const char* k : {"median_s", "p95_s", "max_s"}) EXPECT_GT(m.value(k, 0.0), 0.0) << k;
  EXPECT_LE(m.value("median_s", 0.0), m.value("p95_s", 0.0));
  EXPECT_LE(m.value("p95_s", 0.0), m.value("max_s", 0.0));
  EXPECT_TRUE(read_json(dir / "after.json").value("modified", false)) << "the strokes are the user's now";
}

}  // namespace
}  // namespace curvy
