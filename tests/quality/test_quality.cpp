// The editable quality field (paper Sec. 3.2): edits, undo/redo, storage, sources.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <latch>
#include <thread>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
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
  p.settings.orient.mode = "auto";
  p.settings.quality.source = "file";
  save_project(dir / "p.curvy.json", p);
  const Project back = load_project(dir / "p.curvy.json");
  EXPECT_EQ(std::filesystem::weakly_canonical(back.model), std::filesystem::weakly_canonical(p.model));
  EXPECT_EQ(back.quality, p.quality);
  EXPECT_DOUBLE_EQ(back.settings.orient.omega, 0.3);
  EXPECT_EQ(back.settings.orient.mode, "auto");
  EXPECT_EQ(back.settings.quality.source, "file");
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
  s.source = "uniform";
  s.uniform_value = 0.7;
  const auto u = resolve_quality(m, s);
  EXPECT_EQ(u.source, "uniform");
  for (float x : u.values) EXPECT_FLOAT_EQ(x, 0.7f);
  s.source = "file";
  EXPECT_THROW(resolve_quality(m, s), Error);  // no quality anywhere
  m.quality.assign(m.vertices.size(), 0.4f);
  EXPECT_EQ(resolve_quality(m, s).values, m.quality);
  s.source = "auto";
  EXPECT_EQ(resolve_quality(m, s).source, "file");
  m.quality.clear();
  EXPECT_EQ(resolve_quality(m, s).source, "saliency");
}
