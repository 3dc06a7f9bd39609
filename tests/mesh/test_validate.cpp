// Welding and validation/repair on meshes with known defects.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "curvy/core/error.hpp"
#include "curvy/mesh/validate.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

/// Every face as its own three vertices (what an STL gives).
TriangleMesh to_soup(const TriangleMesh& m) {
  TriangleMesh s;
  for (const auto& f : m.faces) {
    const uint32_t b = uint32_t(s.vertices.size());
    for (uint32_t v : f) s.vertices.push_back(m.vertices[v]);
    s.faces.push_back({b, b + 1, b + 2});
  }
  return s;
}

/// A closed UV sphere (welded, poles shared), faces outwards.
TriangleMesh make_sphere(double r, Vec3d c, int n = 16) {
  TriangleMesh m;
  const double pi = std::acos(-1.0);
  m.vertices.push_back(c + Vec3d{0, 0, -r});
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = pi * i / n - pi / 2, ph = pi * j / n;
      m.vertices.push_back(c + Vec3d{r * std::cos(th) * std::cos(ph), r * std::cos(th) * std::sin(ph), r * std::sin(th)});
    }
  m.vertices.push_back(c + Vec3d{0, 0, r});
  const uint32_t top = uint32_t(m.vertices.size() - 1), w = uint32_t(2 * n);
  auto at = [&](int i, int j) { return uint32_t(1 + (i - 1) * int(w) + (j % int(w))); };
  for (int j = 0; j < 2 * n; ++j) {
    m.faces.push_back({0, at(1, j + 1), at(1, j)});
    m.faces.push_back({top, at(n - 1, j), at(n - 1, j + 1)});
    for (int i = 1; i < n - 1; ++i) {
      m.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  if (m.volume() < 0)
    for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

TriangleMesh inverted(TriangleMesh m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

TEST(Weld, SoupBecomesIndexedInFirstOccurrenceOrder) {
  const TriangleMesh box = test::make_box(2, 3, 4);
  TriangleMesh soup = to_soup(box);
  weld_vertices(soup);
  ASSERT_EQ(soup.vertices.size(), 8u);
  // Order kept: welded vertex k is the k-th distinct coordinate in soup order.
  std::vector<Vec3d> distinct;
  for (const auto& f : box.faces)
    for (uint32_t v : f)
      if (std::find(distinct.begin(), distinct.end(), box.vertices[v]) == distinct.end())
        distinct.push_back(box.vertices[v]);
  EXPECT_EQ(soup.vertices, distinct);
  for (size_t f = 0; f < box.faces.size(); ++f)
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(soup.vertices[soup.faces[f][k]], box.vertices[box.faces[f][k]]);
}

TEST(Weld, DeterministicAndKeepsFirstQuality) {
  TriangleMesh a = to_soup(test::make_cylinder(3, 5, 40));
  for (size_t i = 0; i < a.vertices.size(); ++i) a.quality.push_back(float(i) / float(a.vertices.size()));
  TriangleMesh b = a;
  weld_vertices(a);
  weld_vertices(b);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.quality, b.quality);
  EXPECT_EQ(a.vertices.size(), 82u);
  EXPECT_EQ(a.quality[0], 0.f);  // the first corner's quality wins
  TriangleMesh again = a;
  weld_vertices(again);  // idempotent
  EXPECT_EQ(again.vertices, a.vertices);
  EXPECT_EQ(again.faces, a.faces);
}

TEST(Weld, NegativeZeroWeldsWithZero) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, -0.0}};
  m.faces = {{0, 1, 2}, {3, 2, 1}};
  weld_vertices(m);
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.faces[1][0], 0u);
}

TEST(Validate, CleanBoxHasNoMessages) {
  TriangleMesh m = test::make_box(10, 10, 10);
  const ValidationReport r = validate_and_repair(m, "box");
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.shells, 1u);
  EXPECT_TRUE(r.messages().empty());
}

TEST(Validate, TwoFlippedFacesAreRepaired) {
  TriangleMesh m = test::make_box(10, 10, 10);
  std::swap(m.faces[3][1], m.faces[3][2]);
  std::swap(m.faces[8][1], m.faces[8][2]);
  const ValidationReport r = validate_and_repair(m, "box");
  EXPECT_EQ(r.flipped_faces, 2u);
  EXPECT_EQ(r.inverted_shells, 0u);
  EXPECT_NEAR(m.volume(), 1000, 1e-9);
  ASSERT_FALSE(r.messages().empty());
  EXPECT_EQ(r.messages()[0], "repaired: flipped 2 faces to agree with their neighbours");
  const ValidationReport again = validate_and_repair(m, "box");
  EXPECT_EQ(again.flipped_faces, 0u);
}

TEST(Validate, InsideOutBoxIsTurned) {
  TriangleMesh m = test::make_box(10, 10, 10);
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  ASSERT_LT(m.volume(), 0);
  const ValidationReport r = validate_and_repair(m, "box");
  EXPECT_EQ(r.inverted_shells, 1u);
  EXPECT_EQ(r.flipped_faces, 0u);
  EXPECT_NEAR(m.volume(), 1000, 1e-9);
}

TEST(Validate, DuplicateAndDegenerateFacesAreRemoved) {
  TriangleMesh m = test::make_box(10, 10, 10);
  m.faces.push_back({m.faces[4][2], m.faces[4][0], m.faces[4][1]});  // same vertex set
  m.faces.push_back({1, 1, 2});                                      // repeated vertex
  const ValidationReport r = validate_and_repair(m, "box");
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(m.faces.size(), 12u);
  EXPECT_TRUE(r.closed());
}

TEST(Validate, LooseZeroAreaFaceIsRemovedButNeededSliverIsKept) {
  // Loose sliver: its own three vertices, collinear; removing it opens nothing.
  TriangleMesh m = test::make_box(10, 10, 10);
  const uint32_t b = uint32_t(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {{20, 0, 0}, {21, 0, 0}, {22, 0, 0}});
  m.faces.push_back({b, b + 1, b + 2});
  ValidationReport r = validate_and_repair(m, "box");
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.zero_area_faces_kept, 0u);
  EXPECT_TRUE(r.closed());

  // T-junction: the top of a box split so that one triangle has vertex M on the
  // edge A-B of its neighbour; the zero-area face (A, M, B) closes the crack.
  TriangleMesh t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0, 0}, {0.3, 0.3, 1}};
  // Tetrahedron-like closed surface: base split at M (3) on edge 0-1.
  t.faces = {{0, 2, 3}, {3, 2, 1}, {0, 3, 1},  // base (the last is the sliver A, M, B)
             {0, 1, 4}, {1, 2, 4}, {2, 0, 4}};
  r = validate_and_repair(t, "tjunction");
  EXPECT_EQ(r.zero_area_faces_kept, 1u);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_TRUE(r.closed());
}

TEST(Validate, OpenBoxReportsBoundaryEdges) {
  TriangleMesh m = test::make_box(10, 10, 10);
  m.faces.erase(m.faces.begin(), m.faces.begin() + 2);  // remove the bottom
  const ValidationReport r = validate_and_repair(m, "open");
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_FALSE(r.closed());
  bool warned = false;
  for (const auto& s : r.messages()) warned |= s.rfind("warning: 4 boundary edges", 0) == 0;
  EXPECT_TRUE(warned);
}

TEST(Validate, SeparateShellsAreCounted) {
  TriangleMesh m = test::make_t_shape();
  const ValidationReport r = validate_and_repair(m, "t");
  EXPECT_EQ(r.shells, 2u);
  EXPECT_TRUE(r.closed());
}

// A closed shell inside another with the opposite orientation is a cavity, not
// an error: a hollow cube keeps its inward-facing inner shell.
TEST(Validate, HollowCubeKeepsItsCavity) {
  TriangleMesh m = test::merge({test::make_box(20, 20, 20), inverted(test::make_box(10, 10, 10, {5, 5, 5}))});
  ASSERT_NEAR(m.volume(), 8000 - 1000, 1e-6);
  const ValidationReport r = validate_and_repair(m, "hollow");
  EXPECT_EQ(r.inverted_shells, 0u);
  EXPECT_EQ(r.cavities, 1u);
  EXPECT_NEAR(m.volume(), 7000, 1e-6) << "the cavity is still a cavity";
}

// Orientation follows nesting depth: a sphere in a sphere, both inside out,
// becomes a hollow ball (the outer one turned, the inner one a cavity); a third
// inside (depth 2, inside out) a solid core again. Both facing out is a union
// (as in PrusaSlicer's extruder_idler.obj) and left.
TEST(Validate, ShellsAreOrientedByNestingDepth) {
  const TriangleMesh outer = make_sphere(20, {0, 0, 20}), inner = make_sphere(10, {0, 0, 20}),
                     core = make_sphere(5, {1, 0, 20});
  const double vo = outer.volume(), vi = inner.volume(), vc = core.volume();
  TriangleMesh both_in = test::merge({inverted(outer), inverted(inner)});
  ValidationReport r = validate_and_repair(both_in, "spheres");
  EXPECT_EQ(r.inverted_shells, 1u);
  EXPECT_EQ(r.cavities, 1u);
  EXPECT_NEAR(both_in.volume(), vo - vi, 1e-6 * vo);
  TriangleMesh both_out = test::merge({outer, inner});
  r = validate_and_repair(both_out, "spheres out");
  EXPECT_EQ(r.inverted_shells, 0u);
  EXPECT_NEAR(both_out.volume(), vo + vi, 1e-6 * vo);
  TriangleMesh three = test::merge({inverted(outer), inverted(inner), inverted(core)});
  r = validate_and_repair(three, "three spheres");
  EXPECT_EQ(r.inverted_shells, 2u) << "outer and core turned, the cavity left";
  EXPECT_EQ(r.cavities, 1u);
  EXPECT_NEAR(three.volume(), vo - vi + vc, 1e-6 * vo);
}

// Two separate bodies, one inside out: the inverted one is turned, the other
// left; overlapping bodies (not nested) both face outwards.
TEST(Validate, SeparateInvertedBodyIsTurnedAndOverlappingBodiesAreNotCavities) {
  TriangleMesh m = test::merge({test::make_box(10, 10, 10), inverted(test::make_box(10, 10, 10, {20, 0, 0}))});
  ValidationReport r = validate_and_repair(m, "two");
  EXPECT_EQ(r.inverted_shells, 1u);
  EXPECT_NEAR(m.volume(), 2000, 1e-6);
  TriangleMesh overlap = test::merge({test::make_box(20, 20, 20), test::make_box(10, 10, 30, {5, 5, 5})});
  r = validate_and_repair(overlap, "overlap");
  EXPECT_EQ(r.inverted_shells, 0u);
  EXPECT_EQ(r.cavities, 0u);
  EXPECT_NEAR(overlap.volume(), 8000 + 3000, 1e-6);
}

TEST(Validate, NaNVertexIsFatalAndNamed) {
  TriangleMesh m = test::make_box(1, 1, 1);
  m.vertices[5].y = std::numeric_limits<double>::quiet_NaN();
  try {
    validate_and_repair(m, "nan.stl");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput));
    EXPECT_NE(std::string(e.what()).find("vertex 5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nan.stl"), std::string::npos) << e.what();
  }
}

TEST(Validate, OutOfRangeIndexIsFatalAndNamed) {
  TriangleMesh m = test::make_box(1, 1, 1);
  m.faces[7][2] = 99;
  try {
    validate_and_repair(m, "bad.obj");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput));
    EXPECT_NE(std::string(e.what()).find("face 7 refers to vertex 99 but the mesh has 8 vertices"),
              std::string::npos) << e.what();
  }
}

TEST(Validate, NoFacesIsFatal) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}};
  EXPECT_THROW(validate_and_repair(m, "empty"), Error);
}

}  // namespace
}  // namespace curvy
