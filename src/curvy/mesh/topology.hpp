#pragma once
// The one connectivity structure of a triangle mesh, built once from its faces
// (no coordinates: geometry stays in TriangleMesh, STYLE.md habit 5) and shared
// by validation, slicing, saliency, the quality field and orientation.
//
// Naming: corner c = 3 f + k is face f's k-th vertex; side c is face f's edge
// from corner k to corner (k + 1) % 3. An edge is an unordered vertex pair
// {lo, hi} used by at least one side.
//
// Degeneracy rules (the structure describes the faces as given; repairing them
// is validate.hpp's job):
//  - edges are numbered by (lo, hi) ascending; each edge's sides ascending. The
//    numbering is deterministic and depends only on the face list;
//  - an edge used by 1 side is a boundary edge, by 2 a manifold edge, by more a
//    non-manifold edge; the count is of sides, so a face that uses an edge twice
//    (a repeated vertex) counts twice;
//  - a face with a repeated vertex index keeps all three corners and sides: it
//    lists twice under that vertex and has an edge {v, v};
//  - faces are adjacent when they share an edge; at a non-manifold edge every
//    face on it is adjacent to all the others, and a face that shares two edges
//    with f is visited twice (callers that need a set mark what they saw);
//  - the 1-ring lists a vertex's neighbours once per face corner, so on a closed
//    manifold each neighbour appears twice, on a boundary edge once.
//
// Thread safety: immutable after construction; every method is const and safe
// to call from several threads at once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// How many sides use an edge: one (boundary), two (manifold), more (non-manifold).
enum class EdgeKind { Boundary, Manifold, NonManifold };

/// Compressed (CSR) adjacency of a face list: vertex -> corners, side -> edge,
/// edge -> sides. O(V + F) to build (counting sorts only), 4 arrays of 3F ints.
class MeshTopology {
 public:
  MeshTopology() = default;
  /// Throws Error(BadInput) when a face refers to a vertex >= vertex_count.
  MeshTopology(const std::vector<Face>& faces, size_t vertex_count);
  explicit MeshTopology(const TriangleMesh& mesh) : MeshTopology(mesh.faces, mesh.vertices.size()) {}

  size_t vertex_count() const { return corner_start_.empty() ? 0 : corner_start_.size() - 1; }
  size_t face_count() const { return faces_.size(); }
  size_t edge_count() const { return edge_start_.empty() ? 0 : edge_start_.size() - 1; }
  /// The faces as they were when the topology was built (edit the mesh: build anew).
  const std::vector<Face>& faces() const { return faces_; }

  // --- vertices
  /// Corners at vertex v, ascending (so their faces are in face order).
  std::span<const uint32_t> vertex_corners(uint32_t v) const {
    return {corners_.data() + corner_start_[v], corners_.data() + corner_start_[v + 1]};
  }
  /// Vertices used by no face.
  size_t isolated_vertex_count() const;
  /// Calls fn(u) for the two other vertices of each corner at v, in corner order
  /// (the 1-ring with repeats, see the degeneracy rules above).
  template <class Fn>
  void for_each_ring_vertex(uint32_t v, Fn&& fn) const {
    for (const uint32_t c : vertex_corners(v)) {
      const Face& t = faces_[c / 3];
      const uint32_t k = c % 3;
      fn(t[(k + 1) % 3]);
      fn(t[(k + 2) % 3]);
    }
  }

  // --- edges
  /// The edge of side c = 3 f + k.
  uint32_t side_edge(size_t side) const { return side_edge_[side]; }
  /// The sides using edge e, ascending.
  std::span<const uint32_t> edge_sides(uint32_t e) const {
    return {edge_sides_.data() + edge_start_[e], edge_sides_.data() + edge_start_[e + 1]};
  }
  /// Number of sides using edge e (1 boundary, 2 manifold, > 2 non-manifold).
  uint32_t edge_face_count(uint32_t e) const { return edge_start_[e + 1] - edge_start_[e]; }
  EdgeKind edge_kind(uint32_t e) const {
    const uint32_t n = edge_face_count(e);
    return n == 1 ? EdgeKind::Boundary : n == 2 ? EdgeKind::Manifold : EdgeKind::NonManifold;
  }
  /// {lo, hi} with lo <= hi.
  std::array<uint32_t, 2> edge_vertices(uint32_t e) const;
  /// The vertex side c starts from and the one it goes to.
  uint32_t side_tail(size_t side) const { return faces_[side / 3][side % 3]; }
  uint32_t side_head(size_t side) const { return faces_[side / 3][(side % 3 + 1) % 3]; }
  size_t boundary_edge_count() const { return boundary_edges_; }
  size_t non_manifold_edge_count() const { return non_manifold_edges_; }

  // --- faces
  /// Calls fn(g) for every face g != f sharing an edge with f, side by side
  /// (k = 0, 1, 2), each edge's faces ascending.
  template <class Fn>
  void for_each_adjacent_face(uint32_t f, Fn&& fn) const {
    for (uint32_t k = 0; k < 3; ++k)
      for (const uint32_t s : edge_sides(side_edge_[3 * size_t(f) + k]))
        if (s / 3 != f) fn(s / 3);
  }

 private:
  std::vector<Face> faces_;
  std::vector<uint32_t> corner_start_, corners_;   ///< vertex v's corners: corners_[corner_start_[v] ..)
  std::vector<uint32_t> side_edge_;                ///< per side
  std::vector<uint32_t> edge_start_, edge_sides_;  ///< edge e's sides: edge_sides_[edge_start_[e] ..)
  size_t boundary_edges_ = 0, non_manifold_edges_ = 0;
};

}  // namespace curvy
