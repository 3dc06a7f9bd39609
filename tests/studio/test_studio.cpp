// Curvy Studio under Xvfb with Mesa's software OpenGL: one scripted session
// (open the bunny, paint a stroke, undo, redo, generate supports, scrub to a
// layer, export, screenshots, fps), then checks of what it wrote, parsed back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "curvy/gcode/reader.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/raycast.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/settings/schema.hpp"
#include "studio_harness.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace curvy {
namespace {

using test::have_xvfb;
using test::Png;
using test::read_json;
using test::read_png;
using test::run_studio;
using test::write_script;

// The session every test below reads.
constexpr double kScale = 25;      // bunny file units -> mm (39 mm tall)
constexpr double kRadiusMm = 4;
class StudioSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!have_xvfb()) return;
    dir_ = test::temp_dir("studio_session");
    TriangleMesh bunny = load_mesh(model());
    validate_and_repair(bunny, "bunny");
    // The stroke goes on the vertex at the front (largest file z: the face, seen by the default view).
    center_ = bunny.vertices[0];
    for (const Vec3d& v : bunny.vertices)
      if (v.z > center_.z) center_ = v;
    // Lay flat on the face whose centre has the largest file x (the back of the bunny).
    for (size_t f = 0; f < bunny.faces.size(); ++f) {
      const Vec3d c = (bunny.vertices[bunny.faces[f][0]] + bunny.vertices[bunny.faces[f][1]] +
                       bunny.vertices[bunny.faces[f][2]]) * (1.0 / 3);
      if (f == 0 || c.x > flat_point_.x) flat_point_ = c, flat_face_ = f;
    }
    const json script = json::array({
        json{{"set", {{"model.scale", kScale}, {"model.up", "y"}, {"print.layer_height", 0.3},
                      {"print.first_layer_height", 0.3}}}},
        json{{"open", model().string()}},
        json{{"save_quality", (dir_ / "q0.ply").string()}},
        json{{"view", {{"mode", "saliency"}, {"scale", "percentile"}}}},
        json{{"screenshot", (dir_ / "saliency.png").string()}},
        json{{"view", {{"mode", "quality"}}}},
        json{{"paint", {{"points", {{center_.x, center_.y, center_.z}}}, {"radius", kRadiusMm}, {"value", 1.0}}}},
        json{{"save_quality", (dir_ / "painted.ply").string()}},
        json{{"screenshot", (dir_ / "painted.png").string()}},
        json{{"undo", json::object()}},
        json{{"save_quality", (dir_ / "undone.ply").string()}},
        json{{"redo", json::object()}},
        json{{"save_quality", (dir_ / "redone.ply").string()}},
        json{{"generate", json::object()}},
        json{{"stats", {{"out", (dir_ / "stats.json").string()}}}},
        json{{"layer", 40}},
        json{{"screenshot", (dir_ / "layer.png").string()}},
        json{{"layer_view", {{"open", true}, {"B", true}}}},
        json{{"screenshot", (dir_ / "layer_view.png").string()}},
        json{{"layer_view", {{"open", false}}}},
        json{{"export_gcode", (dir_ / "out.gcode").string()}},
        json{{"save_project", (dir_ / "project.json").string()}},
        json{{"open", (dir_ / "project.json").string()}},
        json{{"save_quality", (dir_ / "reopened.ply").string()}},
        json{{"measure_fps", {{"seconds", 1}, {"out", (dir_ / "fps.json").string()}}}},
        // Q = 0 everywhere (one dab far larger than the model), then the same figures.
        json{{"paint", {{"points", {{center_.x, center_.y, center_.z}}}, {"radius", 1e5}, {"value", 0.0}}}},
        json{{"generate", json::object()}},
        json{{"stats", {{"out", (dir_ / "stats_q0.json").string()}}}},
        // Orientation: by hand, lay flat on a picked face, undo.
        json{{"rotate", {{"x", 90}, {"y", 0}, {"z", 30}}}},
        json{{"save_project", (dir_ / "rotated.json").string()}},
        json{{"lay_flat", {{"point", {flat_point_.x, flat_point_.y, flat_point_.z}}}}},
        json{{"save_project", (dir_ / "flat.json").string()}},
        json{{"undo", json::object()}},
        json{{"save_project", (dir_ / "flat_undone.json").string()}},
    });
    result_ = run_studio(write_script(dir_, script));
  }
  void SetUp() override {
    CURVY_SKIP_WITHOUT_XVFB();
    ASSERT_EQ(result_.code, 0) << result_.out;
  }
  static fs::path model() { return test::shared_models_dir() / "bunny.obj"; }
  static std::vector<float> quality(const std::string& name) { return load_mesh(dir_ / name).quality; }

  static inline fs::path dir_;
  static inline Vec3d center_, flat_point_;
  static inline size_t flat_face_ = 0;
  static inline test::CliResult result_;
};

TEST_F(StudioSession, StrokeChangesQualityUnderTheBrushOnly) {
  const TriangleMesh painted = load_mesh(dir_ / "painted.ply");
  const std::vector<float> q0 = quality("q0.ply");
  ASSERT_EQ(painted.quality.size(), q0.size());
  ASSERT_EQ(painted.vertices.size(), q0.size());
  const double r = kRadiusMm / kScale;  // the brush radius in file units
  size_t changed = 0, inside = 0;
  for (size_t v = 0; v < q0.size(); ++v) {
    const double d = norm(painted.vertices[v] - center_);
    if (d > r * (1 + 1e-6)) {
      ASSERT_EQ(painted.quality[v], q0[v]) << "vertex " << v << " at " << d / r << " radii changed";
      continue;
    }
    // One dab with strength 1 and the brush's smooth falloff (1 - 3t^2 + 2t^3, t = d/r).
    const double t = d / r, w = 1 - 3 * t * t + 2 * t * t * t;
    EXPECT_NEAR(painted.quality[v], q0[v] + w * (1 - q0[v]), 1e-5) << "vertex " << v << " at " << t << " radii";
    if (t < 0.5) ++inside;
    changed += painted.quality[v] != q0[v] ? 1 : 0;
  }
  EXPECT_GT(inside, 5u);
  EXPECT_GE(changed, inside);
}

TEST_F(StudioSession, UndoRestoresAndRedoReapplies) {
  EXPECT_EQ(quality("undone.ply"), quality("q0.ply"));
  EXPECT_EQ(quality("redone.ply"), quality("painted.ply"));
  EXPECT_NE(quality("painted.ply"), quality("q0.ply"));
}

TEST_F(StudioSession, ExportedGcodeHasSupportExtrusions) {
  const ParsedGcode g = parse_gcode_file(dir_ / "out.gcode");
  EXPECT_GT(g.layer_z.size(), 40u);
  double support_mm = 0, object_mm = 0;
  for (const auto& m : g.moves) {
    if (!m.extrudes() || m.xy_length() <= 0) continue;
    (m.type.rfind("Support", 0) == 0 ? support_mm : object_mm) += m.xy_length();
  }
  EXPECT_GT(support_mm, 100.0) << "the bunny's chin and tail need support";
  EXPECT_GT(object_mm, support_mm);
}

TEST_F(StudioSession, ScreenshotsShowTheColouredModel) {
  for (const char* name : {"saliency.png", "painted.png", "layer.png"}) {
    const Png img = read_png(dir_ / name);
    ASSERT_EQ(img.w, 1280) << name;
    ASSERT_EQ(img.h, 800) << name;
    // Coloured pixels (the Q / saliency ramp, the support paths) in the 3D view,
    // right of the 340-px panel; the background and the bed are grey.
    size_t coloured = 0, total = 0;
    double sum = 0, sum2 = 0;
    for (int y = 40; y < img.h; ++y)
      for (int x = 350; x < img.w; ++x) {
        const uint8_t* p = &img.rgb[(size_t(y) * size_t(img.w) + size_t(x)) * 3];
        const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
        coloured += spread > 60 ? 1 : 0;
        sum += p[0];
        sum2 += double(p[0]) * p[0];
        ++total;
      }
    const double mean = sum / double(total), var = sum2 / double(total) - mean * mean;
    EXPECT_GT(var, 50.0) << name << " is blank";
    EXPECT_GT(double(coloured) / double(total), 0.02) << name << " shows no coloured model";
  }
  // The stroke (Q = 1 is red) is visible after painting.
  const Png img = read_png(dir_ / "painted.png");
  size_t red = 0;
  for (size_t k = 0; k + 2 < img.rgb.size(); k += 3) red += img.rgb[k] > 180 && img.rgb[k + 1] < 90 && img.rgb[k + 2] < 90;
  EXPECT_GT(red, 200u) << "the painted spot is not on the screenshot";
}

TEST_F(StudioSession, ProjectAndFpsFilesAreWritten) {
  std::ifstream in(dir_ / "project.json");
  const json p = json::parse(in);
  EXPECT_EQ(p.at("format"), "curvy-project");
  EXPECT_EQ(p.at("quality").size(), quality("redone.ply").size());
  EXPECT_EQ(quality("reopened.ply"), quality("redone.ply")) << "the project reopens with its Q";
  std::ifstream f(dir_ / "fps.json");
  const json fps = json::parse(f);
  EXPECT_GT(fps.at("fps").get<double>(), 0.0);
  EXPECT_GT(fps.at("frames").get<long>(), 0);
}

TEST_F(StudioSession, StatsCompareCurvyWithTheZigzagBaseline) {
  const json painted = read_json(dir_ / "stats.json"), q0 = read_json(dir_ / "stats_q0.json");
  for (const json* j : {&painted, &q0}) {
    EXPECT_EQ(j->at("mode"), "curvy");
    for (const char* pattern : {"curvy", "zigzag"}) {
      const json& f = j->at(pattern);
      for (const char* key : {"support_filament_mm", "support_filament_g", "total_filament_g", "print_time_s",
                              "support_length_mm", "contact_area_mm2"})
        EXPECT_GT(f.at(key).get<double>(), 0.0) << pattern << " " << key;
      EXPECT_LT(f.at("support_filament_g").get<double>(), f.at("total_filament_g").get<double>()) << pattern;
      EXPECT_LE(f.at("contact_high_q_mm2").get<double>(), f.at("contact_area_mm2").get<double>()) << pattern;
      EXPECT_LT(f.at("contact_area_mm2").get<double>(),
                f.at("support_length_mm").get<double>() * 0.5) << pattern << ": contact is the top of the support only";
      // How the support is broken up: shown for both, and the same as the path lengths say.
      const double per_layer = f.at("support_paths_per_layer").get<double>(), mean = f.at("support_mean_path_mm").get<double>();
      EXPECT_GE(per_layer, 1.0) << pattern;
      EXPECT_GT(mean, 0.0) << pattern;
      EXPECT_GE(f.at("support_short_length_fraction").get<double>(), 0.0) << pattern;
      EXPECT_LE(f.at("support_short_length_fraction").get<double>(), 1.0) << pattern;
      EXPECT_GT(f.at("support_time_s").get<double>(), 0.0) << pattern;
      EXPECT_LT(f.at("support_time_s").get<double>(), f.at("print_time_s").get<double>()) << pattern;
    }
    EXPECT_LE(j->at("view_seconds").get<double>(), j->at("seconds").get<double>());
  }
  // The baseline reads no Q: the same zigzag for both.
  EXPECT_DOUBLE_EQ(painted["zigzag"]["support_filament_mm"].get<double>(), q0["zigzag"]["support_filament_mm"].get<double>());
  // At Q = 0 nothing is high quality, and curvy is at d_max everywhere: no denser than
  // the painted design, whose face and salient parts (Q near 1) get support at d_min.
  EXPECT_EQ(q0["curvy"]["contact_high_q_mm2"].get<double>(), 0.0);
  EXPECT_EQ(q0["zigzag"]["contact_high_q_mm2"].get<double>(), 0.0);
  EXPECT_LT(q0["curvy"]["support_filament_mm"].get<double>(), painted["curvy"]["support_filament_mm"].get<double>());
  EXPECT_GT(painted["curvy"]["contact_high_q_mm2"].get<double>(), 0.0);
  EXPECT_GT(painted["zigzag"]["contact_high_q_mm2"].get<double>(), 0.0);
  // Curvy at Q = 0 takes at most 1.3 times the zigzag's material at the same d_max
  // (connectors away from the object only where they are short against the lines they
  // join), and prints in at most 1.05 times its time (the paper's +2%, Sec. 4.1).
  EXPECT_LE(q0["curvy"]["support_filament_mm"].get<double>(), 1.3 * q0["zigzag"]["support_filament_mm"].get<double>());
  EXPECT_LE(q0["curvy"]["print_time_s"].get<double>(), 1.05 * q0["zigzag"]["print_time_s"].get<double>());
}

TEST_F(StudioSession, RotationAndLayFlatFromAScript) {
  const Project rotated = load_project(dir_ / "rotated.json");
  EXPECT_EQ(rotated.settings.model.rotate_deg, (std::array<double, 3>{90, 0, 30}));
  const Project flat = load_project(dir_ / "flat.json");
  TriangleMesh m = load_mesh(model());
  validate_and_repair(m, "bunny");
  place_on_bed(m, placement_options(flat.settings));
  const Vec3d n = m.face_normal(flat_face_);
  EXPECT_LT(n.z / norm(n), -0.999999) << "the picked face points down";
  EXPECT_EQ(load_project(dir_ / "flat_undone.json").settings.model.rotate_deg, rotated.settings.model.rotate_deg);
}

TEST_F(StudioSession, LayerViewScreenshotShowsTheFields) {
  const Png img = read_png(dir_ / "layer_view.png");
  ASSERT_EQ(img.w, 1280);
  const Png plain = read_png(dir_ / "layer.png");
  ASSERT_EQ(plain.w, img.w);
  // The 2D view's window (top right) differs from the same frame without it, and shows D's reds.
  size_t differ = 0, reddish = 0;
  for (int y = 40; y < img.h; ++y)
    for (int x = img.w - 560; x < img.w; ++x) {
      const size_t k = (size_t(y) * size_t(img.w) + size_t(x)) * 3;
      differ += std::abs(int(img.rgb[k]) - int(plain.rgb[k])) > 30;
      reddish += img.rgb[k] > 150 && img.rgb[k + 1] < img.rgb[k] - 40 && img.rgb[k + 2] < img.rgb[k] - 40;
    }
  EXPECT_GT(differ, 20000u) << "no layer view window";
  EXPECT_GT(reddish, 200u) << "no density field";
}

// A coarse CAD model: castle.stl's towers are 50 mm tall sliver triangles, so a
// stroke has no vertex to paint until the Studio refines the mesh under the brush.
constexpr double kCastleRadius = 3;  // mm (castle.stl is in mm)
class CoarseStudioSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!have_xvfb()) return;
    dir_ = test::temp_dir("studio_coarse");
    TriangleMesh castle = load_mesh(model());
    validate_and_repair(castle, "castle");
    // The largest wall face turned to -Y (towards the camera set below), and its centre.
    size_t wall = 0;
    double best = 0;
    for (size_t f = 0; f < castle.faces.size(); ++f) {
      const Vec3d n = normalized(castle.face_normal(f));
      if (n.y < -0.8 && castle.face_area(f) > best) best = castle.face_area(f), wall = f;
    }
    const Face& t = castle.faces[wall];
    const Vec3d c = (castle.vertices[t[0]] + castle.vertices[t[1]] + castle.vertices[t[2]]) / 3.0;
    stroke_ = {c + Vec3d{0, 0, -3}, c, c + Vec3d{0, 0, 3}};  // along the (vertical) face
    // The underside of a ledge: a face turned down above the bed.
    for (size_t f = 0; f < castle.faces.size(); ++f) {
      const Face& u = castle.faces[f];
      const Vec3d m = (castle.vertices[u[0]] + castle.vertices[u[1]] + castle.vertices[u[2]]) / 3.0;
      if (normalized(castle.face_normal(f)).z < -0.99 && m.z > 5) {
        ledge_ = m;
        break;
      }
    }
    json points = json::array();
    for (const Vec3d& p : stroke_) points.push_back({p.x, p.y, p.z});
    const json script = json::array({
        json{{"set", {{"print.layer_height", 0.3}, {"print.first_layer_height", 0.3}}}},
        json{{"open", model().string()}},
        json{{"save_quality", (dir_ / "q0.ply").string()}},
        json{{"view", {{"mode", "quality"}, {"yaw_deg", -90}, {"pitch_deg", 15}}}},
        json{{"paint", {{"points", points}, {"radius", kCastleRadius}, {"value", 1.0}, {"falloff", "constant"}}}},
        json{{"save_quality", (dir_ / "painted.ply").string()}},
        json{{"screenshot", (dir_ / "coarse_painted.png").string()}},
        json{{"undo", json::object()}},
        json{{"save_quality", (dir_ / "undone.ply").string()}},
        json{{"redo", json::object()}},
        json{{"save_quality", (dir_ / "redone.ply").string()}},
        // From below, a circle on overhangs only: the ledge's underside, not the walls around it.
        json{{"paint", {{"points", {{ledge_.x, ledge_.y, ledge_.z}}}, {"radius", 4}, {"value", 1.0},
                        {"shape", "circle"}, {"overhangs_only", true}, {"view_dir", {0, 0, 1}}}}},
        json{{"save_quality", (dir_ / "ledge.ply").string()}},
        json{{"save_project", (dir_ / "castle.json").string()}},
        json{{"generate", json::object()}},
        json{{"export_gcode", (dir_ / "castle.gcode").string()}},
        json{{"open", (dir_ / "castle.json").string()}},
        json{{"save_quality", (dir_ / "reopened.ply").string()}},
    });
    result_ = run_studio(write_script(dir_, script));
  }
  void SetUp() override {
    CURVY_SKIP_WITHOUT_XVFB();
    ASSERT_EQ(result_.code, 0) << result_.out;
  }
  static fs::path model() { return test::shared_models_dir() / "castle.stl"; }
  static double stroke_distance(const Vec3d& p) {
    double d = 1e300;
    for (const Vec3d& s : stroke_) d = std::min(d, norm(p - s));
    return d;
  }

  static inline fs::path dir_;
  static inline std::vector<Vec3d> stroke_;
  static inline Vec3d ledge_;
  static inline test::CliResult result_;
};

TEST_F(CoarseStudioSession, StrokeRefinesTheMeshAndChangesQualityThereOnly) {
  const TriangleMesh q0 = load_mesh(dir_ / "q0.ply"), painted = load_mesh(dir_ / "painted.ply");
  ASSERT_EQ(q0.quality.size(), q0.vertices.size());
  ASSERT_EQ(painted.quality.size(), painted.vertices.size());
  // Before: no vertex under the brush, so there is nothing to paint without refinement.
  size_t before_inside = 0;
  for (const Vec3d& v : q0.vertices) before_inside += stroke_distance(v) <= kCastleRadius ? 1 : 0;
  EXPECT_LT(before_inside, 3u);
  EXPECT_GT(painted.vertices.size(), q0.vertices.size()) << "the stroke refined the mesh";
  size_t inside = 0;
  for (size_t v = 0; v < painted.vertices.size(); ++v) {
    const double d = stroke_distance(painted.vertices[v]);
    if (d <= kCastleRadius * (1 - 1e-6)) {
      ASSERT_EQ(painted.quality[v], 1.0f) << "vertex " << v << " under the stroke";
      ++inside;
    } else if (v < q0.vertices.size()) {
      ASSERT_EQ(painted.vertices[v], q0.vertices[v]) << "old vertices keep their index";
      if (d > kCastleRadius * (1 + 1e-6)) {
        ASSERT_EQ(painted.quality[v], q0.quality[v]) << "vertex " << v;
      }
    }
  }
  EXPECT_GT(inside, 20u);
  // The saved mesh is closed and manifold: it slices as it is.
  TriangleMesh m = painted;
  EXPECT_TRUE(validate_and_repair(m, "painted.ply").closed());
  EXPECT_EQ(m.faces.size(), painted.faces.size());
}

TEST_F(CoarseStudioSession, UndoRemovesTheRefinementAndRedoBringsItBack) {
  const TriangleMesh q0 = load_mesh(dir_ / "q0.ply"), undone = load_mesh(dir_ / "undone.ply");
  const TriangleMesh painted = load_mesh(dir_ / "painted.ply"), redone = load_mesh(dir_ / "redone.ply");
  EXPECT_EQ(undone.vertices.size(), q0.vertices.size());
  EXPECT_EQ(undone.faces.size(), q0.faces.size());
  EXPECT_EQ(undone.quality, q0.quality);
  EXPECT_EQ(redone.vertices.size(), painted.vertices.size());
  EXPECT_EQ(redone.quality, painted.quality);
}

TEST_F(CoarseStudioSession, CircleOnOverhangsOnlyPaintsTheLedgeUnderside) {
  const TriangleMesh before = load_mesh(dir_ / "redone.ply"), after = load_mesh(dir_ / "ledge.ply");
  ASSERT_GE(after.vertices.size(), before.vertices.size());
  // Vertices of faces that need support (45 degrees, not on the bed).
  std::vector<char> on_overhang(after.vertices.size(), 0);
  for (size_t f = 0; f < after.faces.size(); ++f) {
    const Face& t = after.faces[f];
    const bool bed = after.vertices[t[0]].z < 0.01 && after.vertices[t[1]].z < 0.01 && after.vertices[t[2]].z < 0.01;
    if (!bed && -normalized(after.face_normal(f)).z > std::sin(deg_to_rad(45)))
      for (uint32_t v : t) on_overhang[v] = 1;
  }
  size_t changed = 0;
  for (size_t v = 0; v < before.vertices.size(); ++v) {
    if (after.quality[v] == before.quality[v]) continue;
    ++changed;
    EXPECT_TRUE(on_overhang[v]) << "vertex " << v << " at z " << after.vertices[v].z << " is on no overhang";
  }
  for (size_t v = before.vertices.size(); v < after.vertices.size(); ++v)
    if (after.quality[v] == 1.0f) ++changed;
  EXPECT_GT(changed, 3u);
}

TEST_F(CoarseStudioSession, SavedQualityPlySlicesWithSupportsAndTheProjectKeepsTheMesh) {
  // `curvy slice` takes the refined quality PLY as it is (Q from the file).
  const fs::path out = dir_ / "from_ply.gcode";
  const test::CliResult r = test::run_cli("slice \"" + (dir_ / "ledge.ply").string() + "\" -o \"" + out.string() +
                                          "\" --supports --set print.layer_height=0.3 --set print.first_layer_height=0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const fs::path& g : {out, dir_ / "castle.gcode"}) {
    const ParsedGcode p = parse_gcode_file(g);
    double support_mm = 0;
    for (const auto& m : p.moves)
      if (m.extrudes() && m.type.rfind("Support", 0) == 0) support_mm += m.xy_length();
    EXPECT_GT(support_mm, 50.0) << g << ": the castle's ledges need support";
  }
  const TriangleMesh reopened = load_mesh(dir_ / "reopened.ply"), ledge = load_mesh(dir_ / "ledge.ply");
  EXPECT_EQ(reopened.vertices.size(), ledge.vertices.size()) << "the project reopens with the refined mesh";
  EXPECT_EQ(reopened.quality, ledge.quality);
}

// A new user's mistakes and a crash: a bad file and a bad setting show an error dialog
// and the window goes on; the circle brush paints what the camera sees, not the faces
// hidden behind; the autosave of a session that crashed is offered back and restores it.
class StudioRobustness : public ::testing::Test {
 protected:
  /// All surface hits along o + t d (t ascending), with the faces hit.
  static std::vector<std::pair<double, uint32_t>> hits(const RayCaster& rc, const Vec3d& o, const Vec3d& d) {
    std::vector<std::pair<double, uint32_t>> out;
    double t = 0;
    while (const auto h = rc.cast(o, d, 1e300, t + 1e-6)) {
      out.push_back({h->t, h->face});
      t = h->t;
    }
    return out;
  }
  static void SetUpTestSuite() {
    if (!have_xvfb()) return;
    dir_ = test::temp_dir("studio_robust");
    state_ = dir_ / "state";
    fs::create_directories(state_);
    std::ofstream(dir_ / "bad.stl") << "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0\n";
    std::ofstream(dir_ / "broken.json") << "{\"format\": \"curvy-project\", \"quality\": [";
    // The bunny placed as the Studio places it (same vertex order as the file).
    file_ = load_mesh(test::shared_models_dir() / "bunny.obj");
    validate_and_repair(file_, "bunny");
    Settings s;
    apply_setting(s, "model.scale", "25");
    apply_setting(s, "model.up", "y");
    placed_ = file_;
    place_on_bed(placed_, placement_options(s));
    // A horizontal view through two layers of the bunny (the ears, or the head before the
    // body): every ray of the brush's cylinder meets the front part first, and the axis
    // then meets a face turned to the camera well behind it (hidden, but facing).
    const RayCaster rc(placed_);
    const BBox3d b = placed_.bbox();
    double best = 0;
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * M_PI * k / 24;
      const Vec3d d{std::cos(a), std::sin(a), 0};
      const Vec3d side{-d.y, d.x, 0};
      const Vec3d o0 = b.center() - d * b.diagonal();
      for (int i = -20; i <= 20; ++i)
        for (int j = 1; j < 40; ++j) {
          const Vec3d o = o0 + side * (i * b.diagonal() / 40) + Vec3d{0, 0, b.min.z - b.center().z + j * (b.max.z - b.min.z) / 40};
          const auto h = hits(rc, o, d);
          if (h.size() < 4 || !(dot(normalized(placed_.face_normal(h[2].second)), d) < -0.3)) continue;
          const double gap = h[2].first - h[1].first;
          if (gap < 2 || h[1].first - h[0].first < 1) continue;
          // The whole cylinder is covered by the front part, which ends before the axis's hidden hit.
          bool covered = true;
          for (int m = 0; m < 12 && covered; ++m) {
            const double c = 2 * M_PI * m / 12;
            const Vec3d up{0, 0, 1};
            const Vec3d off = side * (kCircleMm * std::cos(c)) + up * (kCircleMm * std::sin(c));
            const auto hm = hits(rc, o + off, d);
            covered = hm.size() >= 2 && hm[1].first < h[2].first - 1.5 && hm[0].first > h[0].first - kCircleMm;
          }
          if (covered && gap > best) {
            best = gap;
            view_ = d;
            origin_ = o;
            front_t_ = h[0].first;
            hidden_t_ = h[2].first;
            const Face& f = placed_.faces[h[0].second];
            // The first hit in the file's coordinates: the same barycentrics on the file mesh.
            const auto hit = rc.cast(o, d);
            center_file_ = file_.vertices[f[0]] * (1 - hit->u - hit->v) + file_.vertices[f[1]] * hit->u +
                           file_.vertices[f[2]] * hit->v;
          }
        }
    }
    if (best == 0) return;  // the test reports it
    auto circle = [&](bool visible_only) {
      return json{{"paint", {{"points", {{center_file_.x, center_file_.y, center_file_.z}}}, {"radius", kCircleMm},
                             {"value", 1.0}, {"strength", 1.0}, {"shape", "circle"}, {"visible_only", visible_only},
                             {"refine", false}, {"view_dir", {view_.x, view_.y, view_.z}}}}};
    };
    const json crash = json::array({
        json{{"set", {{"model.scale", 25}, {"model.up", "y"}}}},
        json{{"expect_error", {{"action", {{"open", (dir_ / "bad.stl").string()}}}, {"contains", "bad.stl"}}}},
        json{{"screenshot", (dir_ / "bad_file.png").string()}},
        json{{"dismiss_error", json::object()}},
        json{{"expect_error", {{"action", {{"set", {{"support.d_max", -3}}}}}, {"contains", "support.d_max"}}}},
        json{{"screenshot", (dir_ / "bad_setting.png").string()}},
        json{{"dismiss_error", json::object()}},
        json{{"expect_error", {{"action", {{"open", (dir_ / "missing.obj").string()}}}, {"contains", "missing.obj"}}}},
        json{{"dismiss_error", json::object()}},
        json{{"expect_error", {{"action", {{"open", (dir_ / "broken.json").string()}}}, {"contains", "broken.json"}}}},
        json{{"dismiss_error", json::object()}},
        json{{"expect_error", {{"action", {{"set", {{"support.no_such_key", 1}}}}}, {"contains", "no_such_key"}}}},
        json{{"dismiss_error", json::object()}},
        json{{"open", (test::shared_models_dir() / "bunny.obj").string()}},
        json{{"save_quality", (dir_ / "q0.ply").string()}},
        circle(false),
        json{{"save_quality", (dir_ / "through.ply").string()}},
        json{{"undo", json::object()}},
        circle(true),
        json{{"save_quality", (dir_ / "visible.ply").string()}},
        json{{"wait_autosave", json::object()}},
        json{{"crash", json::object()}},
    });
    const std::string env = "CURVY_STUDIO_STATE_DIR=\"" + state_.string() + "\"";
    crashed_ = run_studio(write_script(dir_, crash), env);
    autosave_existed_ = fs::exists(state_ / "autosave.json");
    if (autosave_existed_) autosave_ = load_project(state_ / "autosave.json");
    const json restore = json::array({
        json{{"restore", true}},
        json{{"save_quality", (dir_ / "restored.ply").string()}},
    });
    fs::create_directories(dir_ / "second");
    restored_ = run_studio(write_script(dir_ / "second", restore), env);
  }
  void SetUp() override {
    CURVY_SKIP_WITHOUT_XVFB();
  }
  static constexpr double kCircleMm = 2;
  static inline fs::path dir_, state_;
  static inline TriangleMesh file_, placed_;
  static inline Vec3d view_, origin_, center_file_;
  static inline double front_t_ = 0, hidden_t_ = 0;
  static inline test::CliResult crashed_, restored_;
  static inline bool autosave_existed_ = false;
  static inline Project autosave_;
};

TEST_F(StudioRobustness, BadFilesAndBadSettingsShowAnErrorDialogAndTheWindowGoesOn) {
  ASSERT_GT(hidden_t_, 0.0) << "no view through two layers of the bunny found";
  // The script got past both mistakes (to the crash at its end) and the dialogs named them.
  EXPECT_NE(crashed_.out.find("crashing on purpose"), std::string::npos) << crashed_.out;
  EXPECT_NE(crashed_.out.find("bad.stl"), std::string::npos) << crashed_.out;
  for (const char* named : {"support.d_max", "missing.obj", "broken.json", "no_such_key"})
    EXPECT_NE(crashed_.out.find(named), std::string::npos) << named << ": " << crashed_.out;
  // The dialog is on the screenshot: a lighter box over the dark view, centred.
  const Png img = read_png(dir_ / "bad_file.png");
  ASSERT_EQ(img.w, 1280);
  size_t text = 0;
  for (int y = 300; y < 500; ++y)
    for (int x = 400; x < 880; ++x) {
      const uint8_t* p = &img.rgb[(size_t(y) * size_t(img.w) + size_t(x)) * 3];
      text += p[0] > 200 && p[1] > 200 && p[2] > 200;
    }
  EXPECT_GT(text, 100u) << "no dialog text in the middle of the window";
}

TEST_F(StudioRobustness, CircleBrushDoesNotPaintTheHiddenSide) {
  ASSERT_GT(hidden_t_, 0.0) << "no view through two layers of the bunny found";
  const std::vector<float> q0 = load_mesh(dir_ / "q0.ply").quality;
  const std::vector<float> through = load_mesh(dir_ / "through.ply").quality;
  const std::vector<float> visible = load_mesh(dir_ / "visible.ply").quality;
  ASSERT_EQ(q0.size(), placed_.vertices.size());
  ASSERT_GE(through.size(), q0.size());
  ASSERT_GE(visible.size(), q0.size());
  size_t front_through = 0, front_visible = 0, hidden_through = 0, hidden_visible = 0;
  for (size_t v = 0; v < q0.size(); ++v) {
    const Vec3d rel = placed_.vertices[v] - origin_;
    const double t = dot(rel, view_);
    const Vec3d radial = rel - view_ * t;
    if (norm(radial) > kCircleMm) continue;
    const bool front = t < front_t_ + 1.0, hidden = t > hidden_t_ - 1.0;
    if (front) front_through += through[v] != q0[v], front_visible += visible[v] != q0[v];
    if (hidden) hidden_through += through[v] != q0[v], hidden_visible += visible[v] != q0[v];
  }
  EXPECT_GT(front_visible, 5u) << "the stroke paints the side the camera sees";
  EXPECT_EQ(front_visible, front_through);
  EXPECT_GT(hidden_through, 0u) << "without the occlusion test the circle reaches the hidden faces";
  EXPECT_EQ(hidden_visible, 0u) << "the circle painted faces hidden behind the front of the bunny";
}

TEST_F(StudioRobustness, AutosaveOfACrashedSessionIsOfferedAndRestored) {
  ASSERT_GT(hidden_t_, 0.0) << "no view through two layers of the bunny found";
  EXPECT_NE(crashed_.code, 0) << "the first run crashed on purpose";
  ASSERT_TRUE(autosave_existed_) << crashed_.out;
  const std::vector<float> visible = load_mesh(dir_ / "visible.ply").quality;
  EXPECT_EQ(autosave_.quality, visible) << "the autosave holds the last stroke";
  ASSERT_EQ(restored_.code, 0) << restored_.out;
  EXPECT_EQ(load_mesh(dir_ / "restored.ply").quality, visible);
  EXPECT_FALSE(fs::exists(state_ / "autosave.json")) << "a clean exit removes the autosave";
}

TEST(StudioScript, FailingActionIsNamedAndExitIsNonZero) {
  CURVY_SKIP_WITHOUT_XVFB();
  const fs::path dir = test::temp_dir("studio_fail");
  std::ofstream(dir / "bad.stl") << "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0\n";
  const json script = json::array({json{{"open", (dir / "bad.stl").string()}}});
  const test::CliResult r = run_studio(write_script(dir, script));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("action 1 (open)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad.stl"), std::string::npos) << r.out;

  const json bad_setting = json::array({json{{"set", {{"support.d_max", -3}}}}});
  const test::CliResult s = run_studio(write_script(dir, bad_setting));
  EXPECT_NE(s.code, 0);
  EXPECT_NE(s.out.find("action 1 (set)"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("support.d_max"), std::string::npos) << s.out;
}

}  // namespace
}  // namespace curvy
