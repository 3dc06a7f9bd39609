#pragma once
// Print order inside a layer: perimeter loops innermost first with the seam at
// the vertex nearest the previous position, and nearest-neighbour choices.
#include <vector>

#include "curvy/geometry/polygon.hpp"
#include "curvy/path/toolpaths.hpp"

namespace curvy {

/// Appends the rings of `regions` (contours and holes) as closed paths made
/// from `style` (role, width, speed), nearest ring first, each starting at
/// its vertex nearest `pos`; `pos` ends at the last loop's start.
void append_loops(const geo::ExPolygons& regions, const ExtrusionPath& style, geo::Point& pos,
                  std::vector<ExtrusionPath>& out);

/// Squared distance from pos to the nearest contour vertex of `e`.
double distance2_to_contour(const geo::ExPolygon& e, const geo::Point& pos);

}  // namespace curvy
