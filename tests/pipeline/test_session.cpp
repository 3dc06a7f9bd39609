// The pipeline session: a changed key re-runs the steps that read it and no
// other (counted by the session's run counters); a quality stroke re-runs the
// support pattern only and comes out as a run from scratch; a rotation re-runs
// from slicing on; a cancelled run leaves the earlier results and a cache that
// still gives the from-scratch answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "curvy/core/error.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/refine.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/settings/schema.hpp"
#include "session_models.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

// The low-poly bunny with curvy supports, 0.3 mm layers and d_max 3 mm to keep the test quick.
Settings bunny_settings() {
  Settings s;
  s.model.scale = 0.15;
  s.support.d_max = 3;
  s.print.layer_height = 0.3;
  s.print.first_layer_height = 0.3;
  s.support.mode = SupportMode::Curvy;
  s.quality.source = QualitySourceKind::Uniform;
  return s;
}

std::array<size_t, kSteps> counts(const Session& s) {
  std::array<size_t, kSteps> c{};
  for (size_t t = 0; t < kSteps; ++t) c[t] = s.runs(Step(t));
  return c;
}

// Which steps ran between two counts, as a bit mask per Step.
unsigned ran(const std::array<size_t, kSteps>& before, const Session& s) {
  unsigned m = 0;
  for (size_t t = 0; t < kSteps; ++t)
    if (s.runs(Step(t)) != before[t]) m |= 1u << t;
  return m;
}
constexpr unsigned from(Step s) {  // s and every step after it in the chain
  unsigned m = 0;
  for (size_t t = size_t(s); t < kSteps; ++t) m |= 1u << t;
  return m;
}
constexpr unsigned bit(Step s) { return 1u << unsigned(s); }

std::string fresh_gcode(const SessionModel& model, const Settings& s, const std::vector<float>& q = {},
                        std::array<double, 3> rot = {0, 0, 0}) {
  Session fresh(model, s);
  fresh.set_rotation(rot);
  if (!q.empty()) fresh.set_quality(q);
  fresh.ensure(Step::GCode);
  return fresh.gcode()->text;
}

// Raises Q to 1 within `radius` of model vertex `centre` (positions in build
// coordinates of `mesh`, which has the model's vertex indexing).
void stroke(std::vector<float>& q, const TriangleMesh& mesh, size_t centre, double radius) {
  const Vec3d c = mesh.vertices[centre];
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    if (norm(mesh.vertices[v] - c) <= radius) q[v] = 1.0f;
}

// Vertices of faces that face down (need support), highest first.
std::vector<size_t> overhang_vertices(const TriangleMesh& mesh) {
  std::vector<size_t> out;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3d n = mesh.face_normal(f);
    if (n.z < -0.8 * norm(n) && mesh.vertices[mesh.faces[f][0]].z > 1.5) out.push_back(mesh.faces[f][0]);
  }
  std::sort(out.begin(), out.end(), [&](size_t a, size_t b) { return mesh.vertices[a].z > mesh.vertices[b].z; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// "" when equal, else the first line that differs in each (G-code is long: no whole-text failure output).
std::string first_difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  size_t line = 1, i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) line += a[i++] == '\n';
  auto line_at = [&](const std::string& t) {
    const size_t s0 = t.rfind('\n', i == 0 ? 0 : i - 1), e = t.find('\n', i);
    return t.substr(s0 == std::string::npos ? 0 : s0 + 1, e == std::string::npos ? std::string::npos : e - s0 - 1);
  };
  return "line " + std::to_string(line) + ": '" + line_at(a) + "' vs '" + line_at(b) + "'";
}

size_t support_extrusions(const std::string& gcode) {
  size_t n = 0;
  for (const auto& m : parse_gcode_text(gcode).moves) n += m.extrudes() && m.type.rfind("Support", 0) == 0;
  return n;
}

}  // namespace

TEST(Session, ChangedKeysRerunOnlyTheStepsThatReadThem) {
  const SessionModel model = test::bunny_lowpoly_model();
  Settings s = bunny_settings();
  Session session(model, s);
  session.ensure(Step::GCode);
  for (size_t t = 0; t < kSteps; ++t) EXPECT_EQ(session.runs(Step(t)), 1u) << step_name(Step(t));
  ASSERT_GT(support_extrusions(session.gcode()->text), 0u);

  struct Case {
    const char* assignment;
    unsigned expect;
  };
  const Case cases[] = {
      {"support.d_min_ratio=0.5", bit(Step::SupportPattern) | bit(Step::GCode)},
      {"support.z_gap=0.3", bit(Step::SupportRegions) | bit(Step::SupportPattern) | bit(Step::GCode)},
      {"support.max_work=6e7", bit(Step::SupportPattern) | bit(Step::GCode)},  // the pattern's budget, checked first
      {"support.mode=zigzag", bit(Step::SupportPattern) | bit(Step::GCode)},
      // Q is read again (here uniform, cheap: saliency would be computed only now).
      {"support.mode=curvy", bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode)},
      {"print.travel_speed=120", bit(Step::GCode)},
      {"filament.temperature=205", bit(Step::GCode)},
      {"print.infill_density=0.3", bit(Step::ObjectToolpaths) | bit(Step::SupportPattern) | bit(Step::GCode)},
      {"print.layer_height=0.25", from(Step::Slice)},
      {"orient.omega=0.5", bit(Step::GCode)},  // orient.mode=none: nothing reads it but the footer
      // The bunny's Q is uniform: Q changes, and only the pattern reads it (orient.mode=none).
      {"quality.uniform_value=0.25", bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode)},
      {"quality.source=saliency", bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode)},
      {"quality.uniform_value=0.5", bit(Step::GCode)},  // not read with Q from saliency
      {"model.rotate_deg=[0,0,10]", from(Step::Place)},
  };
  for (const Case& c : cases) {
    const auto before = counts(session);
    apply_override(s, c.assignment);
    session.set_settings(s);
    session.ensure(Step::GCode);
    EXPECT_EQ(ran(before, session), c.expect) << c.assignment;
  }
  // The same settings again: nothing is stale.
  const auto before = counts(session);
  session.set_settings(s);
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), 0u);
  EXPECT_EQ(first_difference(session.gcode()->text, fresh_gcode(model, s)), "");
}

// Q is a step of its own, read by the orientation only with orient.mode=auto: a new
// quality.* value re-orients (and so re-slices) then, and a stroke does not unless asked;
// either way the pattern reads the new Q.
TEST(Session, QualityStalesItsReadersOnly) {
  const SessionModel model = test::bunny_lowpoly_model();
  Settings s = bunny_settings();
  s.orient.mode = OrientMode::Auto;
  Session session(model, s);
  session.ensure(Step::GCode);
  ASSERT_TRUE(session.oriented()->optimised);
  auto before = counts(session);
  apply_override(s, "quality.uniform_value=0.25");
  session.set_settings(s);
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), from(Step::Quality)) << "orientation reads Q";
  EXPECT_EQ(session.quality()->values, std::vector<float>(model.mesh.vertices.size(), 0.25f));

  std::vector<float> q(model.mesh.vertices.size(), 0.25f);
  q[0] = 1.0f;
  before = counts(session);
  session.set_quality(q);
  EXPECT_TRUE(session.valid(Step::Orient)) << "a stroke does not turn the model under the brush";
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode));
  EXPECT_EQ(session.quality()->values, q);
  EXPECT_EQ(session.quality()->source, "painting");
  before = counts(session);
  session.set_quality(q, /*reorient=*/true);
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), from(Step::Quality)) << "asked to, it re-orients";

  // With orient.mode=none, a quality setting reaches the pattern alone.
  apply_override(s, "orient.mode=none");
  session.set_settings(s);
  session.set_quality({});
  session.ensure(Step::GCode);
  before = counts(session);
  apply_override(s, "quality.uniform_value=0.75");
  session.set_settings(s);
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode));
  EXPECT_EQ(first_difference(session.gcode()->text, fresh_gcode(model, s)), "");
}

// Every key of the schema, changed on a session that has run: the steps it
// re-runs give the G-code of a session that starts from the new settings, so
// comparing the steps' options misses no reader of the key.
TEST(Session, EveryKeyChangeGivesTheFromScratchGcode) {
  // PrusaSlicer's U overhang at 0.6 (6 mm): support under the arm, beside the wall and on the object.
  const SessionModel model = test::shared_session_model("u_overhang.obj");
  Settings base;
  base.model.scale = 0.6;
  base.print.layer_height = 0.3;
  base.print.first_layer_height = 0.3;
  base.support.mode = SupportMode::Curvy;
  base.quality.source = QualitySourceKind::Uniform;
  base.quality.uniform_value = 0.5;
  Session session(model, base);
  session.ensure(Step::GCode);
  const std::string base_gcode = session.gcode()->text;
  ASSERT_GT(support_extrusions(base_gcode), 20u);
  size_t tried = 0;
  for (const SettingInfo& info : settings_schema()) {
    Settings s = base;
    const std::string v = info.get(base);
    std::string nv;
    switch (info.type) {
      case SettingType::Boolean: nv = v == "true" ? "false" : "true"; break;
      case SettingType::Choice:
        for (const auto& c : info.choices)
          if (c != v && nv.empty()) nv = c;
        break;
      case SettingType::String: nv = v + " ; changed"; break;
      case SettingType::Vec3: nv = "[0,0,15]"; break;
      case SettingType::Number:
      case SettingType::Integer: {
        const double x = std::stod(v);
        double y = x == 0 ? 1 : x * 1.2;
        if (info.min <= info.max) y = std::clamp(y, info.min, info.max);
        if (y == x) y = info.min;
        nv = info.type == SettingType::Integer ? std::to_string(long(std::lround(y))) : std::to_string(y);
        break;
      }
    }
    if (nv.empty() || nv == v) continue;
    try {
      apply_setting(s, info.key, nv);
      validate_settings(s);
    } catch (const Error&) {
      continue;  // a value that breaks a relation between keys: not this test's business
    }
    std::string expect;
    try {
      expect = fresh_gcode(model, s);
    } catch (const Error&) {
      continue;  // e.g. a bed too small for the model
    }
    session.set_settings(s);
    session.ensure(Step::GCode);
    EXPECT_EQ(first_difference(session.gcode()->text, expect), "") << info.key << " = " << nv;
    // Back, and run, so that the next key starts from a session with nothing stale.
    session.set_settings(base);
    session.ensure(Step::GCode);
    EXPECT_EQ(first_difference(session.gcode()->text, base_gcode), "") << info.key << " back";
    ++tried;
  }
  EXPECT_GT(tried, 60u);
}

TEST(Session, QualityStrokeRerunsThePatternOnlyAndEqualsAFreshRun) {
  const SessionModel model = test::bunny_lowpoly_model();
  Settings s = bunny_settings();
  Session session(model, s);
  session.ensure(Step::GCode);
  const TriangleMesh& built = *session.sliced()->mesh;
  const std::vector<size_t> candidates = overhang_vertices(built);
  ASSERT_GE(candidates.size(), 3u);
  std::vector<float> q(model.mesh.vertices.size(), 0.0f);
  const size_t support_layers = session.support_paths()->curvy.layers.size();
  ASSERT_GT(support_layers, 5u);
  size_t fewer = 0;
  for (size_t k = 0; k < 3; ++k) {
    stroke(q, built, candidates[k * candidates.size() / 3], 2.0);
    const auto before = counts(session);
    session.set_quality(q);
    EXPECT_FALSE(session.valid(Step::SupportPattern));
    EXPECT_TRUE(session.valid(Step::ObjectToolpaths));
    session.ensure(Step::GCode);
    EXPECT_EQ(ran(before, session), bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode));
    // The first stroke leaves uniform Q (every layer's D changes); later ones touch a few layers.
    if (k > 0 && session.support_paths()->layers_placed < support_layers) ++fewer;
    const std::string expect = fresh_gcode(model, s, q);
    EXPECT_EQ(first_difference(session.gcode()->text, expect), "") << "stroke " << k;
  }
  EXPECT_GE(fewer, 1u) << "no stroke ran fewer layers than a run from scratch";
  // Q reaches the pattern only in curvy mode: the zigzag ignores strokes (the Quality step
  // alone takes the new Q, so that quality() says what the session holds).
  apply_override(s, "support.mode=zigzag");
  session.set_settings(s);
  session.ensure(Step::GCode);
  const auto before = counts(session);
  stroke(q, built, candidates.back(), 3.0);
  session.set_quality(q);
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), bit(Step::Quality));
  EXPECT_EQ(session.quality()->values, q);
}

// A G-code-only change (printer, filament, travel) leaves the pattern and its
// per-layer cache: the next stroke still places only the layers it reaches.
TEST(Session, GcodeOnlyChangeKeepsTheCurvyCache) {
  const SessionModel model = test::bunny_lowpoly_model();
  Settings s = bunny_settings();
  Session session(model, s);
  session.ensure(Step::GCode);
  const TriangleMesh& built = *session.sliced()->mesh;
  const std::vector<size_t> candidates = overhang_vertices(built);
  ASSERT_GE(candidates.size(), 3u);
  const size_t support_layers = session.support_paths()->curvy.layers.size();
  std::vector<float> q(model.mesh.vertices.size(), 0.0f);
  stroke(q, built, candidates[0], 2.0);  // from uniform Q: every layer's field changes
  session.set_quality(q);
  session.ensure(Step::GCode);
  size_t k = 0;
  for (const char* change : {"filament.temperature=231", "printer.max_accel=1234", "print.travel_speed=140"}) {
    apply_override(s, change);
    auto before = counts(session);
    session.set_settings(s);
    session.ensure(Step::GCode);
    EXPECT_EQ(ran(before, session), bit(Step::GCode)) << change;
    stroke(q, built, candidates[candidates.size() - 1 - k++], 2.0);  // low: few layers below it
    before = counts(session);
    session.set_quality(q);
    session.ensure(Step::GCode);
    EXPECT_EQ(ran(before, session), bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode)) << change;
    EXPECT_LT(session.support_paths()->layers_placed, support_layers) << change << ": the cache was lost";
  }
  EXPECT_EQ(first_difference(session.gcode()->text, fresh_gcode(model, s, q)), "");
}

// A curvy cache checks the options it was made with: handed to a run under other options
// (its holder forgot to clear it), it is not reused, and the run is the from-scratch one.
TEST(Session, CurvyCacheMadeUnderOtherOptionsIsNotReused) {
  const SessionModel model = test::bunny_lowpoly_model();
  const Settings s = bunny_settings();
  Session session(model, s);
  session.ensure(Step::GCode);
  const auto& object = session.object_toolpaths()->layers;
  const auto& regions = session.support_regions()->support;
  const TriangleMesh& built = *session.sliced()->mesh;
  const std::vector<float> q(built.vertices.size(), 0.0f);
  CurvyCache cache;
  const SupportPaths first = make_support_paths(object, regions, built, q, s, {}, {}, &cache);
  ASSERT_TRUE(cache.state);
  const size_t layers = first.curvy.layers.size();
  ASSERT_GT(layers, 0u);
  // The same inputs: nothing to place again.
  EXPECT_EQ(make_support_paths(object, regions, built, q, s, {}, {}, &cache).layers_placed, 0u);
  Settings other = s;
  apply_override(other, "support.transition_width=1.5");  // the field, not the lattice nor Q
  const SupportPaths reused = make_support_paths(object, regions, built, q, other, {}, {}, &cache);
  const SupportPaths fresh = make_support_paths(object, regions, built, q, other);
  EXPECT_EQ(reused.layers_placed, layers);
  ASSERT_EQ(reused.groups.size(), fresh.groups.size());
  for (size_t i = 0; i < fresh.groups.size(); ++i) {
    ASSERT_EQ(bool(reused.groups[i]), bool(fresh.groups[i])) << i;
    if (!fresh.groups[i]) continue;
    ASSERT_EQ(reused.groups[i]->size(), fresh.groups[i]->size()) << i;
    for (size_t g = 0; g < fresh.groups[i]->size(); ++g) {
      const auto &a = (*reused.groups[i])[g].paths, &b = (*fresh.groups[i])[g].paths;
      ASSERT_EQ(a.size(), b.size()) << i;
      for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].points, b[k].points) << "layer " << i << " path " << k;
    }
  }
}

// The Studio's refinement under the brush gives the session a new mesh of the
// same surface: the placed, oriented and sliced meshes follow without slicing
// again, as a fresh session on the refined mesh would place them.
TEST(Session, RefinedMeshKeepsTheSlicesAndFollowsThePlacement) {
  const SessionModel model = test::bunny_lowpoly_model();
  Settings s = bunny_settings();
  Session session(model, s);
  session.set_rotation({30, 0, 15});
  session.ensure(Step::GCode);
  // Split the faces near the top of the file mesh.
  SessionModel refined = model;
  std::vector<uint32_t> opp;
  const BBox3d b = model.mesh.bbox();
  RefineOptions ro;
  ro.max_edge = 0.02 * b.diagonal();
  const RefineResult rr = refine_faces(refined.mesh, opp, [&](uint32_t f) {
    return refined.mesh.vertices[refined.mesh.faces[f][0]].z > b.max.z - 0.2 * b.size().z;
  }, ro);
  ASSERT_GT(rr.faces_added, 10u);
  const std::vector<float> q(refined.mesh.vertices.size(), 0.5f);
  const auto before = counts(session);
  session.set_model_mesh(refined.mesh, q);
  EXPECT_TRUE(session.valid(Step::Slice));
  EXPECT_TRUE(session.valid(Step::SupportRegions));
  EXPECT_FALSE(session.valid(Step::SupportPattern));
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), bit(Step::SupportPattern) | bit(Step::GCode));
  EXPECT_GT(support_extrusions(session.gcode()->text), 0u);
  Session fresh(refined, s);
  fresh.set_rotation({30, 0, 15});
  fresh.ensure(Step::Slice);
  const TriangleMesh &kept = *session.sliced()->mesh, &expect = *fresh.sliced()->mesh;
  ASSERT_EQ(kept.vertices.size(), expect.vertices.size());
  EXPECT_EQ(kept.faces, expect.faces);
  for (size_t v = 0; v < kept.vertices.size(); ++v)
    ASSERT_LT(norm(kept.vertices[v] - expect.vertices[v]), 1e-9) << "vertex " << v;
  // Another surface is no refinement: everything from placement runs again.
  SessionModel other = model;
  for (Vec3d& v : other.mesh.vertices) v.z *= 1.5;
  const auto before2 = counts(session);
  session.set_model_mesh(other.mesh, std::vector<float>(other.mesh.vertices.size(), 0.5f));
  EXPECT_FALSE(session.valid(Step::Place));
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before2, session), from(Step::Place));
}

TEST(Session, RotationRerunsFromSlicing) {
  const SessionModel model = test::bunny_lowpoly_model();
  const Settings s = bunny_settings();
  Session session(model, s);
  session.ensure(Step::GCode);
  const Vec3d size0 = session.sliced()->mesh->bbox().size();
  const auto before = counts(session);
  session.set_rotation({90, 0, 0});
  EXPECT_TRUE(session.valid(Step::Orient));
  EXPECT_FALSE(session.valid(Step::Slice));
  session.ensure(Step::GCode);
  EXPECT_EQ(ran(before, session), from(Step::Slice));
  const Vec3d size1 = session.sliced()->mesh->bbox().size();
  EXPECT_NEAR(size1.z, size0.y, 1e-6);  // about X: Y becomes Z
  EXPECT_NEAR(session.sliced()->mesh->bbox().min.z, 0, 1e-9);  // dropped on the bed again
  EXPECT_EQ(first_difference(session.gcode()->text, fresh_gcode(model, s, {}, {90, 0, 0})), "");
}

TEST(Session, CancelLeavesEarlierResultsAndAConsistentCache) {
  const SessionModel model = test::bunny_lowpoly_model();
  const Settings s = bunny_settings();
  Session session(model, s);
  CancelToken cancel;
  Progress p;
  p.cancel = &cancel;
  p.report = [&](std::string_view stage, double) {  // in the pattern (the regions report "support" too)
    if (stage == "support" && session.valid(Step::SupportRegions)) cancel.cancel();
  };
  EXPECT_THROW(session.ensure(Step::GCode, p), Cancelled);
  EXPECT_TRUE(session.valid(Step::Slice));
  EXPECT_TRUE(session.valid(Step::ObjectToolpaths));
  EXPECT_TRUE(session.valid(Step::SupportRegions));
  EXPECT_FALSE(session.valid(Step::SupportPattern));
  EXPECT_FALSE(session.valid(Step::GCode));
  EXPECT_EQ(session.gcode(), nullptr);
  const auto sliced = session.sliced();
  ASSERT_NE(sliced, nullptr);
  session.ensure(Step::GCode);  // resumes at the pattern
  EXPECT_EQ(session.runs(Step::Slice), 1u);
  EXPECT_EQ(session.sliced(), sliced);
  const std::string first = session.gcode()->text;
  EXPECT_EQ(first_difference(first, fresh_gcode(model, s)), "");

  // A stroke whose incremental run is cancelled half-way; the next run still equals a fresh one.
  std::vector<float> q(model.mesh.vertices.size(), 0.0f);
  const auto cands = overhang_vertices(*sliced->mesh);
  ASSERT_FALSE(cands.empty());
  stroke(q, *sliced->mesh, cands.front(), 2.0);
  session.set_quality(q);
  session.ensure(Step::GCode);
  stroke(q, *sliced->mesh, cands[cands.size() / 2], 2.0);
  session.set_quality(q);
  CancelToken cancel2;
  int reports = 0;
  p.cancel = &cancel2;
  p.report = [&](std::string_view stage, double) {
    if (stage == "support" && ++reports == 2) cancel2.cancel();  // the regions are valid: the pattern's
  };
  try {
    session.ensure(Step::GCode, p);
  } catch (const Cancelled&) {
  }
  const auto snapshot = session.gcode();  // null when the cancel came in time, else the finished run
  session.ensure(Step::GCode);
  EXPECT_EQ(first_difference(session.gcode()->text, fresh_gcode(model, s, q)), "");
  if (snapshot) {
    EXPECT_EQ(first_difference(snapshot->text, session.gcode()->text), "");
  }
}

TEST(Session, SnapshotsOutliveInvalidation) {
  const SessionModel model = test::bunny_lowpoly_model();
  Settings s = bunny_settings();
  Session session(model, s);
  session.ensure(Step::GCode);
  const auto paths = session.support_paths();
  const auto gcode = session.gcode();
  apply_override(s, "support.d_max=2.5");
  session.set_settings(s);
  EXPECT_EQ(session.support_paths(), nullptr);
  ASSERT_NE(paths, nullptr);
  size_t groups = 0;
  for (const auto& g : paths->groups) groups += g ? g->size() : 0;
  EXPECT_GT(groups, 0u);
  EXPECT_GT(support_extrusions(gcode->text), 0u);
  EXPECT_THROW(session.set_quality(std::vector<float>(3, 0.f)), Error);
}
