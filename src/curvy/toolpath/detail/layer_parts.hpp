#pragma once
// Small per-layer pieces of the curvy pattern (curvy_zigzag.cpp): the seeds on the
// boundary of E^i, each island's part of the line domain, and the gaps the placed lines
// leave under the object.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/polygon.hpp"
#include "curvy/geometry/raster_grid.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"

namespace curvy::detail {

// Points along the rings of E at `pitch` (the paper's first seed is "an
// arbitrary point on the boundary of E^i"; we offer the whole boundary, in order).
std::vector<Vec2d> boundary_seeds(const geo::ExPolygons& E, double pitch);

// Each island's part of `inner` (S shrunk by w/2): shrinking the islands one by one
// gives the same polygons, as shrunk islands never meet.
std::vector<geo::ExPolygons> split_by_island(const geo::ExPolygons& S, const geo::ExPolygons& inner);

// An axis-aligned window (mm) around the cells that matter: what meets it is stamped.
struct Window {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  bool empty() const { return x0 > x1; }
  /// Grows the window to hold q and everything within r of it.
  void add(Vec2d q, double r) {
    x0 = std::min(x0, q.x - r); y0 = std::min(y0, q.y - r);
    x1 = std::max(x1, q.x + r); y1 = std::max(y1, q.y + r);
  }
  /// Whether the box of segment a–b meets the window.
  bool meets(Vec2d a, Vec2d b) const {
    return std::max(a.x, b.x) >= x0 && std::min(a.x, b.x) <= x1 && std::max(a.y, b.y) >= y0 && std::min(a.y, b.y) <= y1;
  }
};

// A gap is wider than d_max when a cell's centre lies farther than d_max/2 plus this many
// cells from every path (lines exactly d_max apart are not: measured on the centres, to a
// tenth of a cell). The gap teeth close gaps to the same bound.
inline constexpr double kGapSlackCells = 0.1;

// Gaps under the object: twice the largest distance from a cell of `cells` (E^i_free) to
// the layer's paths as printed (join_layer measures after the joining and the grazing
// cut), capped at d_max + 2 cells; and the area farther than that bound from them.
void measure_gaps(const geo::RasterGrid& grid, const std::vector<uint8_t>& cells,
                  const std::vector<std::vector<Vec2d>>& lines,
                  double d_max, double cell_mm, CurvyLayerReport& rep);

}  // namespace curvy::detail
