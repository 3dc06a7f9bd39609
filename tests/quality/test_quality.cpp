// The editable quality field (paper Sec. 3.2): edits, undo/redo, storage, sources.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <latch>
#include <thread>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/quality/quality_field.hpp"
#include "curvy/quality/quality_io.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

/// A flat n x n grid of vertices in the z = 0 plane, spacing 1.
TriangleMesh make_grid(int n) {
  TriangleMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.vertices.push_back({double(i), double(j), 0});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const uint32_t a = uint32_t(j * n + i), b = a + 1, c = a + uint32_t(n), d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  return m;
}

/// The face of `m` whose unit normal is closest to n.
size_t face_facing(const TriangleMesh& m, Vec3d n) {
  size_t best = 0;
  double bd = -2;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const double d = dot(normalized(m.face_normal(f)), n);
    if (d > bd) bd = d, best = f;
  }
  return best;
}

}  // namespace

TEST(QualityField, BrushPaintsInsideTheSphereOnly) {
  QualityField q(make_grid(11));
  BrushStroke s;
  s.center = {5, 5, 0};
  s.radius = 2.5;
  s.falloff = BrushFalloff::Constant;
  const size_t changed = q.brush(s);
  size_t inside = 0;
  for (size_t v = 0; v < q.mesh().vertices.size(); ++v) {
    const bool in = norm(q.mesh().vertices[v] - s.center) <= s.radius;
    inside += in;
    EXPECT_FLOAT_EQ(q.value(v), in ? 1.0f : 0.0f) << v;
  }
  EXPECT_EQ(changed, inside);
}

TEST(QualityField, FalloffAndStrength) {
  QualityField q(make_grid(11));
  BrushStroke s;
  s.center = {5, 5, 0};
  s.radius = 4;
  s.strength = 0.5;
  s.falloff = BrushFalloff::Linear;
  q.brush(s);
  const auto& v = q.values();
  EXPECT_FLOAT_EQ(v[5 * 11 + 5], 0.5f);                 // centre: strength
  EXPECT_NEAR(v[5 * 11 + 7], 0.5f * (1 - 2.0 / 4), 1e-6);  // half way out
  EXPECT_GT(v[5 * 11 + 6], v[5 * 11 + 8]);              // fades outwards
}

TEST(QualityField, EraseAndSmooth) {
  QualityField q(make_grid(11));
  q.clear(1.0f);
  BrushStroke e;
  e.center = {0, 0, 0};
  e.radius = 1.5;
  e.mode = BrushMode::Erase;
  e.falloff = BrushFalloff::Constant;
  q.brush(e);
  EXPECT_FLOAT_EQ(q.value(0), 0.0f);
  EXPECT_FLOAT_EQ(q.value(120), 1.0f);
  // A single spike smooths towards its neighbours' mean.
  q.clear(0.0f);
  std::vector<float> spike(121, 0.0f);
  spike[60] = 1.0f;
  q.set_values(spike);
  BrushStroke sm;
  sm.center = {5, 5, 0};
  sm.radius = 3;
  sm.mode = BrushMode::Smooth;
  sm.falloff = BrushFalloff::Constant;
  q.brush(sm);
  EXPECT_LT(q.value(60), 0.5f);
  EXPECT_GT(q.value(61), 0.0f);
}

TEST(QualityField, UndoRedoRoundTrip) {
  QualityField q(make_grid(11), std::vector<float>(121, 0.25f));
  const auto start = q.values();
  BrushStroke s;
  s.center = {3, 3, 0};
  s.radius = 2;
  q.brush(s);
  const auto after_brush = q.values();
  q.invert();
  const auto after_invert = q.values();
  EXPECT_EQ(q.undo_name(), "invert");
  ASSERT_TRUE(q.undo());
  EXPECT_EQ(q.values(), after_brush);
  ASSERT_TRUE(q.undo());
  EXPECT_EQ(q.values(), start);
  EXPECT_FALSE(q.undo());
  ASSERT_TRUE(q.redo());
  EXPECT_EQ(q.values(), after_brush);
  ASSERT_TRUE(q.redo());
  EXPECT_EQ(q.values(), after_invert);
  EXPECT_FALSE(q.redo());
  // A new edit drops the redo branch.
  q.undo();
  q.clear(0.5f);
  EXPECT_FALSE(q.can_redo());
  // Diffs are compact: a small dab stores only what it touched.
  QualityField big(make_grid(200));
  BrushStroke d;
  d.center = {10, 10, 0};
  d.radius = 2;
  big.brush(d);
  EXPECT_LT(big.history_bytes(), 40u * 16u);
}

TEST(QualityField, GroupedStrokeIsOneUndoStep) {
  QualityField q(make_grid(11));
  q.begin_group("stroke");
  for (int i = 0; i < 5; ++i) {
    BrushStroke s;
    s.center = {double(i), 5, 0};
    s.radius = 1.2;
    s.strength = 0.5;
    q.brush(s);
  }
  q.end_group();
  EXPECT_GT(q.value(5 * 11 + 2), 0.0f);
  ASSERT_TRUE(q.undo());
  for (float x : q.values()) EXPECT_EQ(x, 0.0f);
  EXPECT_FALSE(q.can_undo());
  ASSERT_TRUE(q.redo());
  EXPECT_GT(q.value(5 * 11 + 2), 0.0f);
}

// undo_depth() is a position in the history (the Studio keeps rotations beside Q's
// steps by it): dropping the oldest steps by the history limit does not move it.
TEST(QualityField, UndoDepthCountsStepsDroppedByTheHistoryLimit) {
  QualityField q(make_grid(11));
  q.set_history_limit_bytes(1);  // only the newest step is kept
  for (int i = 0; i < 4; ++i) {
    q.clear(0.1f * float(i + 1));
    EXPECT_EQ(q.undo_depth(), size_t(i + 1));
  }
  ASSERT_TRUE(q.undo());
  EXPECT_EQ(q.undo_depth(), 3u);
  EXPECT_FALSE(q.undo()) << "the older steps were dropped";
  ASSERT_TRUE(q.redo());
  EXPECT_EQ(q.undo_depth(), 4u);
}

TEST(QualityField, FillByAngleStopsAtCreases) {
  // On a 20-sided cylinder neighbouring sides differ by 18 degrees.
  const TriangleMesh cyl = test::make_cylinder(10, 10, 20);
  QualityField q(cyl);
  const size_t seed = 0;  // a side triangle
  EXPECT_EQ(q.faces_by_angle(seed, 10).size(), 2u);   // its quad
  EXPECT_EQ(q.faces_by_angle(seed, 40).size(), 10u);  // the quad and two on each side
  const size_t changed = q.fill_by_angle(seed, 40, 1.0f);
  EXPECT_EQ(changed, 12u);  // 6 columns x 2 rings of vertices
  ASSERT_TRUE(q.undo());
  for (float x : q.values()) EXPECT_EQ(x, 0.0f);
}

TEST(QualityField, PlanarFaceSelectsTheWholeBoxSide) {
  const TriangleMesh box = test::make_box(10, 10, 10);
  QualityField q(box);
  const size_t top = face_facing(box, {0, 0, 1});
  EXPECT_EQ(q.planar_face(top).size(), 2u);
  EXPECT_EQ(q.fill_planar_face(top, 0.8f), 4u);
  for (size_t v = 0; v < box.vertices.size(); ++v) EXPECT_FLOAT_EQ(q.value(v), box.vertices[v].z == 10 ? 0.8f : 0.0f);
  EXPECT_THROW(q.fill_planar_face(999, 1.0f), Error);
}

// A flat roof of long thin triangles, its corners half a micrometre off the plane (as a
// rounded CAD export): each sliver's normal tilts by up to ~1.4 deg, past the 0.5 deg a
// seed-to-neighbour normal test allows, so that test stopped at the clicked sliver. The
// whole roof is one planar face, from any seed on it, and none of the walls joins it.
TEST(QualityField, PlanarFaceCoversARoofOfThinTrianglesAndStopsAtTheWalls) {
  const TriangleMesh house = test::make_sliver_roof_house(1500, 3, 5e-4);
  TriangleMesh checked = house;
  ASSERT_TRUE(validate_and_repair(checked, "house").closed());
  std::vector<uint32_t> roof;
  for (size_t f = 0; f < house.faces.size(); ++f)
    if (std::all_of(house.faces[f].begin(), house.faces[f].end(), [&](uint32_t v) { return house.vertices[v].z > 29; }))
      roof.push_back(uint32_t(f));
  ASSERT_EQ(roof.size(), 3000u);
  double max_tilt_deg = 0;
  for (uint32_t f : roof) max_tilt_deg = std::max(max_tilt_deg, rad_to_deg(std::acos(normalized(house.face_normal(f)).z)));
  EXPECT_GT(max_tilt_deg, 0.5) << "the roof's slivers must be noisier than the angle tolerance";
  QualityField q(house);
  for (const uint32_t seed : {roof.front(), roof[roof.size() / 2 + 1], roof.back()}) {
    EXPECT_EQ(q.planar_face(seed), roof) << "seed " << seed;
  }
  // Filling it sets the roof's corners (the walls' top row) and nothing below.
  EXPECT_EQ(q.fill_planar_face(roof[17], 1.0f), 2 * 1501u);
  for (size_t v = 0; v < house.vertices.size(); ++v)
    ASSERT_EQ(q.value(v), house.vertices[v].z > 29 ? 1.0f : 0.0f) << "vertex " << v;
  // A wall is a planar face of its own, and the floor too.
  const size_t wall = face_facing(house, {0, -1, 0});
  EXPECT_EQ(q.planar_face(wall).size(), 2u * 1500 * 3);
  EXPECT_EQ(q.planar_face(face_facing(house, {0, 0, -1})).size(), 3000u);
}

// A GUI thread highlights a selection while a worker reads the same field:
// const queries must not race (they did when the topology was a lazily filled
// mutable cache). Both threads start on a fresh field, at the same moment, and
// must each get what one thread alone gets. Run it under -fsanitize=thread
// (CURVY_SANITIZE=thread) to have the race checked, not only the results.
TEST(QualityField, TwoThreadsQueryAFreshFieldAtOnce) {
  const TriangleMesh m = load_mesh(test::shared_models_dir() / "spot.obj");
  const QualityField alone(m);
  std::vector<size_t> seeds;
  for (size_t f = 0; f < m.faces.size(); f += m.faces.size() / 16) seeds.push_back(f);
  std::vector<std::vector<uint32_t>> by_angle, planar;
  for (size_t f : seeds) by_angle.push_back(alone.faces_by_angle(f, 30)), planar.push_back(alone.planar_face(f));

  const QualityField shared(m);  // nothing queried yet
  std::latch start(2);
  std::vector<std::vector<uint32_t>> got_angle(seeds.size()), got_planar(seeds.size());
  std::thread a([&] {
    start.arrive_and_wait();
    for (size_t i = 0; i < seeds.size(); ++i) got_angle[i] = shared.faces_by_angle(seeds[i], 30);
  });
  std::thread b([&] {
    start.arrive_and_wait();
    for (size_t i = 0; i < seeds.size(); ++i) got_planar[i] = shared.planar_face(seeds[i]);
  });
  a.join();
  b.join();
  size_t grown = 0;
  for (size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_EQ(got_angle[i], by_angle[i]) << "seed " << seeds[i];
    EXPECT_EQ(got_planar[i], planar[i]) << "seed " << seeds[i];
    // What a fill by angle means: the seed and only faces within 30 degrees of it.
    EXPECT_TRUE(std::binary_search(got_angle[i].begin(), got_angle[i].end(), uint32_t(seeds[i])));
    const Vec3d n0 = normalized(m.face_normal(seeds[i]));
    for (uint32_t f : got_angle[i]) EXPECT_GE(dot(normalized(m.face_normal(f)), n0), std::cos(deg_to_rad(30)) - 1e-12);
    grown += got_angle[i].size() > 1;
  }
  EXPECT_GT(grown, seeds.size() / 2);  // the fills did spread, the test compared real work
}

TEST(QualityField, InvertResetClear) {
  std::vector<float> base(121);
  for (size_t i = 0; i < base.size(); ++i) base[i] = float(i) / 120.0f;
  QualityField q(make_grid(11), {}, base);
  for (float x : q.values()) EXPECT_EQ(x, 0.0f);
  q.reset_to_baseline();
  EXPECT_EQ(q.values(), base);
  q.invert();
  EXPECT_FLOAT_EQ(q.value(0), 1.0f);
  EXPECT_FLOAT_EQ(q.value(120), 0.0f);
  q.clear();
  for (float x : q.values()) EXPECT_EQ(x, 0.0f);
  EXPECT_THROW(QualityField(make_grid(3), std::vector<float>(5, 0.0f)), Error);
}

TEST(QualityIo, PlyRoundTrip) {
  const auto dir = test::temp_dir("quality");
  std::vector<float> vals(121);
  for (size_t i = 0; i < vals.size(); ++i) vals[i] = float(i % 7) / 6.0f;
  const QualityField q(make_grid(11), vals);
  save_quality_ply(q, dir / "q.ply");
  const auto back = load_quality_for(q.mesh(), dir / "q.ply");
  ASSERT_EQ(back.size(), vals.size());
  for (size_t i = 0; i < vals.size(); ++i) EXPECT_FLOAT_EQ(back[i], vals[i]);
  // A quality file for another mesh, or one without quality, is refused clearly.
  try {
    load_quality_for(make_grid(5), dir / "q.ply");
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("q.ply"), std::string::npos) << e.what();
  }
  write_ply(make_grid(11), dir / "plain.ply");
  EXPECT_THROW(load_quality_for(q.mesh(), dir / "plain.ply"), Error);
}

/// `m` with its vertices renumbered by `order` (new vertex k = old vertex order[k]), faces and quality following.
TriangleMesh renumbered(const TriangleMesh& m, const std::vector<uint32_t>& order) {
  TriangleMesh out;
  std::vector<uint32_t> new_of(order.size());
  for (uint32_t k = 0; k < order.size(); ++k) {
    new_of[order[k]] = k;
    out.vertices.push_back(m.vertices[order[k]]);
    if (!m.quality.empty()) out.quality.push_back(m.quality[order[k]]);
  }
  for (const Face& f : m.faces) out.faces.push_back({new_of[f[0]], new_of[f[1]], new_of[f[2]]});
  return out;
}

TEST(QualityIo, MatchesVerticesByPositionInAnyOrder) {
  const auto dir = test::temp_dir("quality-match");
  // Coordinates that float32 cannot hold exactly (the PLY stores float32), off the origin.
  TriangleMesh model = make_grid(9);
  for (Vec3d& v : model.vertices) v = Vec3d{v.x * 0.1 + 100.03, v.y * 0.1 - 7.7, 0.01 * v.x * v.y};
  // Q as a function of position, so a wrong match shows.
  auto q_at = [](const Vec3d& v) { return float(std::clamp(0.5 + 0.3 * std::sin(7 * v.x) * std::cos(5 * v.y), 0.0, 1.0)); };
  TriangleMesh painted = model;
  for (const Vec3d& v : painted.vertices) painted.quality.push_back(q_at(v));
  // The file lists the vertices in reverse, rotated order.
  std::vector<uint32_t> order;
  for (uint32_t k = 0; k < painted.vertices.size(); ++k)
    order.push_back(uint32_t((painted.vertices.size() - 1 - k + 17) % painted.vertices.size()));
  write_ply(renumbered(painted, order), dir / "shuffled.ply");
  const auto back = load_quality_for(model, dir / "shuffled.ply");
  ASSERT_EQ(back.size(), model.vertices.size());
  for (size_t i = 0; i < back.size(); ++i) EXPECT_FLOAT_EQ(back[i], q_at(model.vertices[i])) << "vertex " << i;
  // The same order is accepted too (the usual case).
  write_ply(painted, dir / "same.ply");
  EXPECT_EQ(load_quality_for(model, dir / "same.ply"), painted.quality);
}

TEST(QualityIo, PositionMismatchSaysWhichVertexAndWhatToDo) {
  const auto dir = test::temp_dir("quality-mismatch");
  TriangleMesh painted = make_grid(6);
  painted.quality.assign(painted.vertices.size(), 0.5f);
  painted.vertices[7].z += 0.2;  // one vertex moved: the same count, not the same mesh
  write_ply(painted, dir / "moved.ply");
  try {
    load_quality_for(make_grid(6), dir / "moved.ply");
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(m.find("moved.ply"), std::string::npos) << m;
    EXPECT_NE(m.find("vertex 7 at (1, 1, 0)"), std::string::npos) << m;
    EXPECT_NE(m.find("curvy saliency"), std::string::npos) << m;
  }
  // A scaled copy (e.g. a placed mesh) does not fit the model's own coordinates either.
  TriangleMesh scaled = make_grid(6);
  for (Vec3d& v : scaled.vertices) v = v * 40.0;
  scaled.quality.assign(scaled.vertices.size(), 0.5f);
  write_ply(scaled, dir / "scaled.ply");
  EXPECT_THROW(load_quality_for(make_grid(6), dir / "scaled.ply"), Error);
}

TEST(QualityIo, ProjectRoundTrip) {
  const auto dir = test::temp_dir("project");
  Project p;
  p.model = dir / "models" / "part.stl";
  p.quality = {0.0f, 0.5f, 1.0f, 0.25f};
  p.settings.orient.omega = 0.3;
  p.settings.orient.mode = OrientMode::Auto;
  p.settings.quality.source = QualitySourceKind::File;
  save_project(dir / "p.curvy.json", p);
  const Project back = load_project(dir / "p.curvy.json");
  EXPECT_EQ(std::filesystem::weakly_canonical(back.model), std::filesystem::weakly_canonical(p.model));
  EXPECT_EQ(back.quality, p.quality);
  EXPECT_DOUBLE_EQ(back.settings.orient.omega, 0.3);
  EXPECT_EQ(back.settings.orient.mode, OrientMode::Auto);
  EXPECT_EQ(back.settings.quality.source, QualitySourceKind::File);
  // The model is stored relative to the project, so the folder can move.
  std::ifstream in(dir / "p.curvy.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"models/part.stl\""), std::string::npos) << text.substr(0, 200);
}

TEST(QualityIo, BadProjectFilesSayWhatIsWrong) {
  const auto dir = test::temp_dir("project-bad");
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    std::ofstream(dir / "bad.json") << text;
    try {
      load_project(dir / "bad.json");
      ADD_FAILURE() << "no throw for " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  expect_error("{nope", "JSON");
  expect_error("{\"format\": \"other\"}", "curvy-project");
  expect_error("{\"format\": \"curvy-project\", \"version\": 1, \"model\": \"a.stl\", \"quality\": [0, 2]}", "quality[1]");
  expect_error("{\"format\": \"curvy-project\", \"version\": 1, \"model\": \"a.stl\", \"settings\": {\"orient\": {\"omega\": 5}}}",
               "omega");
  EXPECT_THROW(load_project(dir / "missing.json"), Error);
}

TEST(QualitySource, FollowsTheSetting) {
  TriangleMesh m = make_grid(6);
  QualitySettings s;
  s.source = QualitySourceKind::Uniform;
  s.uniform_value = 0.7;
  const auto u = resolve_quality(m, s);
  EXPECT_EQ(u.source, "uniform");
  for (float x : u.values) EXPECT_FLOAT_EQ(x, 0.7f);
  s.source = QualitySourceKind::File;
  EXPECT_THROW(resolve_quality(m, s), Error);  // no quality anywhere
  m.quality.assign(m.vertices.size(), 0.4f);
  EXPECT_EQ(resolve_quality(m, s).values, m.quality);
  s.source = QualitySourceKind::Auto;
  EXPECT_EQ(resolve_quality(m, s).source, "file");
  m.quality.clear();
  EXPECT_EQ(resolve_quality(m, s).source, "saliency");
}

// ---------------------------------------------------------------- refinement under the brush

namespace {

TriangleMesh load_clean(const std::string& name) {
  TriangleMesh m = load_mesh(test::shared_models_dir() / name);
  validate_and_repair(m, name);
  return m;
}

/// The centre of the largest face: a flat CAD face with no vertex near it.
Vec3d largest_face_center(const TriangleMesh& m) {
  size_t best = 0;
  for (size_t f = 1; f < m.faces.size(); ++f)
    if (m.face_area(f) > m.face_area(best)) best = f;
  const Face& t = m.faces[best];
  return (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
}

/// A field linear in x, so "unchanged" can be checked at new vertices too (a midpoint keeps it).
float linear_q(const BBox3d& b, const Vec3d& p) { return float(0.1 + 0.6 * (p.x - b.min.x) / b.size().x); }

}  // namespace

class RefiningBrush : public ::testing::TestWithParam<const char*> {};

TEST_P(RefiningBrush, StrokeChangesQualityThereOnlyWithASharpEdgeAndUndoRemovesTheFaces) {
  const TriangleMesh mesh = load_clean(GetParam());
  const BBox3d box = mesh.bbox();
  std::vector<float> q0;
  for (const Vec3d& v : mesh.vertices) q0.push_back(linear_q(box, v));
  QualityField q(mesh, q0);
  const Vec3d c = largest_face_center(mesh);
  const double r = 0.04 * box.diagonal(), h = r / 3;
  BrushStroke s;
  s.center = c;
  s.radius = r;
  s.value = 1.0f;
  s.falloff = BrushFalloff::Constant;
  // Without refinement the stroke finds no vertex: the problem being solved.
  EXPECT_EQ(q.brush(s), 0u);
  EXPECT_FALSE(q.can_undo());

  s.refine_edge = h;
  q.begin_group("stroke");
  const Vec3d along = normalized(mesh.vertices[mesh.faces[0][0]] - c) * (0.5 * r);
  s.center = c;
  EXPECT_GT(q.brush(s), 0u);
  const size_t added_first = q.last_refinement().faces_added;
  EXPECT_GT(added_first, 0u);
  EXPECT_TRUE(q.last_refinement().limit_message.empty());
  // A second dab along the stroke (it may leave the face: then it paints what it reaches).
  s.center = c + along * 0.5;
  q.brush(s);
  q.end_group();
  ASSERT_TRUE(q.mesh_refined());
  const TriangleMesh& m = q.mesh();
  ASSERT_EQ(q.values().size(), m.vertices.size());
  ASSERT_EQ(q.baseline().size(), m.vertices.size());

  // Still one closed manifold enclosing the same volume.
  const MeshTopology topo(m);
  EXPECT_EQ(topo.boundary_edge_count(), 0u);
  EXPECT_EQ(topo.non_manifold_edge_count(), 0u);
  EXPECT_NEAR(m.volume(), mesh.volume(), 1e-9 * std::abs(mesh.volume()));

  // Q = 1 inside the dabs, the old linear field outside (at old and new vertices alike).
  const Vec3d c2 = c + along * 0.5;
  auto painted = [&](const Vec3d& p) { return norm(p - c) <= r || norm(p - c2) <= r; };
  size_t inside = 0;
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    if (painted(m.vertices[v])) {
      ASSERT_EQ(q.value(v), 1.0f) << "vertex " << v;
      ++inside;
    } else {
      ASSERT_NEAR(q.value(v), linear_q(box, m.vertices[v]), 2e-6) << "vertex " << v << " outside changed";
    }
  }
  EXPECT_GT(inside, 10u);
  // A sharp edge: every face between painted and unpainted vertices is at the brush's resolution.
  size_t rim = 0;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Face& t = m.faces[f];
    const int in = int(painted(m.vertices[t[0]])) + int(painted(m.vertices[t[1]])) + int(painted(m.vertices[t[2]]));
    if (in == 0 || in == 3) continue;
    ++rim;
    for (int k = 0; k < 3; ++k)
      ASSERT_LE(norm(m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]), h * (1 + 1e-9)) << "rim face " << f;
  }
  EXPECT_GT(rim, 10u);

  // Undo takes the refinement with the values; redo brings both back.
  const TriangleMesh refined = m;
  const std::vector<float> q_refined = q.values();
  const uint64_t version = q.mesh_version();
  ASSERT_TRUE(q.undo());
  EXPECT_NE(q.mesh_version(), version);
  EXPECT_FALSE(q.mesh_refined());
  EXPECT_EQ(q.mesh().vertices, mesh.vertices);
  EXPECT_EQ(q.mesh().faces, mesh.faces);
  EXPECT_EQ(q.values(), q0);
  EXPECT_EQ(q.baseline().size(), mesh.vertices.size());
  ASSERT_TRUE(q.redo());
  EXPECT_EQ(q.mesh().vertices, refined.vertices);
  EXPECT_EQ(q.mesh().faces, refined.faces);
  EXPECT_EQ(q.values(), q_refined);
  // Fills and smoothing work on the refined mesh (its topology was rebuilt).
  EXPECT_GT(q.fill_planar_face(q.mesh().faces.size() - 1, 0.5f), 0u);
  ASSERT_TRUE(q.undo());
  EXPECT_EQ(q.values(), q_refined);
}

INSTANTIATE_TEST_SUITE_P(CoarseCad, RefiningBrush, ::testing::Values("castle.stl", "u_overhang.obj"));

TEST(RefiningBrush, LimitsStopTheRefinementWithAMessage) {
  QualityField q(load_clean("castle.stl"));
  RefineLimits lim;
  lim.max_new_faces_per_stroke = 100;
  q.set_refine_limits(lim);
  BrushStroke s;
  s.center = largest_face_center(q.mesh());
  s.radius = 0.05 * q.mesh().bbox().diagonal();
  s.refine_edge = s.radius / 30;
  q.begin_group("stroke");
  q.brush(s);
  EXPECT_LE(q.last_refinement().faces_added, 100u);
  EXPECT_NE(q.last_refinement().limit_message.find("per stroke"), std::string::npos)
      << q.last_refinement().limit_message;
  q.brush(s);  // the stroke's budget is spent
  EXPECT_EQ(q.last_refinement().faces_added, 0u);
  q.end_group();
  const MeshTopology topo(q.mesh());
  EXPECT_EQ(topo.boundary_edge_count(), 0u);
  lim.max_faces = q.mesh().faces.size();
  q.set_refine_limits(lim);
  q.begin_group("stroke 2");
  q.brush(s);
  q.end_group();
  EXPECT_EQ(q.last_refinement().faces_added, 0u);
  EXPECT_NE(q.last_refinement().limit_message.find("reached"), std::string::npos);
}

TEST(RefiningBrush, CircleIgnoresFacesTurnedAwayAndOverhangsOnlyPaintsOverhangs) {
  // A 10 x 10 x 1 plate seen from above: the circle reaches through it, but paints the top only.
  const TriangleMesh plate = test::make_box(10, 10, 1);
  BrushStroke s;
  s.center = {5, 5, 1};
  s.radius = 2;
  s.refine_edge = 0.7;
  s.falloff = BrushFalloff::Constant;
  auto painted_at = [](const QualityField& q, double z) {
    size_t n = 0;
    for (size_t v = 0; v < q.mesh().vertices.size(); ++v) n += q.mesh().vertices[v].z == z && q.value(v) > 0.5f;
    return n;
  };
  QualityField sphere(plate);
  sphere.brush(s);
  EXPECT_GT(painted_at(sphere, 1), 0u);
  EXPECT_GT(painted_at(sphere, 0), 0u) << "the sphere reaches the bottom, 1 mm below";
  QualityField circle(plate);
  s.shape = BrushShape::Circle;
  s.view_dir = {0, 0, -1};
  circle.brush(s);
  EXPECT_GT(painted_at(circle, 1), 0u);
  EXPECT_EQ(painted_at(circle, 0), 0u) << "the bottom faces away from the camera";

  // Overhangs only: from below, with the plate above the bed, only the bottom needs support.
  QualityField over(plate);
  s.shape = BrushShape::Sphere;
  s.center = {5, 5, 0};
  s.overhangs_only = OverhangFilter{{0, 0, 1}, deg_to_rad(45), -100, 0.01};
  over.brush(s);
  EXPECT_GT(painted_at(over, 0), 0u);
  EXPECT_EQ(painted_at(over, 1), 0u) << "the top needs no support";
  // Resting on the bed, the bottom needs none either.
  QualityField on_bed(plate);
  s.overhangs_only->bed_level = 0;
  on_bed.brush(s);
  EXPECT_EQ(painted_at(on_bed, 0), 0u);
}

TEST(RefiningBrush, CircleDoesNotPaintFacesHiddenBehindOthers) {
  // Two plates seen from above, 2 mm apart: the lower plate's top faces the camera too,
  // but the upper plate hides it, so the circle (as PrusaSlicer's) paints the upper only.
  TriangleMesh two = test::make_box(10, 10, 1);
  const TriangleMesh upper = test::make_box(10, 10, 1, {0, 0, 3});
  const uint32_t base = uint32_t(two.vertices.size());
  two.vertices.insert(two.vertices.end(), upper.vertices.begin(), upper.vertices.end());
  for (Face f : upper.faces) two.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  BrushStroke s;
  s.center = {5, 5, 4};
  s.radius = 2;
  s.refine_edge = 0.7;
  s.falloff = BrushFalloff::Constant;
  s.shape = BrushShape::Circle;
  s.view_dir = {0, 0, -1};
  auto painted_at = [](const QualityField& q, double z) {
    size_t n = 0;
    for (size_t v = 0; v < q.mesh().vertices.size(); ++v) n += q.mesh().vertices[v].z == z && q.value(v) > 0.5f;
    return n;
  };
  QualityField through(two);
  s.visible_only = false;
  through.brush(s);
  EXPECT_GT(painted_at(through, 4), 0u);
  EXPECT_GT(painted_at(through, 1), 0u) << "without the occlusion test the circle reaches the hidden plate";
  QualityField visible(two);
  s.visible_only = true;
  visible.brush(s);
  EXPECT_EQ(painted_at(visible, 4), painted_at(through, 4)) << "the visible top is painted the same";
  EXPECT_EQ(painted_at(visible, 1), 0u) << "the lower plate's top is hidden behind the upper plate";
  // Off the upper plate's edge (view ray beside it) the lower plate is visible again.
  TriangleMesh offset = two;
  for (size_t v = base; v < offset.vertices.size(); ++v) offset.vertices[v].x += 8;  // upper plate over x in [8, 18]
  QualityField beside(offset);
  s.center = {3, 5, 1};
  beside.brush(s);
  EXPECT_GT(painted_at(beside, 1), 0u);
}

TEST(QualityField, DabsThroughTheSpatialIndexPaintExactlyTheVerticesInTheSphere) {
  // The BVH only narrows the search: a constant dab changes exactly the vertices within
  // the radius, on a curved model (the bunny), also after refinement appended faces.
  TriangleMesh bunny = load_mesh(test::shared_models_dir() / "bunny.obj");
  validate_and_repair(bunny, "bunny.obj");
  QualityField q(bunny);
  const TriangleMesh& m = q.mesh();
  const BBox3d box = m.bbox();
  for (int k = 0; k < 6; ++k) {
    BrushStroke s;
    s.center = m.vertices[(size_t(k) * 7919) % m.vertices.size()];
    s.radius = 0.02 * box.diagonal() * (1 + k % 3);
    s.falloff = BrushFalloff::Constant;
    s.value = float(k + 1) / 8;
    s.refine_edge = k >= 3 ? s.radius / 10 : 0;  // the last three refine first
    const std::vector<float> before = q.values();
    q.brush(s);
    const auto& after = q.values();
    size_t inside = 0;
    for (size_t v = 0; v < m.vertices.size(); ++v) {
      const bool in = norm(m.vertices[v] - s.center) <= s.radius;
      const float was = v < before.size() ? before[v] : after[v];  // a new vertex: unchanged is its own value
      if (in) {
        ++inside;
        EXPECT_FLOAT_EQ(after[v], s.value) << "dab " << k << " vertex " << v;
      } else if (v < before.size()) {
        EXPECT_FLOAT_EQ(after[v], was) << "dab " << k << " changed vertex " << v << " outside the sphere";
      }
    }
    EXPECT_GT(inside, 3u);
  }
  EXPECT_GT(m.faces.size(), bunny.faces.size()) << "the refining dabs appended faces";
}

TEST(QualityIo, ProjectKeepsARefinedMesh) {
  const auto dir = test::temp_dir("project-refined");
  Project p;
  p.model = dir / "part.stl";
  TriangleMesh m = test::make_box(1, 2, 3);
  m.vertices.push_back({0.1 / 3, 1.0 / 7, 1e-17});  // doubles that need all their digits
  m.faces.push_back({0, 1, 8});
  p.mesh = m;
  p.quality.assign(m.vertices.size(), 0.25f);
  save_project(dir / "p.json", p);
  const Project back = load_project(dir / "p.json");
  ASSERT_TRUE(back.mesh.has_value());
  EXPECT_EQ(back.mesh->vertices, m.vertices);
  EXPECT_EQ(back.mesh->faces, m.faces);
  EXPECT_EQ(back.quality, p.quality);
  p.quality.pop_back();
  save_project(dir / "short.json", p);
  EXPECT_THROW(load_project(dir / "short.json"), Error);
}
