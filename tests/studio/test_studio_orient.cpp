// Curvy Studio's stable poses under Xvfb: the list Optimise shows (against
// `curvy orient --candidates`), picking one, undo, and Place on face.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/quality/quality_io.hpp"
#include "studio_harness.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace curvy {
namespace {

/// A 20 x 20 x 10 mm box whose base is a shallow dome: the centre of the base is
/// 0.5 mm up, so each base triangle is 2.9 degrees off the hull's square facet.
void write_domed_box(const fs::path& p) {
  std::ofstream o(p);
  o << "v 0 0 0\nv 20 0 0\nv 20 20 0\nv 0 20 0\nv 0 0 10\nv 20 0 10\nv 20 20 10\nv 0 20 10\nv 10 10 0.5\n"
    << "f 1 9 2\nf 2 9 3\nf 3 9 4\nf 4 9 1\n"  // base, facing down
    << "f 5 6 7\nf 5 7 8\n"                    // top
    << "f 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
}

TriangleMesh placed(const fs::path& model, const fs::path& project) {
  TriangleMesh m = load_mesh(model);
  validate_and_repair(m, "model");
  place_on_bed(m, placement_options(load_project(project).settings));
  return m;
}

void expect_rotation(const fs::path& project, const json& rotate_deg, const char* what) {
  const std::array<double, 3> r = load_project(project).settings.model.rotate_deg;
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(r[k], rotate_deg[k].get<double>(), 1e-6) << what << ", axis " << k;
}

class StudioOrientSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::have_xvfb()) return;
    dir_ = test::temp_dir("studio_orient");
    write_domed_box(dir_ / "domed_box.obj");
    // The idler's largest face (on a flat side) and a base triangle of the box.
    TriangleMesh idler = load_mesh(idler_path());
    validate_and_repair(idler, "idler");
    for (size_t f = 0; f < idler.faces.size(); ++f)
      if (idler.face_area(f) > idler.face_area(big_face_)) big_face_ = f;
    const Face& b = idler.faces[big_face_];
    big_point_ = (idler.vertices[b[0]] + idler.vertices[b[1]] + idler.vertices[b[2]]) * (1.0 / 3);
    const json script = json::array({
        json{{"open", idler_path().string()}},
        json{{"view", {{"panel", {"Orientation"}}}}},
        json{{"save_quality", "q.ply"}},
        json{{"save_project", "start.json"}},
        json{{"orient_candidates", {{"n", 4}, {"out", "candidates.json"}}}},
        json{{"save_project", "best.json"}},
        json{{"pick_candidate", 2}},
        json{{"save_project", "picked.json"}},
        json{{"screenshot", "candidates.png"}},
        json{{"undo", json::object()}},
        json{{"save_project", "undone.json"}},
        json{{"undo", json::object()}},
        json{{"save_project", "undone_twice.json"}},
        json{{"place_on_face", {{"point", {big_point_.x, big_point_.y, big_point_.z}}}}},
        json{{"save_project", "on_face.json"}},
        // The box on its side, then put back onto one of the base's tilted triangles.
        json{{"open", (dir_ / "domed_box.obj").string()}},
        json{{"rotate", {{"x", 90}, {"y", 0}, {"z", 0}}}},
        json{{"place_on_face", {{"point", {20.0 / 3, 10.0 / 3, 0.5 / 3}}}}},
        json{{"save_project", "box.json"}},
    });
    std::ofstream(dir_ / "script.json") << script.dump(2);
    result_ = test::run_studio(dir_ / "script.json");
  }
  void SetUp() override {
    CURVY_SKIP_WITHOUT_XVFB();
    ASSERT_EQ(result_.code, 0) << result_.out;
  }
  static fs::path idler_path() { return test::shared_models_dir() / "extruder_idler.obj"; }
  static json candidates() { return json::parse(std::ifstream(dir_ / "candidates.json")); }

  static inline fs::path dir_;
  static inline size_t big_face_ = 0;
  static inline Vec3d big_point_;
  static inline test::CliResult result_;
};

TEST_F(StudioOrientSession, CandidatesAreTheBestStablePosesOfCurvyOrient) {
  const json shown = candidates();
  const test::CliResult cli = test::run_cli("orient \"" + idler_path().string() + "\" --quality \"" +
                                                (dir_ / "q.ply").string() + "\" --candidates 4 --json",
                                            false);
  ASSERT_EQ(cli.code, 0) << cli.out;
  const json lib = json::parse(cli.out);
  ASSERT_EQ(shown.size(), 4u);
  ASSERT_EQ(shown.size(), lib.size());
  for (size_t i = 0; i < lib.size(); ++i) {
    EXPECT_EQ(shown[i]["rank"], lib[i]["rank"]);
    for (const char* k : {"alpha_deg", "beta_deg", "score", "support_volume_mm3", "contact_high_q_mm2",
                          "bed_contact_mm2", "height_mm", "support_contact_mm2"})
      EXPECT_NEAR(shown[i][k].get<double>(), lib[i][k].get<double>(), 1e-9 * (1 + std::abs(lib[i][k].get<double>())))
          << "pose " << i + 1 << ": " << k;
    EXPECT_EQ(shown[i]["within_limits"], lib[i]["within_limits"]);
    EXPECT_GT(shown[i]["thumbnail"][0].get<int>(), 0) << "a thumbnail was rendered";
  }
}

TEST_F(StudioOrientSession, OptimiseTakesTheBestAndAClickTakesAnother) {
  const json c = candidates();
  ASSERT_GE(c.size(), 2u);
  expect_rotation(dir_ / "best.json", c[0]["rotate_deg"], "Optimise takes the best pose");
  expect_rotation(dir_ / "picked.json", c[1]["rotate_deg"], "pick_candidate 2 takes the second");
  // In that pose the model stands as tall as the list says.
  const TriangleMesh m = placed(idler_path(), dir_ / "picked.json");
  double zmin = 1e300, zmax = -1e300;
  for (const Vec3d& v : m.vertices) zmin = std::min(zmin, v.z), zmax = std::max(zmax, v.z);
  EXPECT_NEAR(zmax - zmin, c[1]["height_mm"].get<double>(), 1e-3);
  EXPECT_TRUE(fs::exists(dir_ / "candidates.png"));
}

TEST_F(StudioOrientSession, UndoReturnsToThePreviousPose) {
  expect_rotation(dir_ / "undone.json", candidates()[0]["rotate_deg"], "undo after the pick: the best pose");
  EXPECT_EQ(load_project(dir_ / "undone_twice.json").settings.model.rotate_deg,
            load_project(dir_ / "start.json").settings.model.rotate_deg)
      << "undo after Optimise: the pose before it";
}

TEST_F(StudioOrientSession, PlaceOnFacePutsTheClickedFaceOnTheBed) {
  const TriangleMesh m = placed(idler_path(), dir_ / "on_face.json");
  const Vec3d n = m.face_normal(big_face_);
  EXPECT_LT(n.z / norm(n), -0.9999) << "the clicked face points down";
  double zmin = 1e300;
  for (const Vec3d& v : m.vertices) zmin = std::min(zmin, v.z);
  for (uint32_t v : m.faces[big_face_]) EXPECT_NEAR(m.vertices[v].z, zmin, 0.01) << "and rests on the bed";
}

TEST_F(StudioOrientSession, PlaceOnFaceSnapsOntoTheHullFacetUnderTheClick) {
  const TriangleMesh m = placed(dir_ / "domed_box.obj", dir_ / "box.json");
  // The box rests on its base's square (the hull facet), not tipped 2.9 degrees onto
  // the clicked triangle: its top is level and its four base corners are on the bed.
  for (uint32_t v : {4u, 5u, 6u, 7u}) EXPECT_NEAR(m.vertices[v].z, 10.0, 1e-6) << "top corner " << v;
  for (uint32_t v : {0u, 1u, 2u, 3u}) EXPECT_NEAR(m.vertices[v].z, 0.0, 1e-6) << "base corner " << v;
}

}  // namespace
}  // namespace curvy
