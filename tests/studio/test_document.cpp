// The Studio's Document without a window: jobs on the worker thread, strokes
// and undo, orientation folded into model.rotate_deg, generation parsed back.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <thread>

#include <unistd.h>

#include "curvy/gcode/reader.hpp"
#include "curvy/inject/inject.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/settings/schema.hpp"
#include "document.hpp"
#include "rotation.hpp"
#include "test_support.hpp"

namespace curvy::studio {
namespace {

namespace fs = std::filesystem;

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

// File > Inject into another slicer's G-code: the painted model's support added to
// PrusaSlicer's G-code of the same part (sliced there with supports off). Their moves are
// all still there, in order, and the painted Q reaches the support: Q = 1 everywhere prints
// denser support than the same injection at Q = 0.
TEST(StudioDocument, InjectsThePaintedSupportIntoTheirGcode) {
  const fs::path theirs = fs::path(CURVY_INJECT_TEST_DATA) / "prusa_u_off.gcode";
  const fs::path dir = fs::temp_directory_path() / ("curvy_doc_inject_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Document d;
  EXPECT_THROW(d.start_inject(theirs, dir / "out.gcode"), Error);  // no model yet
  d.start_open(test::shared_model("u_overhang.obj"));
  ASSERT_EQ(finish(d), "");
  EXPECT_THROW(d.start_inject(theirs, theirs), Error);  // would overwrite theirs
  d.begin_stroke();
  d.dab(d.placed_mesh().bbox().center(), 1e4, 1.0f, 1.0, BrushMode::Paint);
  d.end_stroke();
  ASSERT_TRUE(std::all_of(d.quality().begin(), d.quality().end(), [](float q) { return q > 0.99f; }));
  const fs::path out = dir / "out.gcode";
  d.start_inject(theirs, out);
  ASSERT_EQ(finish(d), "");
  ASSERT_TRUE(fs::exists(out));
  const std::string text = test::read_file(out);
  const std::string their_text = test::read_file(theirs);
  EXPECT_NE(text.find(kInjectBegin), std::string::npos);
  const ParsedGcode a = parse_gcode_text(their_text), b = parse_gcode_text(strip_injected(text));
  ASSERT_EQ(a.moves.size(), b.moves.size());
  for (size_t k = 0; k < a.moves.size(); ++k) ASSERT_LT(norm(a.moves[k].to - b.moves[k].to), 1e-3) << "move " << k;
  EXPECT_NE(std::find_if(d.log().begin(), d.log().end(),
                         [](const std::string& l) { return l.rfind("injected into prusa_u_off.gcode", 0) == 0; }),
            d.log().end());
  // The same G-code at Q = 0, as `curvy inject` without --quality makes it.
  const fs::path flat = dir / "flat.gcode";
  auto settings_for = [&](const TheirGcode& g) {
    Settings s = d.settings();
    s.support.mode = SupportMode::Curvy;
    for (const std::string& o : their_settings(g)) apply_override(s, o);
    return s;
  };
  inject_gcode_file(theirs, flat, false, settings_for, InjectInput{});
  auto support_mm = [](const std::string& g) {
    double e = 0;
    for (const GcodeMove& m : parse_gcode_text(g).moves)
      if (m.extrudes() && m.type.rfind("Support", 0) == 0) e += m.e;
    return e;
  };
  EXPECT_GT(support_mm(text), 1.3 * support_mm(test::read_file(flat)));
  fs::remove_all(dir);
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
  // Every layer of the G-code is a layer of the preview (which also has the empty ones).
  size_t found = 0;
  for (double z : g.layer_z)
    for (const auto& l : d.preview()->layers) found += std::fabs(l.z_mm - z) < 1e-6 ? 1 : 0;
  EXPECT_EQ(found, g.layer_z.size());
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

/// One stroke of `value` on face `face` of the placed mesh (a ray onto its centre along its normal).
void paint_face(Document& d, uint32_t face, float value) {
  const TriangleMesh& m = d.placed_mesh();
  const Vec3d c = (m.vertices[m.faces[face][0]] + m.vertices[m.faces[face][1]] + m.vertices[m.faces[face][2]]) * (1.0 / 3);
  const Vec3d n = m.face_normal(face) * (1.0 / norm(m.face_normal(face)));
  const auto hit = d.pick(c + n * 5.0, n * -1.0);
  ASSERT_TRUE(hit.has_value());
  d.begin_stroke();
  d.dab(d.file_point(*hit), 5, value, 1.0, BrushMode::Paint);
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

// Refining strokes and rotations in one undo timeline (castle.stl): a rotation after a
// refining stroke places the refined mesh; a stroke under the new rotation refines and
// places its new vertices there; undo walks back stroke, rotation, stroke, each time
// with placed_mesh() what a fresh placement of the mesh at that step gives.
TEST(StudioDocument, RotationBetweenRefiningStrokesUndoesInOneTimeline) {
  Document d;
  d.start_open(test::shared_models_dir() / "castle.stl");
  ASSERT_EQ(finish(d), "");
  const auto dir = test::temp_dir("studio_doc_refine_rotate");
  // placed_mesh() against the saved mesh placed afresh by the current settings.
  const auto expect_placed = [&](const char* what) {
    d.save_quality(dir / "m.ply");
    TriangleMesh m = load_mesh(dir / "m.ply");
    place_on_bed(m, placement_options(d.settings()));
    ASSERT_EQ(m.vertices.size(), d.placed_mesh().vertices.size()) << what;
    ASSERT_EQ(m.faces, d.placed_mesh().faces) << what;
    double worst = 0;
    for (size_t v = 0; v < m.vertices.size(); ++v) worst = std::max(worst, norm(m.vertices[v] - d.placed_mesh().vertices[v]));
    EXPECT_LT(worst, 1e-3) << what;  // mm; the PLY holds floats
    EXPECT_EQ(d.quality().size(), m.vertices.size()) << what;
    EXPECT_EQ(d.placed_normals().size(), m.vertices.size()) << what;
  };
  // A refining stroke where a ray from -Y meets the model at mid height.
  const auto stroke = [&](float value) {
    const BBox3d b = d.placed_mesh().bbox();
    const auto hit = d.pick({b.center().x, b.min.y - 20, b.center().z}, {0, 1, 0});
    ASSERT_TRUE(hit.has_value());
    const size_t faces = d.placed_mesh().faces.size();
    d.begin_stroke();
    d.dab(d.file_point(*hit), 3, value, 1.0, BrushMode::Paint);
    d.end_stroke();
    EXPECT_GT(d.placed_mesh().faces.size(), faces) << "the stroke refined the mesh";
  };
  const std::array<double, 3> r0 = d.settings().model.rotate_deg;
  const size_t faces0 = d.placed_mesh().faces.size();
  const std::vector<float> q0 = d.quality();
  stroke(1.0f);
  const size_t faces1 = d.placed_mesh().faces.size();
  const std::vector<float> q1 = d.quality();
  d.set_rotation({90, 0, 0});
  expect_placed("rotated after a refining stroke");
  EXPECT_EQ(d.placed_mesh().faces.size(), faces1);
  stroke(0.0f);
  expect_placed("refined under the rotation");
  const size_t faces2 = d.placed_mesh().faces.size();
  const std::vector<float> q2 = d.quality();

  ASSERT_TRUE(d.undo());  // stroke 2
  EXPECT_EQ(d.placed_mesh().faces.size(), faces1);
  EXPECT_EQ(d.quality(), q1);
  EXPECT_EQ(d.settings().model.rotate_deg, (std::array<double, 3>{90, 0, 0}));
  expect_placed("stroke 2 undone");
  ASSERT_TRUE(d.undo());  // the rotation: the refinement of stroke 1 stays
  EXPECT_EQ(d.settings().model.rotate_deg, r0);
  EXPECT_EQ(d.placed_mesh().faces.size(), faces1);
  expect_placed("rotation undone");
  ASSERT_TRUE(d.undo());  // stroke 1
  EXPECT_EQ(d.placed_mesh().faces.size(), faces0);
  EXPECT_EQ(d.quality(), q0);
  EXPECT_FALSE(d.mesh_refined());
  expect_placed("stroke 1 undone");
  EXPECT_FALSE(d.undo());

  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.placed_mesh().faces.size(), faces1);
  EXPECT_EQ(d.settings().model.rotate_deg, r0);
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.settings().model.rotate_deg, (std::array<double, 3>{90, 0, 0}));
  EXPECT_EQ(d.placed_mesh().faces.size(), faces1);
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.placed_mesh().faces.size(), faces2);
  EXPECT_EQ(d.quality(), q2);
  expect_placed("all redone");
  EXPECT_FALSE(d.redo());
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
    const bool rerun = Step(k) == Step::Quality || Step(k) == Step::SupportPattern || Step(k) == Step::GCode;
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

TEST(StudioDocument, RotationAndLayFlatAreUndoStepsBetweenStrokes) {
  Document d;
  d.start_open(test::shared_models_dir() / "u_overhang.obj");
  ASSERT_EQ(finish(d), "");
  const std::array<double, 3> r0 = d.settings().model.rotate_deg;
  const std::vector<float> q0 = d.quality();
  paint_top(d, 1.0f);  // stroke 1
  const std::vector<float> q1 = d.quality();
  d.set_rotation({90, 0, 0});
  EXPECT_EQ(d.settings().model.rotate_deg, (std::array<double, 3>{90, 0, 0}));
  EXPECT_NEAR(d.placed_mesh().bbox().min.z, 0.0, 1e-9) << "dropped on the bed again";
  // Lay flat on a side face (one whose normal is horizontal): it then points straight down.
  uint32_t side = 0;
  bool found = false;
  for (uint32_t f = 0; f < d.placed_mesh().faces.size() && !found; ++f) {
    const Vec3d n = d.placed_mesh().face_normal(f);
    if (std::fabs(n.z) < 1e-6 * norm(n) && norm(n) > 0) side = f, found = true;
  }
  ASSERT_TRUE(found);
  d.lay_flat(side);
  const TriangleMesh& m = d.placed_mesh();
  const Vec3d n = m.face_normal(side);
  EXPECT_LT(n.z / norm(n), -1 + 1e-9) << "the face points down";
  for (uint32_t v : m.faces[side]) EXPECT_NEAR(m.vertices[v].z, 0.0, 1e-6) << "and rests on the bed";
  const std::array<double, 3> flat = d.settings().model.rotate_deg;
  paint_face(d, side, 0.0f);  // stroke 2
  // Undo walks back: stroke 2, lay flat, rotation, stroke 1; redo forward again.
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.quality(), q1);
  EXPECT_EQ(d.settings().model.rotate_deg, flat);
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.settings().model.rotate_deg, (std::array<double, 3>{90, 0, 0}));
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.settings().model.rotate_deg, r0);
  EXPECT_EQ(d.quality(), q1);
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.quality(), q0);
  EXPECT_FALSE(d.undo());
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.quality(), q1);
  EXPECT_EQ(d.settings().model.rotate_deg, r0);
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.settings().model.rotate_deg, (std::array<double, 3>{90, 0, 0}));
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.settings().model.rotate_deg, flat);
  ASSERT_TRUE(d.redo());
  EXPECT_NE(d.quality(), q1);
  EXPECT_FALSE(d.redo());
  EXPECT_THROW(d.set_rotation({std::nan(""), 0, 0}), Error);
}

TEST(StudioDocument, GenerateShowsPathsThenFiguresWithTheBaseline) {
  Document d;
  d.start_open(test::shared_models_dir() / "u_overhang.obj");
  ASSERT_EQ(finish(d), "");
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  const SupportPreview* p = d.preview();
  ASSERT_NE(p, nullptr);
  ASSERT_TRUE(p->stats.ready);
  ASSERT_NE(p->gcode, nullptr);
  ASSERT_NE(p->object_layers, nullptr);
  EXPECT_EQ(p->object_layers->size(), p->layers.size());
  EXPECT_LE(p->view_seconds, p->seconds);
  EXPECT_GT(p->stats.print.support_filament_mm, 0.0);
  EXPECT_GT(p->baseline.print.support_filament_mm, 0.0);
  EXPECT_GT(p->stats.contact.contact_area_mm2, 0.0);
  EXPECT_GT(p->baseline.contact.contact_area_mm2, 0.0);
  // The G-code's support filament is what the preview's support paths carry (one flow rule).
  double mm = 0;
  for (const auto& l : p->layers)
    for (const auto& path : l.paths) mm += path.role == PathRole::Support ? path.filament_mm : 0;
  EXPECT_NEAR(mm, p->stats.print.support_filament_mm, 0.01 * mm);
  // The layer view's fields for a layer with support.
  size_t k = 0;
  for (const auto& l : p->regions->support.layers)
    if (!l.S.empty()) k = l.index;
  d.start_layer_view(k);
  ASSERT_EQ(finish(d), "");
  ASSERT_NE(d.layer_debug(), nullptr);
  EXPECT_EQ(d.layer_debug()->index, k);
  EXPECT_FALSE(d.layer_debug()->D.empty());
  EXPECT_EQ(d.preview()->step_runs[size_t(Step::GCode)], p->step_runs[size_t(Step::GCode)]);
  // A preview job gives way to a real one.
  d.start_orient_preview(0.5);
  d.start_generate();
  ASSERT_EQ(finish(d), "");
  EXPECT_FALSE(d.orient_preview().has_value());
  d.start_orient_preview(0.0);
  ASSERT_EQ(finish(d), "");
  ASSERT_TRUE(d.orient_preview().has_value());
  EXPECT_LE(d.orient_preview()->after, d.orient_preview()->before + 1e-12);
  // The ghost is the model as Apply would place it.
  ASSERT_NE(d.orient_preview()->mesh, nullptr);
  EXPECT_NEAR(d.orient_preview()->mesh->bbox().min.z, 0.0, 1e-9);
  const auto candidate = *d.orient_preview();
  const auto before = d.settings().model.rotate_deg;
  d.apply_orient_preview();
  EXPECT_EQ(d.settings().model.rotate_deg, candidate.rotate_deg);
  EXPECT_DOUBLE_EQ(d.settings().orient.omega, 0.0);
  EXPECT_DOUBLE_EQ(d.orient_cost_after(), candidate.after);
  ASSERT_EQ(d.placed_mesh().vertices.size(), candidate.mesh->vertices.size());
  for (size_t v = 0; v < candidate.mesh->vertices.size(); v += 97)
    EXPECT_LT(norm(d.placed_mesh().vertices[v] - candidate.mesh->vertices[v]), 1e-9) << "the ghost was the placement";
  EXPECT_TRUE(d.undo()) << "Apply is an undo step";
  EXPECT_EQ(d.settings().model.rotate_deg, before);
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
