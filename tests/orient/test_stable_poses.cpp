// Build orientation a printer accepts: the convex hull and its facets, the
// solid's centre of mass, stable poses, and the print objective choosing a
// pose that rests on a flat face, on constructed parts and every shared model.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

/// A prism: the profile (x, z), counter-clockwise and star-shaped from its
/// first point, extruded along y by `depth`.
TriangleMesh extrude_xz(const std::vector<Vec2d>& prof, double depth) {
  TriangleMesh m;
  const uint32_t n = uint32_t(prof.size());
  for (double y : {0.0, depth})
    for (const Vec2d& p : prof) m.vertices.push_back({p.x, y, p.y});
  for (uint32_t i = 1; i + 1 < n; ++i) {
    m.faces.push_back({0, i, i + 1});              // y = 0 side, seen from -y: (x, z) counter-clockwise
    m.faces.push_back({n, n + i + 1, n + i});      // y = depth side
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    m.faces.push_back({i, n + i, n + j});
    m.faces.push_back({i, n + j, j});
  }
  if (m.volume() < 0)
    for (Face& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

/// Geodesic sphere (icosahedron, `levels` times split), radius r.
TriangleMesh icosphere(double r, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  for (Vec3d v : {Vec3d{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                  {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}})
    m.vertices.push_back(normalized(v));
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4},   {3, 4, 2},  {3, 2, 6},  {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::vector<Face> next;
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(normalized(m.vertices[a] + m.vertices[b]));
      return mid[key] = uint32_t(m.vertices.size() - 1);
    };
    for (const Face& f : m.faces) {
      const uint32_t a = middle(f[0], f[1]), b = middle(f[1], f[2]), c = middle(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    m.faces = next;
  }
  for (Vec3d& v : m.vertices) v = v * r;
  return m;
}

TriangleMesh placed(const test::ModelCase& c) {
  TriangleMesh m = load_mesh(c.path());
  validate_and_repair(m, c.file);
  PlacementOptions o;
  o.scale = c.scale;
  o.up = c.up;
  o.max_z_mm = o.bed_x_mm = o.bed_y_mm = 1e6;
  place_on_bed(m, o);
  return m;
}

Vec3d chosen_up(const OrientResult& r) { return orient_up_direction(r.alpha, r.beta); }

}  // namespace

TEST(ConvexHull, ContainsEveryPointAndMergesABoxIntoSixFaces) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3d> pts;
  for (int i = 0; i < 3000; ++i) pts.push_back({u(rng), u(rng) * 2, u(rng) * 0.5});
  const ConvexHull h = convex_hull(pts);
  ASSERT_FALSE(h.triangles.empty());
  for (const auto& t : h.triangles) {
    const Vec3d n = normalized(cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]));
    for (const Vec3d& p : pts) ASSERT_LE(dot(n, p - pts[t[0]]), 1e-9);
  }
  // Euler: a closed triangulated sphere has F = 2V - 4.
  std::set<uint32_t> used;
  for (const auto& t : h.triangles) used.insert(t.begin(), t.end());
  EXPECT_EQ(h.triangles.size(), 2 * used.size() - 4);
  const TriangleMesh box = test::make_box(10, 20, 30);
  const auto facets = hull_facets(box.vertices, convex_hull(box.vertices), 0.01);
  ASSERT_EQ(facets.size(), 6u);
  EXPECT_NEAR(facets[0].area, 600, 1e-9);  // 20 x 30, largest first
  EXPECT_NEAR(facets[5].area, 200, 1e-9);
  EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}).triangles.empty());  // flat
}

TEST(StablePoses, CentreOfMassIsTheSolidsNotTheVertices) {
  // An L whose vertices are mostly on the short leg: the vertex mean and the
  // solid's centroid differ; the solid's is the area-weighted one.
  const TriangleMesh l = extrude_xz({{0, 0}, {40, 0}, {40, 5}, {5, 5}, {5, 30}, {0, 30}}, 20);
  const MassProperties m = solid_mass_properties(l);
  EXPECT_NEAR(m.volume, (40 * 5 + 5 * 25) * 20, 1e-6);
  const double cx = (200 * 20 + 125 * 2.5) / 325, cz = (200 * 2.5 + 125 * 17.5) / 325;
  EXPECT_NEAR(m.centroid.x, cx, 1e-9);
  EXPECT_NEAR(m.centroid.y, 10, 1e-9);
  EXPECT_NEAR(m.centroid.z, cz, 1e-9);
}

TEST(PrintObjective, BoxNeverEndsOnAnEdge) {
  TriangleMesh box = test::make_box(10, 20, 30);
  orient_rotate_mesh(box, 0.4, 1.1);  // placed on a corner
  const OrientResult r = optimize_orientation(box, {}, OrientOptions{});
  ASSERT_TRUE(r.stable) << r.note;
  double best = 0;
  for (Vec3d axis : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}})
    best = std::max(best, std::abs(dot(chosen_up(r), normalized(orient_rotate(0.4, 1.1, axis)))));
  EXPECT_NEAR(best, 1.0, 1e-9);  // a face down, not an edge or a corner
  EXPECT_NEAR(r.chosen.terms.bed_contact_mm2, r.chosen.pose.facet_area, 1e-6);
  for (const OrientCandidate& c : r.candidates) EXPECT_GT(c.pose.margin_fraction, 0.25);  // only faces (10 x 30: 5 / sqrt(300))
}

TEST(PrintObjective, LBracketEndsOnItsLargeFlatFace) {
  // Plate 40 x 20 with a 30 mm leg. The hull's largest facet is the slanted
  // one from the plate's end to the leg's top: the part would touch the bed
  // along two edges. The model comes in an arbitrary orientation, so its up
  // says nothing (upright weight 0).
  TriangleMesh l = extrude_xz({{0, 0}, {40, 0}, {40, 5}, {5, 5}, {5, 30}, {0, 30}}, 20);
  orient_rotate_mesh(l, 2.0, 2.2);
  OrientOptions o;
  o.weights.upright = 0;
  const OrientResult r = optimize_orientation(l, {}, o);
  ASSERT_TRUE(r.stable) << r.note;
  EXPECT_NEAR(dot(chosen_up(r), orient_rotate(2.0, 2.2, {0, 0, 1})), 1.0, 1e-9);
  EXPECT_NEAR(r.chosen.terms.bed_contact_mm2, 800, 1);
  EXPECT_NEAR(r.chosen.terms.support_volume_mm3, 0, 1e-9);
}

TEST(PrintObjective, PaintedTopKeepsTheFlatBaseDown) {
  // A dish on a flared foot: base down, the flare hangs (about 3100 mm^3 of
  // support); upside down on its rim only the dish's floor, 3 mm up, hangs
  // (about 2100 mm^3), and the supports then stand on the painted top.
  std::vector<std::pair<double, double>> prof = {{0, 0}, {10, 0}, {20, 6}, {20, 16}, {15, 16}, {15, 13}, {0, 13}};
  TriangleMesh m;
  {
    const int n = 96;
    m.vertices.push_back({0, 0, 0});
    for (size_t i = 1; i + 1 < prof.size(); ++i)
      for (int j = 0; j < n; ++j) {
        const double a = 2 * kPi * j / n;
        m.vertices.push_back({prof[i].first * std::cos(a), prof[i].first * std::sin(a), prof[i].second});
      }
    m.vertices.push_back({0, 0, 13});
    const uint32_t rings = uint32_t(prof.size() - 2), top = uint32_t(m.vertices.size() - 1);
    auto at = [&](uint32_t i, int j) { return uint32_t(1 + (i - 1) * uint32_t(n) + uint32_t(j % n)); };
    for (int j = 0; j < n; ++j) m.faces.push_back({0, at(1, j + 1), at(1, j)});
    for (uint32_t i = 1; i < rings; ++i)
      for (int j = 0; j < n; ++j) {
        m.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
        m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
      }
    for (int j = 0; j < n; ++j) m.faces.push_back({top, at(rings, j), at(rings, j + 1)});
  }
  ASSERT_GT(m.volume(), 0);
  std::vector<float> q(m.vertices.size(), 0.0f);
  for (size_t v = 0; v < q.size(); ++v) q[v] = m.vertices[v].z > 12.9 ? 1.0f : 0.0f;  // the dish: floor, wall, rim
  const OrientResult r = optimize_orientation(m, q, OrientOptions{});
  ASSERT_TRUE(r.stable) << r.note;
  EXPECT_GT(chosen_up(r).z, 1 - 1e-9);
  EXPECT_LT(r.chosen.terms.contact_high_q_mm2, 1.0);
  // The flipped pose is a candidate with less support, all of it on the painted floor.
  bool flipped = false;
  for (const OrientCandidate& c : r.candidates)
    if (c.pose.up.z < -1 + 1e-9) {
      flipped = true;
      EXPECT_LT(c.terms.support_volume_mm3, r.chosen.terms.support_volume_mm3);
      EXPECT_GT(c.terms.contact_high_q_mm2, 600);
    }
  EXPECT_TRUE(flipped);
}

TEST(PrintObjective, SphereGetsTheBestPoseWithANote) {
  const TriangleMesh s = icosphere(10, 3);
  const OrientResult r = optimize_orientation(s, {}, OrientOptions{});
  EXPECT_FALSE(r.stable);
  EXPECT_NE(r.note.find("no pose is stable within the limits"), std::string::npos) << r.note;
  EXPECT_GT(r.chosen.pose.margin, 0);  // still resting on a facet under its centre
  EXPECT_NE(orient_message(r).find("no pose is stable"), std::string::npos);
}

TEST(PrintObjective, PaperPoseOffAFlatSideSnapsOntoIt) {
  // The idler's flat side, tipped by 3.2 degrees as eq. 1-2 alone left it.
  const TriangleMesh m = placed({"extruder_idler.obj", 1, UpAxis::Z});
  const RestingPoses rp = resting_poses(m, kOnBedTolMm);
  const OrientResult r = optimize_orientation(m, {}, OrientOptions{});
  const Vec3d up = r.chosen.pose.up;
  const Vec3d side = normalized(cross(up, std::abs(up.z) < 0.9 ? Vec3d{0, 0, 1} : Vec3d{1, 0, 0}));
  const Vec3d tipped = normalized(up * std::cos(deg_to_rad(3.2)) + side * std::sin(deg_to_rad(3.2)));
  const auto snap = snap_to_resting_pose(rp, tipped, 5);
  ASSERT_TRUE(snap.has_value());
  EXPECT_NEAR(dot(rp.poses[*snap].up, up), 1.0, 1e-9);
  EXPECT_FALSE(snap_to_resting_pose(rp, tipped, 2).has_value() &&
               dot(rp.poses[*snap_to_resting_pose(rp, tipped, 2)].up, up) > 1 - 1e-9);
}

class MechanicalPart : public ::testing::TestWithParam<test::ModelCase> {};

TEST_P(MechanicalPart, RestsOnAFlatFaceWithABigContact) {
  const TriangleMesh m = placed(GetParam());
  const OrientResult r = optimize_orientation(m, {}, OrientOptions{});
  ASSERT_TRUE(r.stable) << r.note;
  const RestingPoses rp = resting_poses(m, kOnBedTolMm);
  EXPECT_GE(r.chosen.terms.bed_contact_mm2, 0.3 * rp.largest_facet_area);
}

INSTANTIATE_TEST_SUITE_P(IdlerAndAnchor, MechanicalPart,
                         ::testing::Values(test::ModelCase{"extruder_idler.obj", 1, UpAxis::Z},
                                           test::ModelCase{"anchor.obj", 40, UpAxis::Z}),
                         test::model_case_name);

class EveryModel : public ::testing::TestWithParam<test::ModelCase> {};

/// On every shared model (Q = 0): the pose rests on the bed with its centre of
/// mass well inside; where the model's up does not trade against it, its
/// support volume is within 10% of the least of any stable hull facet.
TEST_P(EveryModel, StableOnTheBedWithLittleSupport) {
  const TriangleMesh m = placed(GetParam());
  const OrientOptions o;
  const OrientResult r = optimize_orientation(m, {}, o);
  EXPECT_GT(r.chosen.terms.bed_contact_mm2, 0);
  EXPECT_GE(r.chosen.pose.margin_fraction, 0.05);
  const std::string f = GetParam().file;
  // Figurines the upright weight keeps standing, and the umbrella (no pose within the limits).
  if (f == "spot.obj" || f == "cactus.obj" || f == "bunny_lowpoly.stl" || f == "umbrella.stl") return;
  const RestingPoses rp = resting_poses(m, o.flat_tol_mm);
  const PoseEvaluator eval(m, {}, o.omega, o.p, o.overhang_angle_deg, o.first_layer_mm);
  double least = std::numeric_limits<double>::infinity();
  for (const RestingPose& p : rp.poses)
    if (p.margin_fraction >= o.min_margin && p.tip_angle_deg >= o.min_tip_angle_deg) {
      const PoseTerms t = eval(p.up);
      if (t.bed_contact_mm2 >= o.min_bed_contact_mm2) least = std::min(least, t.support_volume_mm3);
    }
  EXPECT_LE(r.chosen.terms.support_volume_mm3, 1.1 * least + 1.0) << "least " << least;
}

INSTANTIATE_TEST_SUITE_P(SharedModels, EveryModel, ::testing::ValuesIn(test::shared_model_suite()),
                         test::model_case_name);
