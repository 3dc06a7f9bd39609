#pragma once
// Top/bottom skins: which part of an island's infill region is sparse, solid,
// an exposed top, or a bridge over air, from the slices of neighbouring layers.
#include "curvy/geometry/polygon.hpp"

namespace curvy {

/// The neighbourhood of one layer, as coverages (intersections of slices).
struct SkinInputs {
  const geo::ExPolygons* above = nullptr;       ///< slice of layer i+1 (null: none, i is the top layer)
  const geo::ExPolygons* below = nullptr;       ///< slice of layer i-1 (null: i is the first layer)
  const geo::ExPolygons* top_cover = nullptr;   ///< slices i+1..i+top_layers intersected (null: none)
  const geo::ExPolygons* bottom_cover = nullptr;  ///< slices i-bottom_layers..i-1 intersected (null: none)
  /// Exposed tops of layers i..i+top_layers-1 grown by the external infill
  /// margin into their own fill areas (null: no margin): solid here too.
  const geo::ExPolygons* top_margin = nullptr;
  /// This layer's own exposed top so grown (null: none): printed as top skin
  /// (PrusaSlicer keeps the grown top surface's type on its own layer).
  const geo::ExPolygons* own_top_margin = nullptr;
  /// Exposed bottoms (over air) of layers i-bottom_layers+1..i, grown likewise (null: none).
  const geo::ExPolygons* bottom_margin = nullptr;
  bool top_enabled = true;                      ///< top_layers > 0
  bool bottom_enabled = true;                   ///< bottom_layers > 0
};

/// Sizes that decide what is too small to print as its own type.
struct SkinParams {
  double solid_width_mm = 0.45;     ///< solid regions thinner than this join the surrounding type
  double top_width_mm = 0.40;
  double min_bridge_area_mm2 = 0.5;
  double solid_infill_below_area_mm2 = 70;
  /// Solid parts narrower than twice this (mm) grow by it into the sparse
  /// area, so thin shells under sloped surfaces stay printable (PrusaSlicer's
  /// discover_horizontal_shells uses 3 solid widths). 0: off.
  double narrow_solid_growth_mm = 0;
};

/// The infill region of an island split by type (disjoint).
struct IslandSurfaces {
  geo::ExPolygons sparse, solid, top, bridge;
};

/// Splits `infill` by type. Priority: bridge > exposed top > solid > sparse.
IslandSurfaces classify_surfaces(const geo::ExPolygons& infill, const SkinInputs& in,
                                 const SkinParams& p);

}  // namespace curvy
