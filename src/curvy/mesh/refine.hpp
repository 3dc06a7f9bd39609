#pragma once
// Conforming local refinement of a triangle mesh for painting on coarse meshes:
// CAD exports carry a few long triangles, so a brush has
// no vertices to paint. PrusaSlicer's TriangleSelector splits the triangles
// under its cursor into a tree of sub-triangles kept beside the mesh; here the
// mesh itself is refined, because Q lives on its vertices (paper Sec. 3.2) and
// the slicer must still see one closed manifold.
//
// Method: longest-edge bisection with Rivara's LEPP (longest-edge propagation
// path). A selected triangle is split at the midpoint of its longest edge
// together with the triangle across that edge; when that neighbour's own
// longest edge is another (longer) one, the neighbour is split first. Every
// split cuts an edge and both its faces at once, so the mesh stays conforming
// (no T-junctions), closed and manifold where it was; a midpoint lies on the
// straight edge, so the surface, its area and the enclosed volume do not
// change; and bisecting by the longest edge keeps the angles bounded.
//
// Degeneracy rules:
//  - "longest" is a strict total order: squared length, ties broken by the
//    edge's (lo, hi) vertex indices, so both faces of an edge agree and LEPP
//    ends;
//  - a boundary edge (one face) is split with its one face;
//  - an edge with more than two faces (non-manifold), or a face meeting itself
//    across the edge, is never split: the triangle is left as it is.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/mesh/topology.hpp"

namespace curvy {

/// Side c = 3 f + k (topology.hpp naming) -> the side on the same edge in the
/// face across, or one of these markers.
inline constexpr uint32_t kBoundarySide = 0xFFFFFFFFu;
inline constexpr uint32_t kNonManifoldSide = 0xFFFFFFFEu;

/// The opposite side of every side (3 F entries), from the topology.
std::vector<uint32_t> opposite_sides(const MeshTopology& topo);

struct RefineOptions {
  double max_edge = 1.0;          ///< selected faces are split until their longest edge is <= this (mesh units)
  size_t max_new_faces = 200000;  ///< at most this many faces are added by one call
  /// Non-null: only these faces are asked first (besides the faces splits make or
  /// rewrite), instead of every face; a superset of the selected faces from a spatial
  /// query keeps a call's cost to the faces near the brush.
  const std::vector<uint32_t>* candidates = nullptr;
};

struct RefineResult {
  size_t faces_added = 0;
  /// Per added vertex (appended in order): the edge it is the midpoint of. A
  /// parent always comes before its child, so values interpolate in order.
  std::vector<std::array<uint32_t, 2>> parents;
  /// Faces that existed before the call and were rewritten (each once, ascending).
  std::vector<uint32_t> changed_faces;
  std::vector<Face> changed_faces_before;  ///< what each of changed_faces was before the call
  bool capped = false;  ///< stopped at max_new_faces with selected faces still too long
};

/// Refines `mesh` where select(f) says so: every face f for which select(f)
/// holds and whose longest edge exceeds max_edge is bisected (with its LEPP)
/// until it is short enough or no longer selected; faces made by a split are
/// asked again. Vertices are only appended and faces rewritten or appended;
/// `opposite` (from opposite_sides) is kept up to date. `select` sees the
/// current mesh and may be asked about a face several times.
RefineResult refine_faces(TriangleMesh& mesh, std::vector<uint32_t>& opposite,
                          const std::function<bool(uint32_t face)>& select, const RefineOptions& opt);

/// The point of triangle (a, b, c) closest to p.
Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace curvy
