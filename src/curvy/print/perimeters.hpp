#pragma once
// Perimeter loops of one island (PrusaSlicer's PerimeterGenerator, classic
// mode): the external loop's centreline half a bead inside the slice, the next
// ones a flow spacing further each, and the region left for infill.
#include <vector>

#include "curvy/geometry/polygon.hpp"

namespace curvy {

/// Bead sizes of one layer's perimeters.
struct PerimeterParams {
  int loops = 2;                      ///< number of perimeters wanted
  double external_width_mm = 0.45;
  double width_mm = 0.45;             ///< inner perimeters
  double solid_infill_width_mm = 0.45;  ///< sets the opening of the infill region
  double height_mm = 0.2;
  double infill_overlap = 0.25;       ///< fraction of (s/2 + s_solid/2) infill overlaps the innermost loop
};

/// The perimeters of one island and what is left inside them.
struct IslandPerimeters {
  /// loops[d] is the region whose rings (contours and holes) are the centrelines
  /// of depth d (0 = external). Depths whose region vanished are absent.
  std::vector<geo::ExPolygons> loops;
  geo::ExPolygons infill_area;   ///< inside the innermost loop, grown by the overlap
  geo::ExPolygons travel_area;   ///< the island shrunk by half the external width
};

/// Perimeters of one island (one ExPolygon of a slice).
IslandPerimeters make_island_perimeters(const geo::ExPolygon& island, const PerimeterParams& p);

}  // namespace curvy
