#pragma once
// One support block spliced into another slicer's layer: travel in with retraction,
// the support's paths, travel back to where their G-code left the machine, and that
// machine state restored (Z, retraction, feed, the E register, the feature comment).
#include <string>
#include <vector>

#include "curvy/gcode/estimate.hpp"
#include "curvy/inject/their_gcode.hpp"
#include "curvy/path/toolpaths.hpp"

namespace curvy {

/// How the block is printed: their settings where their file gave them, else ours.
struct BlockOptions {
  double filament_diameter_mm = 1.75;
  double extrusion_multiplier = 1.0;
  double travel_speed_mm_s = 150;
  double first_layer_travel_speed_mm_s = 100;
  double retract_length_mm = 0.8;
  double retract_speed_mm_s = 35;
  double retract_min_travel_mm = 2.0;  ///< shorter travels inside the support island are not retracted
  double z_hop_mm = 0;
  double z_speed_mm_s = 10;
  bool firmware_retraction = false;    ///< G10 / G11 instead of E moves
  std::string feature_comment = ";TYPE:Support material";  ///< their slicer's name for support
  bool width_comments = true;          ///< ;WIDTH: / ;HEIGHT: (PrusaSlicer's viewer reads them)
};

/// What a block added.
struct BlockResult {
  double filament_mm = 0;
  double time_s = 0;
  size_t paths = 0;
};

/// Appends the block for `groups` on `layer` (printed at layer.print_z) to `out`, starting
/// and ending in layer.state. The moves are timed with `limits`.
BlockResult write_support_block(std::string& out, const TheirLayer& layer, bool first_layer,
                                const std::vector<PathGroup>& groups, const BlockOptions& opt,
                                const KinematicLimits& limits);

}  // namespace curvy
