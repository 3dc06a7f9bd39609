#pragma once
// d_max as a hard limit under the object, closed on the joined paths: where a
// part of E^i_free is still farther than d_max/2 from every support path (and from the
// object's slice below), the nearest path grows a tooth into it, a narrow V out to the
// gap's centre and back, so the gap closes without a new path (no travel, no loose end;
// a boundary-following path with teeth). The paper has no such step: its
// spacing d_sep <= d_max is only what the streamlines aim at (Sec. 3.4.2).
#include <cstddef>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/polyline_segments.hpp"
#include "curvy/geometry/raster_grid.hpp"
#include "curvy/toolpath/bidirectional_field.hpp"

namespace curvy::curvy_phase {

struct GapTeethInput {
  const geo::RasterGrid* grid = nullptr;
  const std::vector<uint8_t>* dom = nullptr;     ///< where line centres may go (S^i shrunk by w/2)
  const std::vector<uint8_t>* cells = nullptr;   ///< E^i_free in the domain: what must be covered
  /// B^i: a tooth runs along it where it can (across the perimeters above, as the lines
  /// do: Sec. 3.4.1), not along a wall. Null: the nearest path point.
  const BidirectionalField* field = nullptr;
  /// The perimeters of the object layers the layer carries: a tooth that would run along
  /// one (crossing it at less than 30° within contact reach) is not grown.
  const geo::PolylineSegments* perimeters = nullptr;
  double contact_mm = 0.45;  ///< reach of a contact: (support width + object width) / 2
  /// Polylines that bound a gap but take no teeth (thin parts' paths, the object's slice
  /// below as rings).
  const std::vector<std::vector<Vec2d>>* fixed = nullptr;
  double d_max = 2.0;
  double w = 0.45;  ///< the support line width: the V's arms leave the path this far apart and more
};

/// Grows teeth on `paths` (polylines, mm) into the gaps wider than d_max under the
/// object; returns how many. A tooth's arms stay in the domain and are at most 1.5·d_max
/// long; of the path points in reach, those from which the tooth runs within
/// kToothAlongFieldDeg of B^i come first, nearest first, then the others up to
/// kToothMaxOffFieldDeg (a tooth farther off would cross the perimeters above at less
/// than 30°, where the steep crossings are judged). A gap no tooth can reach is left (and
/// counted by the widest gap).
inline constexpr double kToothAlongFieldDeg = 30.0, kToothMaxOffFieldDeg = 55.0;
/// `teeth` (optional) receives each tooth as the polyline base → tip → base.
size_t add_gap_teeth(const GapTeethInput& in, std::vector<std::vector<Vec2d>>& paths,
                     std::vector<std::vector<Vec2d>>* teeth = nullptr);

}  // namespace curvy::curvy_phase
