#pragma once
// Path helpers shared by the object's infill (print/) and the support patterns
// (toolpath/): rectilinear lines on a global grid (aligned layer to layer,
// anchored at the bed origin) clipped to a region, and their chaining into
// zigzags where the connector is short and follows the region's boundary.
#include <cstddef>
#include <vector>

#include "curvy/geometry/polygon.hpp"

namespace curvy {

/// One clipped infill line: from a to b along the line direction; k is the grid line index.
struct InfillLine {
  geo::Point a, b;
  long long k = 0;
  /// Where each end meets the boundary: ring (contours and holes of the region
  /// in order) and edge (from vertex e to e+1), so connectors can follow it.
  size_t a_ring = 0, a_edge = 0, b_ring = 0, b_edge = 0;
};

/// Lines at angle_deg (from +x, counter-clockwise) at pitch spacing_mm through
/// the bed origin grid, clipped to region.
std::vector<InfillLine> rectilinear_lines(const geo::ExPolygons& region, double angle_deg,
                                          double spacing_mm);

/// The boundary path from p (on edge e1) to q (on edge e2) of `ring`, the shorter
/// way round, if it is at most max_len; the intermediate vertices go to `via`.
bool boundary_path(const geo::Path& ring, const geo::Point& p, size_t e1, const geo::Point& q, size_t e2,
                   double max_len, geo::Path& via);

/// How infill lines are chained.
struct ChainParams {
  double line_spacing_mm = 2.0;      ///< the pitch of the lines
  double max_connect_factor = 2.0;   ///< connect neighbours at most this many pitches apart (along the boundary)
};

/// Orders lines by nearest neighbour from `pos` (updated to the end of the last
/// path), joining lines on neighbouring grid lines into zigzags where the
/// boundary of `region` (the region the lines were made from) between their
/// ends is short; the connector follows that boundary, so it stays inside.
/// Returns open polylines.
std::vector<geo::Path> chain_lines(const std::vector<InfillLine>& lines, const geo::ExPolygons& region,
                                   const ChainParams& p, geo::Point& pos);

}  // namespace curvy
