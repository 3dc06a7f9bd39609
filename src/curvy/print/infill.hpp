#pragma once
// Bridge infill direction search (the rectilinear lines themselves are in
// path/path_helpers.hpp).
#include "curvy/geometry/polygon.hpp"

namespace curvy {

/// The bridge direction (deg) that best anchors lines in `bridge`: angles every
/// 15 deg; the largest fraction of line length with both ends within
/// anchor_tolerance_mm of `anchors` (the layer below) wins, ties (within 1%)
/// go to the shortest longest line.
double best_bridge_angle(const geo::ExPolygons& bridge, const geo::ExPolygons& anchors,
                         double spacing_mm, double anchor_tolerance_mm);

}  // namespace curvy
