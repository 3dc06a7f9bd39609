#pragma once
// The object's own toolpaths from its slices: perimeters, top/bottom solid
// skins found by comparing neighbouring layers, sparse rectilinear infill,
// solid infill, bridge infill over air, and an optional skirt.
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/path/toolpaths.hpp"
#include "curvy/slicing/slicer.hpp"

namespace curvy {

struct PrintOptions {
  int perimeters = 2;
  double external_perimeter_width_mm = 0.45;
  double perimeter_width_mm = 0.45;
  double infill_width_mm = 0.45;
  double solid_infill_width_mm = 0.45;
  double top_infill_width_mm = 0.40;
  double first_layer_width_mm = 0.45;
  int top_layers = 3;
  int bottom_layers = 3;
  double infill_density = 0.2;          ///< 0..1, sparse infill
  double infill_angle_deg = 90;         ///< the paper's f = [0, 1]; alternates by 90 deg per layer
  double solid_infill_angle_deg = 45;   ///< solid skins; alternates by 90 deg per layer
  double infill_overlap = 0.25;         ///< fraction of the perimeter width infill overlaps it
  double solid_infill_below_area_mm2 = 70;  ///< sparse regions smaller than this print solid (PrusaSlicer)
  /// Exposed top and bottom skins grow this far (mm) into their layer's
  /// sparse area before the solid shells are propagated top_layers /
  /// bottom_layers deep, so skins are anchored on the infill (PrusaSlicer's
  /// EXTERNAL_INFILL_MARGIN, 3 mm). 0: skins only where the surface is exposed.
  double external_infill_margin_mm = 3;
  /// Solid shells narrower than twice this many solid widths grow by that
  /// much into the sparse area (PrusaSlicer's discover_horizontal_shells: 3). 0: off.
  double narrow_solid_growth_widths = 3;
  double min_bridge_area_mm2 = 0.5;     ///< smaller unsupported areas are printed as solid infill
  int skirt_loops = 0;
  double skirt_distance_mm = 6;
  int skirt_height_layers = 1;
  // speeds, mm/s
  double external_perimeter_speed = 30;
  double perimeter_speed = 45;
  double infill_speed = 60;
  double solid_infill_speed = 50;
  double top_solid_infill_speed = 30;
  double bridge_speed = 30;
  double first_layer_speed = 20;
  double skirt_speed = 20;  ///< the first layer's speed (print.first_layer_speed): the skirt is printed on it
  bool operator==(const PrintOptions&) const = default;
};

/// Generates every layer's toolpaths for the object. Parallel over layers.
std::vector<LayerToolpaths> generate_object_toolpaths(const std::vector<SliceLayer>& layers,
                                                      const PrintOptions& opt,
                                                      const Progress& progress = {});

}  // namespace curvy
