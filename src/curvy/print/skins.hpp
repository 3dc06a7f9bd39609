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
  bool top_enabled = true;                      ///< top_layers > 0
  bool bottom_enabled = true;                   ///< bottom_layers > 0
};

/// Sizes that decide what is too small to print as its own type.
struct SkinParams {
  double solid_width_mm = 0.45;     ///< solid regions thinner than this join the surrounding type
  double top_width_mm = 0.40;
  double min_bridge_area_mm2 = 0.5;
  double solid_infill_below_area_mm2 = 70;
};

/// The infill region of an island split by type (disjoint).
struct IslandSurfaces {
  geo::ExPolygons sparse, solid, top, bridge;
};

/// Splits `infill` by type. Priority: bridge > exposed top > solid > sparse.
IslandSurfaces classify_surfaces(const geo::ExPolygons& infill, const SkinInputs& in,
                                 const SkinParams& p);

}  // namespace curvy
