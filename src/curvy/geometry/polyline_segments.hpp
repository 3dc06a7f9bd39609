#pragma once
// The segments of a set of polylines with a uniform grid over them, built once and
// queried by many (the curvy pattern's carried perimeters: its grazing cut and its
// connectors' keep-clear test both ask them).
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/segment_grid.hpp"

namespace curvy::geo {

struct PolylineSegments {
  struct Segment {
    Vec2d a, b;
    uint32_t polyline;  ///< index into `polylines`
  };
  std::vector<std::vector<Vec2d>> polylines;  ///< as given (loops repeat their first point)
  std::vector<Segment> segments;              ///< their segments longer than 1e-9 mm
  SegmentGrid grid;                      ///< over `segments`, 1 mm cells

  explicit PolylineSegments(std::vector<std::vector<Vec2d>> lines = {});
  bool empty() const { return segments.empty(); }
};

}  // namespace curvy::geo
