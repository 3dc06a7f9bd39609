#pragma once
// 3D convex hull (Quickhull, Barber, Dobkin & Huhdanpaa 1996) and its facets:
// the planes a part can rest on. A printed part standing on the bed touches it
// with the hull facet whose outward normal points down; the candidate build
// orientations of the stable-pose search (paper Sec. 3.3, restricted to poses a
// printer accepts) are these facets.
#include <array>
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy {

/// Triangles of the hull over the input points (indices into them), counter-
/// clockwise seen from outside. Empty when the points span no volume (flat,
/// collinear, fewer than 4).
struct ConvexHull {
  std::vector<std::array<uint32_t, 3>> triangles;
  /// Neighbour across edge (v[i], v[i+1]) of each triangle.
  std::vector<std::array<uint32_t, 3>> neighbours;
};

/// Points closer than `eps` to a hull plane count as on it (and are dropped);
/// eps <= 0 picks 1e-9 of the points' bounding-box diagonal.
ConvexHull convex_hull(const std::vector<Vec3d>& points, double eps = 0);

/// A planar face of the hull: adjacent hull triangles whose vertices lie
/// within `flat_tol` of the plane of the largest one merged into one polygon.
struct HullFacet {
  Vec3d normal;                 ///< outward unit normal (the pose's "down")
  double offset = 0;            ///< plane: dot(normal, p) = offset for p on it
  std::vector<uint32_t> points; ///< the facet's polygon, input indices, counter-clockwise from outside
  double area = 0;              ///< polygon area (units^2)
};

/// The hull's facets, largest first. Triangles join the facet of their
/// neighbour when all their vertices are within flat_tol of its plane (a
/// CAD face split into many triangles, or a base flat to a hundredth of a mm).
/// `triangle_facet`, when given, receives the facet index of each hull triangle.
std::vector<HullFacet> hull_facets(const std::vector<Vec3d>& points, const ConvexHull& hull, double flat_tol,
                                   std::vector<uint32_t>* triangle_facet = nullptr);

}  // namespace curvy
