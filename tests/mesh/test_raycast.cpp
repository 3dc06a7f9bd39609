// Ray casting (mesh/raycast.hpp): hits where the geometry says, the nearest of
// several, misses when nothing is in the way, and the BVH agrees with a
// brute-force test of every triangle on thousands of random rays.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "curvy/mesh/raycast.hpp"

using namespace curvy;

namespace {

// Axis-aligned box [lo, hi] as 12 triangles.
void add_box(TriangleMesh& m, Vec3d lo, Vec3d hi) {
  const uint32_t b = uint32_t(m.vertices.size());
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.faces.push_back({b + uint32_t(t[0]), b + uint32_t(t[1]), b + uint32_t(t[2])});
}

// Brute force: nearest t over every face (Möller–Trumbore), -1 if none.
double brute(const TriangleMesh& m, const Vec3d& o, const Vec3d& d, uint32_t* face) {
  double best = -1;
  for (uint32_t f = 0; f < m.faces.size(); ++f) {
    const Vec3d a = m.vertices[m.faces[f][0]], e1 = m.vertices[m.faces[f][1]] - a, e2 = m.vertices[m.faces[f][2]] - a;
    const Vec3d p = cross(d, e2);
    const double det = dot(e1, p);
    if (std::abs(det) < 1e-300) continue;
    const Vec3d s = o - a;
    const double u = dot(s, p) / det;
    if (u < 0 || u > 1) continue;
    const Vec3d q = cross(s, e1);
    const double v = dot(d, q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = dot(e2, q) / det;
    if (t > 0 && (best < 0 || t < best)) { best = t; *face = f; }
  }
  return best;
}

}  // namespace

TEST(RayCast, HitsTheNearestBoxFaceAndMissesBeside) {
  TriangleMesh m;
  add_box(m, {0, 0, 0}, {10, 10, 10});
  add_box(m, {0, 0, 20}, {10, 10, 30});
  const RayCaster rc(m);
  // From above, straight down: the top box's top face at z = 30.
  auto h = rc.cast({5, 5, 100}, {0, 0, -1});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 70, 1e-9);
  EXPECT_NEAR(h->point.z, 30, 1e-9);
  EXPECT_GE(h->face, 12u);
  // Starting between the boxes, down: the lower box's top at z = 10.
  h = rc.cast({5, 5, 15}, {0, 0, -1});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->point.z, 10, 1e-9);
  EXPECT_LT(h->face, 12u);
  // From inside the lower box, up: its own top face (both sides count).
  h = rc.cast({5, 5, 5}, {0, 0, 1});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->point.z, 10, 1e-9);
  // Beside the boxes: no hit; a t_max short of the box: no hit.
  EXPECT_FALSE(rc.cast({15, 5, 100}, {0, 0, -1}));
  EXPECT_FALSE(rc.cast({5, 5, 100}, {0, 0, -1}, 60.0));
  EXPECT_FALSE(RayCaster(TriangleMesh{}).cast({0, 0, 0}, {1, 0, 0}));
}

TEST(RayCast, AgreesWithBruteForceOnRandomTriangles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-50, 50), small(-3, 3);
  TriangleMesh m;
  for (int i = 0; i < 3000; ++i) {
    const Vec3d c{U(rng), U(rng), U(rng)};
    const uint32_t b = uint32_t(m.vertices.size());
    for (int k = 0; k < 3; ++k) m.vertices.push_back(c + Vec3d{small(rng), small(rng), small(rng)});
    m.faces.push_back({b, b + 1, b + 2});
  }
  const RayCaster rc(m);
  EXPECT_GT(rc.node_count(), 500u);
  int hits = 0;
  for (int r = 0; r < 2000; ++r) {
    const Vec3d o{U(rng) * 2, U(rng) * 2, U(rng) * 2};
    const Vec3d d = normalized(Vec3d{U(rng), U(rng), U(rng)});
    uint32_t bf = 0;
    const double tb = brute(m, o, d, &bf);
    const auto h = rc.cast(o, d);
    ASSERT_EQ(bool(h), tb > 0) << "ray " << r;
    if (!h) continue;
    ++hits;
    EXPECT_NEAR(h->t, tb, 1e-9) << "ray " << r;
    EXPECT_EQ(h->face, bf) << "ray " << r;
    const auto& f = m.faces[h->face];
    const Vec3d a = m.vertices[f[0]], b = m.vertices[f[1]], c = m.vertices[f[2]];
    const Vec3d p = a + (b - a) * h->u + (c - a) * h->v;
    EXPECT_NEAR(norm(p - h->point), 0, 1e-9);
  }
  EXPECT_GT(hits, 100);
}
