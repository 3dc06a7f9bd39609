// The Studio's Document without a window: jobs on the worker thread, strokes
// and undo, orientation folded into model.rotate_deg, generation parsed back.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

#include "curvy/gcode/reader.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/options.hpp"
#include "document.hpp"
#include "rotation.hpp"
#include "test_support.hpp"

namespace curvy::studio {
namespace {

/// Waits for the running job like the UI loop does; returns its error ("" on success).
std::string finish(Document& d) {
  for (int k = 0; k < 6000 && d.busy(); ++k) {
    const std::string e = d.poll();
    if (!e.empty()) return e;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return d.poll();
}

TEST(StudioRotation, ComposedRotationPlacesAsTheOptimiserRotates) {
  const TriangleMesh file = load_mesh(test::shared_models_dir() / "u_overhang.obj");
  for (const auto& start : {std::array<double, 3>{0, 0, 0}, std::array<double, 3>{20, -35, 110}})
    for (const auto& [alpha, beta] : {std::pair{0.3, 1.1}, std::pair{-2.5, 2.9}, std::pair{1.0, kPi / 2}}) {
      PlacementOptions po;
      po.rotate_deg = start;
      TriangleMesh a = file;
      place_on_bed(a, po);
      orient_rotate_mesh(a, alpha, beta);  // what orient_placed_mesh does before re-placing
      place_on_bed(a, PlacementOptions{});
      po.rotate_deg = compose_orientation(start, alpha, beta);
      TriangleMesh b = file;
      place_on_bed(b, po);
      for (size_t v = 0; v < a.vertices.size(); ++v)
        ASSERT_LT(norm(a.vertices[v] - b.vertices[v]), 1e-6) << "vertex " << v << " alpha " << alpha;
    }
}

TEST(StudioDocument, OpenPaintUndoGenerateExport) {
  Document d;
  d.start_open(test::shared_models_dir() / "u_overhang.obj");
  EXPECT_TRUE(d.busy());
  ASSERT_EQ(finish(d), "");
  ASSERT_TRUE(d.has_model());
  const std::vector<float> q0 = d.quality();
  ASSERT_EQ(q0.size(), d.placed_mesh().vertices.size());
  EXPECT_NEAR(d.placed_mesh().bbox().min.z, 0.0, 1e-9) << "placed on the bed";

  // A ray straight down onto the ledge top picks a point; a stroke there changes Q.
  const BBox3d b = d.placed_mesh().bbox();
  const auto hit = d.pick({b.center().x, b.center().y, b.max.z + 10}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  const uint64_t qv = d.quality_version();
  d.begin_stroke();
  d.dab(d.file_point(*hit), 30, 1.0f, 1.0, BrushMode::Paint);
  d.end_stroke();
  EXPECT_GT(d.quality_version(), qv);
  EXPECT_NE(d.quality(), q0);
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.quality(), q0);
  ASSERT_TRUE(d.redo());

  EXPECT_THROW(d.set_setting("support.d_max", "-1"), Error);
  d.set_setting("print.layer_height", "0.3");
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  ASSERT_NE(d.preview(), nullptr);
  EXPECT_FALSE(d.preview_stale());
  bool support = false;
  for (const auto& l : d.preview()->layers)
    support = support || l.has(PathRole::Support);
  EXPECT_TRUE(support) << "the U's ledge is supported";
  const auto out = test::temp_dir("studio_doc") / "u.gcode";
  d.export_gcode(out);
  const ParsedGcode g = parse_gcode_file(out);
  EXPECT_EQ(g.layer_z.size(), d.preview()->layers.size());
  d.set_setting("support.d_max", "3");
  EXPECT_TRUE(d.preview_stale());
}

/// One stroke of `value` straight down onto the middle of the model's top.
void paint_top(Document& d, float value) {
  const BBox3d b = d.placed_mesh().bbox();
  const auto hit = d.pick({b.center().x, b.center().y, b.max.z + 10}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  d.begin_stroke();
  d.dab(d.file_point(*hit), 30, value, 1.0, BrushMode::Paint);
  d.end_stroke();
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A coarse CAD model (castle.stl: towers of 50 mm tall sliver triangles): a stroke
// refines the mesh under the brush; the next generation keeps the slices (the
// surface is the same) and re-runs the support pattern; undo takes the faces back.
TEST(StudioDocument, RefiningStrokeKeepsTheSlicesAndUndoRemovesTheFaces) {
  Document d;
  d.set_setting("print.layer_height", "0.3");
  d.set_setting("print.first_layer_height", "0.3");
  d.start_open(test::shared_models_dir() / "castle.stl");
  ASSERT_EQ(finish(d), "");
  const size_t faces0 = d.placed_mesh().faces.size();
  const std::vector<float> q0 = d.quality();
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  const auto first = d.preview()->step_runs;

  // A ray from the front (-Y) onto a tower wall at mid height.
  const BBox3d b = d.placed_mesh().bbox();
  const auto hit = d.pick({b.center().x, b.min.y - 20, 25}, {0, 1, 0});
  ASSERT_TRUE(hit.has_value());
  const uint64_t gv = d.geometry_version();
  d.begin_stroke();
  d.dab(d.file_point(*hit), 3, 1.0f, 1.0, BrushMode::Paint);
  d.end_stroke();
  EXPECT_TRUE(d.mesh_refined());
  EXPECT_GT(d.stroke_faces_added(), 0u);
  EXPECT_EQ(d.placed_mesh().faces.size(), faces0 + d.stroke_faces_added());
  EXPECT_GT(d.geometry_version(), gv) << "the view gets the refined mesh";
  EXPECT_EQ(d.quality().size(), d.placed_mesh().vertices.size());
  EXPECT_EQ(d.saliency().size(), d.placed_mesh().vertices.size());
  EXPECT_EQ(d.placed_normals().size(), d.placed_mesh().vertices.size());
  EXPECT_NE(d.preview(), nullptr) << "a refinement keeps the placement and so the preview (stale)";
  EXPECT_TRUE(d.preview_stale());

  d.start_generate();
  ASSERT_EQ(finish(d), "");
  const auto second = d.preview()->step_runs;
  for (size_t k = 0; k < kSteps; ++k) {
    const bool rerun = Step(k) == Step::SupportPattern || Step(k) == Step::GCode;
    EXPECT_EQ(second[k], first[k] + (rerun ? 1u : 0u)) << step_name(Step(k));
  }
  bool support = false;
  for (const auto& l : d.preview()->layers) support = support || l.has(PathRole::Support);
  EXPECT_TRUE(support) << "the castle's ledges are supported";

  // The project keeps the refined mesh, and reopens with it.
  const auto dir = test::temp_dir("studio_doc_refined");
  d.save_project(dir / "castle.json");
  Document again;
  again.start_open(dir / "castle.json");
  ASSERT_EQ(finish(again), "");
  EXPECT_EQ(again.placed_mesh().faces.size(), d.placed_mesh().faces.size());
  EXPECT_EQ(again.quality(), d.quality());

  ASSERT_TRUE(d.undo());
  EXPECT_FALSE(d.mesh_refined());
  EXPECT_EQ(d.placed_mesh().faces.size(), faces0);
  EXPECT_EQ(d.quality(), q0);
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  EXPECT_EQ(d.preview()->step_runs[size_t(Step::Slice)], first[size_t(Step::Slice)]) << "undo keeps the slices too";
  ASSERT_TRUE(d.redo());
  EXPECT_TRUE(d.mesh_refined());
}

TEST(StudioDocument, GenerateAfterAStrokeRerunsOnlyTheSupportPattern) {
  Document d;
  d.start_open(test::shared_models_dir() / "u_overhang.obj");
  ASSERT_EQ(finish(d), "");
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  ASSERT_NE(d.preview(), nullptr);
  const auto first = d.preview()->step_runs;
  for (size_t k = 0; k < kSteps; ++k) EXPECT_EQ(first[k], 1u) << step_name(Step(k));

  paint_top(d, 1.0f);
  EXPECT_TRUE(d.preview_stale());
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  EXPECT_FALSE(d.preview_stale());
  const auto second = d.preview()->step_runs;
  for (size_t k = 0; k < kSteps; ++k) {
    const bool rerun = Step(k) == Step::SupportPattern || Step(k) == Step::GCode;
    EXPECT_EQ(second[k], first[k] + (rerun ? 1u : 0u)) << step_name(Step(k));
  }
  // Nothing changed: nothing runs again.
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  EXPECT_EQ(d.preview()->step_runs, second);

  const auto dir = test::temp_dir("studio_doc_incremental");
  d.export_gcode(dir / "incremental.gcode");
  const ParsedGcode g = parse_gcode_file(dir / "incremental.gcode");
  bool support = false;
  for (const auto& l : extract_layer_paths(g)) support = support || l.has(PathRole::Support);
  EXPECT_TRUE(support) << "the U's ledge is still supported";

  // A fresh document (a fresh session, every step once) with the same Q writes the same G-code.
  Document fresh;
  fresh.start_open(test::shared_models_dir() / "u_overhang.obj");
  ASSERT_EQ(finish(fresh), "");
  paint_top(fresh, 1.0f);
  ASSERT_EQ(fresh.quality(), d.quality());
  fresh.start_generate();
  ASSERT_EQ(finish(fresh), "");
  fresh.export_gcode(dir / "full.gcode");
  EXPECT_TRUE(read_text(dir / "incremental.gcode") == read_text(dir / "full.gcode"))
      << "the incremental G-code differs from a full run's";
}

TEST(StudioDocument, FillByAngleCoversTheFlatTopOnly) {
  Document d;
  d.start_open(test::shared_models_dir() / "u_overhang.obj");
  ASSERT_EQ(finish(d), "");
  const BBox3d b = d.placed_mesh().bbox();
  const auto hit = d.pick({b.center().x, b.center().y, b.max.z + 10}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  const std::vector<float> q0 = d.quality();
  d.fill_by_angle(hit->face, 30, 1.0f);
  size_t changed = 0;
  for (size_t v = 0; v < q0.size(); ++v) {
    if (d.quality()[v] == q0[v]) continue;
    ++changed;
    EXPECT_NEAR(d.placed_mesh().vertices[v].z, b.max.z, 1e-6) << "vertex " << v << " is not on the top";
    EXPECT_EQ(d.quality()[v], 1.0f);
  }
  EXPECT_GE(changed, 3u);
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.quality(), q0);
}

TEST(StudioDocument, BadFileAndCancelAreErrorsNotCrashes) {
  Document d;
  d.start_open("/nonexistent/model.stl");
  const std::string e = finish(d);
  EXPECT_NE(e.find("/nonexistent/model.stl"), std::string::npos) << e;
  EXPECT_FALSE(d.has_model());
  EXPECT_THROW(d.start_generate(), Error);
  d.start_open(test::shared_models_dir() / "bunny.obj");
  d.cancel();
  const std::string c = finish(d);
  EXPECT_TRUE(c.empty() || c.find("cancelled") != std::string::npos) << c;
}

}  // namespace
}  // namespace curvy::studio
