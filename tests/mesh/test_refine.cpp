// Conforming refinement under a brush (refine.hpp) on the coarse CAD models:
// the refined mesh is still closed and manifold, encloses the same volume with
// the same surface, and is fine where it was asked to be.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/refine.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/mesh/validate.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

TriangleMesh load_clean(const char* name) {
  TriangleMesh m = load_mesh(test::shared_models_dir() / name);
  validate_and_repair(m, name);
  return m;
}

double surface_area(const TriangleMesh& m) {
  double a = 0;
  for (size_t f = 0; f < m.faces.size(); ++f) a += m.face_area(f);
  return a;
}

/// The centre of the largest face: where a user paints a flat CAD face.
Vec3d largest_face_center(const TriangleMesh& m, size_t* face = nullptr) {
  size_t best = 0;
  for (size_t f = 1; f < m.faces.size(); ++f)
    if (m.face_area(f) > m.face_area(best)) best = f;
  if (face) *face = best;
  const Face& t = m.faces[best];
  return (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
}

double longest_edge(const TriangleMesh& m, size_t f) {
  const Face& t = m.faces[f];
  double l = 0;
  for (int k = 0; k < 3; ++k) l = std::max(l, norm(m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]));
  return l;
}

bool touches_ball(const TriangleMesh& m, size_t f, const Vec3d& c, double r) {
  const Face& t = m.faces[f];
  return norm(closest_point_on_triangle(c, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) - c) <= r;
}

class RefineModels : public ::testing::TestWithParam<const char*> {};

TEST_P(RefineModels, ClosedManifoldSameVolumeAndSurfaceFineUnderTheBall) {
  const TriangleMesh before = load_clean(GetParam());
  const MeshTopology t0(before);
  ASSERT_EQ(t0.boundary_edge_count(), 0u) << "the test model is closed";
  ASSERT_EQ(t0.non_manifold_edge_count(), 0u);
  const Vec3d c = largest_face_center(before);
  const double r = 0.05 * before.bbox().diagonal(), h = r / 3;

  TriangleMesh m = before;
  std::vector<uint32_t> opp = opposite_sides(t0);
  RefineOptions opt;
  opt.max_edge = h;
  const RefineResult res = refine_faces(m, opp, [&](uint32_t f) { return touches_ball(m, f, c, r); }, opt);
  EXPECT_FALSE(res.capped);
  EXPECT_GT(res.faces_added, 20u) << "the largest face of a CAD model is much longer than r/3";
  EXPECT_EQ(m.faces.size(), before.faces.size() + res.faces_added);
  ASSERT_EQ(m.vertices.size(), before.vertices.size() + res.parents.size());

  const MeshTopology t1(m);
  EXPECT_EQ(t1.boundary_edge_count(), 0u) << "a T-junction opens the mesh";
  EXPECT_EQ(t1.non_manifold_edge_count(), 0u);
  EXPECT_EQ(opp, opposite_sides(t1)) << "the opposite sides are kept up to date";
  EXPECT_NEAR(m.volume(), before.volume(), 1e-9 * std::abs(before.volume()));
  EXPECT_NEAR(surface_area(m), surface_area(before), 1e-9 * surface_area(before));
  // Validation finds nothing to repair: no slivers of zero area, nothing flipped.
  TriangleMesh checked = m;
  const ValidationReport rep = validate_and_repair(checked, GetParam());
  EXPECT_TRUE(rep.closed());
  EXPECT_EQ(rep.degenerate_faces + rep.flipped_faces + rep.duplicate_faces, 0u);
  EXPECT_EQ(checked.faces.size(), m.faces.size());

  // Old vertices stay where they were; new ones are midpoints of their parents.
  for (size_t v = 0; v < before.vertices.size(); ++v) ASSERT_EQ(m.vertices[v], before.vertices[v]);
  for (size_t k = 0; k < res.parents.size(); ++k) {
    const auto [a, b] = res.parents[k];
    ASSERT_LT(a, before.vertices.size() + k);
    ASSERT_LT(b, before.vertices.size() + k);
    ASSERT_EQ(m.vertices[before.vertices.size() + k], (m.vertices[a] + m.vertices[b]) * 0.5);
  }
  // Under the ball every face is at the brush's resolution; faces never rewritten are as they were.
  for (size_t f = 0; f < m.faces.size(); ++f)
    if (touches_ball(m, f, c, r)) {
      ASSERT_LE(longest_edge(m, f), h * (1 + 1e-12)) << "face " << f;
    }
  std::vector<char> changed(before.faces.size(), 0);
  for (uint32_t f : res.changed_faces) changed[f] = 1;
  for (size_t f = 0; f < before.faces.size(); ++f)
    if (!changed[f]) {
      ASSERT_EQ(m.faces[f], before.faces[f]);
    }
  // Far from the ball (beyond the longest edge of the model plus r), nothing changed.
  double longest = 0;
  for (size_t f = 0; f < before.faces.size(); ++f) longest = std::max(longest, longest_edge(before, f));
  for (uint32_t f : res.changed_faces) {
    const Face& t = before.faces[f];
    const Vec3d q = closest_point_on_triangle(c, before.vertices[t[0]], before.vertices[t[1]], before.vertices[t[2]]);
    EXPECT_LE(norm(q - c), r + 2 * longest);
  }
  // Angles stay bounded (longest-edge bisection): no face much worse than the worst input face.
  auto min_angle = [](const TriangleMesh& mm, size_t f) {
    const Face& t = mm.faces[f];
    double a = kPi;
    for (int k = 0; k < 3; ++k) {
      const Vec3d u = normalized(mm.vertices[t[(k + 1) % 3]] - mm.vertices[t[k]]);
      const Vec3d w = normalized(mm.vertices[t[(k + 2) % 3]] - mm.vertices[t[k]]);
      a = std::min(a, std::acos(std::clamp(dot(u, w), -1.0, 1.0)));
    }
    return a;
  };
  double worst_in = kPi, worst_out = kPi;
  for (size_t f = 0; f < before.faces.size(); ++f) worst_in = std::min(worst_in, min_angle(before, f));
  for (size_t f = 0; f < m.faces.size(); ++f) worst_out = std::min(worst_out, min_angle(m, f));
  EXPECT_GE(worst_out, 0.5 * worst_in - 1e-12);
}

TEST_P(RefineModels, BudgetCapsTheNewFacesAndKeepsTheMeshClosed) {
  TriangleMesh m = load_clean(GetParam());
  const size_t faces0 = m.faces.size();
  const Vec3d c = largest_face_center(m);
  const double r = 0.1 * m.bbox().diagonal();
  std::vector<uint32_t> opp;  // built by the call
  RefineOptions opt;
  opt.max_edge = r / 30;
  opt.max_new_faces = 500;
  const RefineResult res = refine_faces(m, opp, [&](uint32_t f) { return touches_ball(m, f, c, r); }, opt);
  EXPECT_TRUE(res.capped);
  EXPECT_LE(res.faces_added, 500u);
  EXPECT_GT(res.faces_added, 400u);
  EXPECT_EQ(m.faces.size(), faces0 + res.faces_added);
  const MeshTopology t(m);
  EXPECT_EQ(t.boundary_edge_count(), 0u);
  EXPECT_EQ(t.non_manifold_edge_count(), 0u);
}

INSTANTIATE_TEST_SUITE_P(CoarseCad, RefineModels, ::testing::Values("castle.stl", "u_overhang.obj", "mushroom.obj"));

TEST(Refine, BoundaryEdgeSplitsItsOneFaceAndNothingIsSelectedNothingChanges) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {10, 10, 0}};
  m.faces = {{0, 1, 3}, {0, 3, 2}};  // an open square
  std::vector<uint32_t> opp;
  RefineOptions opt;
  opt.max_edge = 100;
  EXPECT_EQ(refine_faces(m, opp, [](uint32_t) { return true; }, opt).faces_added, 0u) << "already fine enough";
  opt.max_edge = 2;
  const RefineResult none = refine_faces(m, opp, [](uint32_t) { return false; }, opt);
  EXPECT_EQ(none.faces_added, 0u);
  const RefineResult all = refine_faces(m, opp, [](uint32_t) { return true; }, opt);
  EXPECT_GT(all.faces_added, 50u);
  double area = 0;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    area += m.face_area(f);
    EXPECT_LE(longest_edge(m, f), 2.0);
  }
  EXPECT_NEAR(area, 100.0, 1e-9);
  const MeshTopology t(m);
  EXPECT_EQ(t.boundary_edge_count(), 4u * 8u) << "each 10-long side in 8 pieces of 1.25";
  EXPECT_EQ(t.non_manifold_edge_count(), 0u);
}

TEST(Refine, ClosestPointOnTriangle) {
  const Vec3d a{0, 0, 0}, b{4, 0, 0}, c{0, 4, 0};
  EXPECT_EQ(closest_point_on_triangle({1, 1, 5}, a, b, c), (Vec3d{1, 1, 0}));
  EXPECT_EQ(closest_point_on_triangle({-1, -1, 0}, a, b, c), a);
  EXPECT_EQ(closest_point_on_triangle({2, -3, 1}, a, b, c), (Vec3d{2, 0, 0}));
  const Vec3d q = closest_point_on_triangle({3, 3, 0}, a, b, c);
  EXPECT_NEAR(q.x, 2, 1e-12);
  EXPECT_NEAR(q.y, 2, 1e-12);
}

}  // namespace
}  // namespace curvy
