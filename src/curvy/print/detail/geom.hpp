#pragma once
// Small geometry helpers for toolpath generation that the shared polygon
// toolkit does not have: flow spacing, nearest points, tolerant containment,
// convex hull. Private to print/.
#include <cmath>
#include <cstddef>

#include "curvy/geometry/polygon.hpp"

namespace curvy::print_detail {

/// PrusaSlicer's flow spacing of a rectangle-with-round-ends bead: the pitch at
/// which neighbouring beads of width w and height h touch without gaps.
inline double flow_spacing_mm(double width_mm, double height_mm) {
  return width_mm - height_mm * (1.0 - M_PI / 4.0);
}

/// Squared distance from p to the segment ab.
double seg_dist2(const geo::Point& p, const geo::Point& a, const geo::Point& b);

/// Whether p is inside `region` or within tol_units of its boundary.
bool inside_or_near(const geo::ExPolygons& region, const geo::Point& p, double tol_units);

/// Index of the vertex of `ring` nearest to p (0 for an empty ring).
size_t nearest_vertex(const geo::Path& ring, const geo::Point& p);

/// The ring started at vertex `start` (same cyclic order).
geo::Path rotated(const geo::Path& ring, size_t start);

/// Convex hull (counter-clockwise) of all contour points of `es`.
geo::Path convex_hull(const geo::ExPolygons& es);

}  // namespace curvy::print_detail
