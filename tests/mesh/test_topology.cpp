// The mesh topology: adjacency invariants over every shared model (all closed)
// and the written-down degeneracy rules on small constructed cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/mesh/validate.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

/// Connected components of faces joined across edges (a reference flood, not the topology's).
size_t face_components(const MeshTopology& t) {
  std::vector<char> seen(t.face_count(), 0);
  size_t n = 0;
  for (uint32_t seed = 0; seed < t.face_count(); ++seed) {
    if (seen[seed]) continue;
    ++n;
    std::vector<uint32_t> stack{seed};
    seen[seed] = 1;
    while (!stack.empty()) {
      const uint32_t f = stack.back();
      stack.pop_back();
      t.for_each_adjacent_face(f, [&](uint32_t g) {
        if (!seen[g]) seen[g] = 1, stack.push_back(g);
      });
    }
  }
  return n;
}

/// The invariants every topology satisfies, closed or not.
void expect_consistent(const TriangleMesh& m, const MeshTopology& t) {
  ASSERT_EQ(t.face_count(), m.faces.size());
  ASSERT_EQ(t.vertex_count(), m.vertices.size());
  EXPECT_EQ(t.faces(), m.faces);
  // Every corner is listed once, under its own vertex, ascending.
  size_t corners = 0;
  for (uint32_t v = 0; v < t.vertex_count(); ++v) {
    const auto cs = t.vertex_corners(v);
    EXPECT_TRUE(std::is_sorted(cs.begin(), cs.end()));
    for (const uint32_t c : cs) EXPECT_EQ(m.faces[c / 3][c % 3], v);
    corners += cs.size();
  }
  EXPECT_EQ(corners, 3 * m.faces.size());
  // Every side is listed once, under the edge of its own vertex pair; edges ascend by (lo, hi).
  size_t sides = 0;
  std::array<uint32_t, 2> prev{0, 0};
  for (uint32_t e = 0; e < t.edge_count(); ++e) {
    const auto ev = t.edge_vertices(e);
    EXPECT_LE(ev[0], ev[1]);
    if (e > 0) {
      EXPECT_LT(prev, ev);
    }
    prev = ev;
    const auto ss = t.edge_sides(e);
    EXPECT_EQ(ss.size(), t.edge_face_count(e));
    EXPECT_TRUE(std::is_sorted(ss.begin(), ss.end()));
    for (const uint32_t s : ss) {
      EXPECT_EQ(t.side_edge(s), e);
      EXPECT_EQ((std::array{std::min(t.side_tail(s), t.side_head(s)), std::max(t.side_tail(s), t.side_head(s))}), ev);
    }
    sides += ss.size();
  }
  EXPECT_EQ(sides, 3 * m.faces.size());
}

class TopologyOnSharedModels : public ::testing::TestWithParam<test::ModelCase> {};

TEST_P(TopologyOnSharedModels, ClosedManifoldInvariants) {
  TriangleMesh m = load_mesh(GetParam().path());
  const ValidationReport r = validate_and_repair(m, GetParam().file);
  ASSERT_TRUE(r.closed());
  const MeshTopology t(m);
  expect_consistent(m, t);
  // Closed: every edge has exactly two faces, traversed in opposite directions
  // (validation oriented them), so 2E = 3F.
  EXPECT_EQ(t.boundary_edge_count(), 0u);
  EXPECT_EQ(t.non_manifold_edge_count(), 0u);
  EXPECT_EQ(2 * t.edge_count(), 3 * t.face_count());
  for (uint32_t e = 0; e < t.edge_count(); ++e) {
    ASSERT_EQ(t.edge_kind(e), EdgeKind::Manifold);
    const auto ss = t.edge_sides(e);
    EXPECT_EQ(t.side_tail(ss[0]), t.side_head(ss[1]));
    EXPECT_EQ(t.side_head(ss[0]), t.side_tail(ss[1]));
  }
  // Each 1-ring neighbour appears exactly twice (once per face of the shared
  // edge); there are as many distinct neighbours as edges at the vertex.
  std::vector<uint32_t> degree(t.vertex_count(), 0);
  for (uint32_t e = 0; e < t.edge_count(); ++e)
    for (const uint32_t v : t.edge_vertices(e)) ++degree[v];
  for (uint32_t v = 0; v < t.vertex_count(); ++v) {
    std::map<uint32_t, int> seen;
    t.for_each_ring_vertex(v, [&](uint32_t u) { ++seen[u]; });
    EXPECT_EQ(seen.size(), degree[v]);
    for (const auto& [u, k] : seen) ASSERT_EQ(k, 2) << "vertex " << v << " neighbour " << u;
  }
  // Each face has three neighbours, symmetric; the shells are the validator's.
  std::vector<std::multiset<uint32_t>> adj(t.face_count());
  for (uint32_t f = 0; f < t.face_count(); ++f) t.for_each_adjacent_face(f, [&](uint32_t g) { adj[f].insert(g); });
  for (uint32_t f = 0; f < t.face_count(); ++f) {
    EXPECT_EQ(adj[f].size(), 3u);
    for (const uint32_t g : adj[f]) EXPECT_EQ(adj[g].count(f), adj[f].count(g));
  }
  const size_t shells = face_components(t);
  EXPECT_EQ(shells, r.shells);
  // Euler: chi = V - E + F = 2 (shells - genus) for closed orientable surfaces.
  const long chi = long(t.vertex_count() - t.isolated_vertex_count()) - long(t.edge_count()) + long(t.face_count());
  EXPECT_EQ(chi % 2, 0) << chi;
  EXPECT_LE(chi, 2 * long(shells));
}

INSTANTIATE_TEST_SUITE_P(All, TopologyOnSharedModels, ::testing::ValuesIn(test::shared_model_suite()),
                         test::model_case_name);

TEST(Topology, SphereLikeBoxHasEulerCharacteristicTwo) {
  const TriangleMesh box = test::make_box(1, 2, 3);
  const MeshTopology t(box);
  expect_consistent(box, t);
  EXPECT_EQ(t.edge_count(), 18u);
  EXPECT_EQ(long(t.vertex_count()) - long(t.edge_count()) + long(t.face_count()), 2);
}

TEST(Topology, OpenFanHasBoundaryEdgesAndOneRingOnce) {
  // Four triangles around vertex 0: a square with its centre, open at the rim.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {5, 5, 5}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  const MeshTopology t(m);
  expect_consistent(m, t);
  EXPECT_EQ(t.edge_count(), 8u);
  EXPECT_EQ(t.boundary_edge_count(), 4u);  // the rim
  EXPECT_EQ(t.isolated_vertex_count(), 1u);  // vertex 5
  std::vector<uint32_t> ring;
  t.for_each_ring_vertex(1, [&](uint32_t u) { ring.push_back(u); });
  EXPECT_EQ(ring, (std::vector<uint32_t>{2, 0, 0, 4}));  // corner order: face 0, then face 3
  std::vector<uint32_t> adj;
  t.for_each_adjacent_face(0, [&](uint32_t g) { adj.push_back(g); });
  EXPECT_EQ(adj, (std::vector<uint32_t>{3, 1}));  // side 0 (0,1), then side 2 (2,0); side 1 (1,2) is boundary
}

TEST(Topology, NonManifoldEdgeJoinsAllItsFaces) {
  // Three fins on the edge {0, 1}.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshTopology t(m);
  expect_consistent(m, t);
  EXPECT_EQ(t.non_manifold_edge_count(), 1u);
  EXPECT_EQ(t.boundary_edge_count(), 6u);
  const uint32_t e = t.side_edge(0);
  EXPECT_EQ(t.edge_kind(e), EdgeKind::NonManifold);
  EXPECT_EQ(t.edge_face_count(e), 3u);
  EXPECT_EQ((t.edge_vertices(e)), (std::array<uint32_t, 2>{0, 1}));
  for (uint32_t f = 0; f < 3; ++f) {
    std::set<uint32_t> adj;
    t.for_each_adjacent_face(f, [&](uint32_t g) { adj.insert(g); });
    EXPECT_EQ(adj.size(), 2u);
    EXPECT_FALSE(adj.count(f));
  }
}

TEST(Topology, RepeatedVertexKeepsItsCornersAndSides) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}, {1, 1, 2}};
  const MeshTopology t(m);
  expect_consistent(m, t);
  EXPECT_EQ(t.vertex_corners(1).size(), 3u);  // twice in face 1
  const uint32_t self = t.side_edge(3);      // side (1, 1)
  EXPECT_EQ((t.edge_vertices(self)), (std::array<uint32_t, 2>{1, 1}));
  EXPECT_EQ(t.edge_face_count(t.side_edge(1)), 3u);  // {1, 2}: face 0 once, face 1 twice
}

TEST(Topology, EmptyAndBadIndices) {
  const MeshTopology empty(TriangleMesh{});
  EXPECT_EQ(empty.vertex_count(), 0u);
  EXPECT_EQ(empty.edge_count(), 0u);
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 3}};
  EXPECT_THROW(MeshTopology{m}, Error);
}

}  // namespace
}  // namespace curvy
