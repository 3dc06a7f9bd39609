#pragma once
// LayerToolpaths -> G-code text on a stream. Marlin flavour (works for Klipper),
// relative (M83) or absolute (M82) extrusion, with the comments PrusaSlicer's
// and Cura's viewers read (;LAYER_CHANGE ;Z: ;HEIGHT: ;WIDTH: ;TYPE: ;LAYER:n).
// Extrusion per mm follows the bead cross-section ((w - h) h + pi (h/2)^2)
// divided by the filament cross-section. M73 P (percent done) R (minutes left)
// at the start, at every layer change and at the end, from the time estimate, so
// the printer's display shows the time left (as PrusaSlicer writes them).
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "curvy/path/toolpaths.hpp"

namespace curvy {

struct GcodeOptions {
  double filament_diameter_mm = 1.75;
  double filament_density_g_cm3 = 1.24;  ///< PLA
  double extrusion_multiplier = 1.0;
  bool relative_e = true;                ///< M83 (default) or M82
  int nozzle_temp_c = 210;
  int first_layer_nozzle_temp_c = 215;
  int bed_temp_c = 60;
  int first_layer_bed_temp_c = 60;
  int fan_percent = 100;
  int disable_fan_first_layers = 1;
  double travel_speed_mm_s = 150;
  double first_layer_travel_speed_mm_s = 100;
  double retract_length_mm = 0.8;
  double retract_speed_mm_s = 35;
  double retract_min_travel_mm = 2.0;    ///< shorter travels are not retracted
  double z_hop_mm = 0.0;
  bool avoid_crossing_perimeters = true; ///< travel inside the island without retracting
  double max_accel_mm_s2 = 1000;         ///< for the time estimate (Marlin M201/M204)
  double max_jerk_mm_s = 8;              ///< classic jerk: speed change allowed without slowing
  /// Write the machine limits the estimate assumes (M201 / M204 / M205, as PrusaSlicer
  /// does) before the start template, so that the printer runs as estimated and another
  /// slicer's viewer estimates the file with the same limits.
  bool emit_limits = true;
  double max_feedrate_mm_s = 200;        ///< cap on X/Y speed in the estimate (not written: see limits_block)
  double z_speed_mm_s = 10;
  double bed_x_mm = 220, bed_y_mm = 220;
  std::string start_template;  ///< placeholders: {bed_temp} {nozzle_temp} {first_layer_bed_temp} ...
  std::string end_template;
  std::string printer_name = "Generic Marlin 220x220";
  bool operator==(const GcodeOptions&) const = default;
};

/// Totals measured while writing (and, from the reader, when reading back);
/// each field is defined once, in stats.hpp (stats_from_moves).
struct GcodeStats {
  size_t layers = 0;
  double filament_mm = 0;
  double filament_cm3 = 0;
  double filament_g = 0;
  double print_time_s = 0;
  std::map<std::string, double> extrusion_mm_by_type;  ///< XY path length per ;TYPE:
  std::map<std::string, double> filament_mm_by_type;
  /// Estimated seconds per ;TYPE:, each extrusion with the travel and retraction before it
  /// (the time after the last extrusion is in print_time_s only).
  std::map<std::string, double> time_s_by_type;
  size_t retractions = 0;
  double travel_mm = 0;
  /// Where each feature type extrudes (its moves' end points), to check them against the bed.
  std::map<std::string, BBox3d> extent_by_type;
};

/// Writes complete G-code (header, start, layers, end) to `out`; returns the stats.
/// `settings_dump` lines are appended as `; key = value` comments at the end.
GcodeStats write_gcode(std::ostream& out, const std::vector<LayerToolpaths>& layers,
                       const GcodeOptions& opt,
                       const std::vector<std::pair<std::string, std::string>>& settings_dump = {});

/// One layer as written: `layer`'s groups, with the `inserted` groups (if any) placed
/// after its leading skirt groups, as insert_support_groups would merge them, without
/// copying either (the pipeline session keeps the object's and the support's apart).
struct LayerView {
  const LayerToolpaths* layer = nullptr;
  const std::vector<PathGroup>* inserted = nullptr;
};
/// The layers one at a time, by index (the pointers stay valid while the writer runs).
using LayerSource = std::function<LayerView(size_t index)>;
/// The same for `layer_count` layers from `layer` (each is asked for twice). The text is
/// held once (the header, written first, needs the totals of every move) and goes to
/// `out` in pieces, never copied whole; the moves are kept one layer at a time.
GcodeStats write_gcode(std::ostream& out, size_t layer_count, const LayerSource& layer, const GcodeOptions& opt,
                       const std::vector<std::pair<std::string, std::string>>& settings_dump = {});
/// The same into `text` (replaced), without a stream's copy.
GcodeStats write_gcode(std::string& text, size_t layer_count, const LayerSource& layer, const GcodeOptions& opt,
                       const std::vector<std::pair<std::string, std::string>>& settings_dump = {});

/// Filament mm per XY mm for a bead of width w and height h (both mm).
double filament_per_mm(double width_mm, double height_mm, double filament_diameter_mm);

}  // namespace curvy
