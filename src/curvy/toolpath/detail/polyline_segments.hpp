#pragma once
// The segments of a set of polylines with a uniform grid over them: the carried
// perimeters of a support layer, as the grazing cut (grazing_cut.hpp) and the
// connectors' keep-clear test (connect_streamlines.hpp) both ask them, built once.
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/segment_grid.hpp"

namespace curvy::detail {

struct PolylineSegments {
  struct Segment {
    Vec2d a, b;
    uint32_t polyline;  ///< index into `polylines`
  };
  std::vector<std::vector<Vec2d>> polylines;  ///< as given (loops repeat their first point)
  std::vector<Segment> segments;              ///< their segments longer than 1e-9 mm
  geo::SegmentGrid grid;                      ///< over `segments`, 1 mm cells

  explicit PolylineSegments(std::vector<std::vector<Vec2d>> lines = {});
  bool empty() const { return segments.empty(); }
};

}  // namespace curvy::detail
