#pragma once
// The extrusion paths of a parsed G-code, grouped by layer, in the plane: the
// common input of the support analysis and the layer preview.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/gcode/estimate.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/path/toolpaths.hpp"

namespace curvy {

/// What an extrusion is for the analysis: the object, its support, or neither (skirt, purge line).
enum class PathRole { Object, Support, Other };

/// Support material and its interface are Support; skirt, brim, wipe tower and custom
/// (start/end purge) moves are Other; every other feature type is Object.
PathRole classify_feature(const std::string& type);

/// Which part of the object a feature type prints, for the by-length span figures.
enum class ObjectPart { Perimeter, Infill, Other };

/// Perimeter: external, internal and overhang perimeters (CuraEngine's walls, after
/// normalise_feature_type); Infill: every infill type (internal, solid, top solid,
/// bridge; Cura's skin and fill); Other: the rest (gap fill, ironing, support, skirt).
ObjectPart classify_object_part(const std::string& type);

/// One extruding move projected to XY, with the width it was printed at.
struct PathSegment {
  Vec2d a, b;
  double width_mm = 0;
  uint32_t path = 0;  ///< index into LayerPaths::paths
};

/// A run of extruding moves of one feature type without travel in between.
struct LayerPath {
  std::string type;  ///< PrusaSlicer's feature name
  PathRole role = PathRole::Object;
  uint32_t first_segment = 0, segment_count = 0;  ///< range in LayerPaths::segments
  bool closed = false;                            ///< ends where it starts (a loop)
  double length_mm = 0;
  double filament_mm = 0;  ///< E pushed by the run's moves (XY-moving extrusions only)
  /// The moves between the previous extrusion and this path (travel, retraction, z-hop):
  /// their XY length, whether they moved at all (a travel into this path), and their time.
  double travel_mm = 0;
  bool after_travel = false;
  double travel_time_s = 0;
  double time_s = 0;  ///< estimated time of the path's own moves (from the G-code's parsing only)
};

/// The paths of one layer, in print order.
struct LayerPaths {
  int layer = 0;
  double z_mm = 0;
  double height_mm = 0;  ///< layer thickness used for widths derived from E
  std::vector<PathSegment> segments;
  std::vector<LayerPath> paths;
  /// Estimated time of every move of the layer (its paths, the travels into them and the
  /// moves after its last path); 0 for layers made from toolpaths.
  double time_s = 0;
  bool has(PathRole r) const;
};

/// How widths are found when the G-code has no ;WIDTH: comments (CuraEngine).
struct LayerPathsOptions {
  /// Filament diameter for widths from E; 0 = the file's `; filament_diameter =` or 1.75 mm.
  double filament_diameter_mm = 0;
  /// Derived widths are clamped to [min, max] so a blob or a wipe gives no absurd width.
  double min_width_mm = 0.05, max_width_mm = 3.0;
  /// The limits the time estimate starts from; the file's own M201/M203/M204/M205
  /// (LayerPathsBuilder::command) replace them as they come.
  KinematicLimits limits;
};

/// Builds the LayerPaths of moves given in file order, one layer at a time, as a GcodeSink
/// receives them: the streaming form of extract_layer_paths (same widths, paths and loops).
class LayerPathsBuilder {
 public:
  /// `filament_diameter_mm`: for widths from E (filament_diameter_of).
  LayerPathsBuilder(const LayerPathsOptions& opt, double filament_diameter_mm);
  /// A move of the current layer (moves of layer < 0, before the first layer, are skipped).
  void move(const GcodeMove& m);
  /// A command of the file: machine limits change the time estimate from here on.
  void command(const GcodeCommand& c);
  /// The current layer is complete at print Z `z_mm`: returns it; the next layer starts empty.
  LayerPaths end_layer(double z_mm);

 private:
  struct PendingWidth {
    uint32_t segment;
    double e, len, move_height;
  };
  LayerPathsOptions opt_;
  double fil_area_;
  LayerPaths cur_;
  std::vector<PendingWidth> pending_;  ///< segments whose width comes from E and the layer height
  double prev_z_ = 0;
  bool open_ = false;  ///< the last path of the current layer can be extended
  Vec2d last_end_;
  // The time estimate of the current layer: its moves, and which path each one's time
  // belongs to (kTrailing: none yet; kTravelInto - p: the travel into path p).
  KinematicLimits lim_;
  std::vector<TimedMove> timed_;
  std::vector<int64_t> owner_;
  size_t pending_from_ = 0;      ///< first move since the last extrusion
  double pending_travel_mm_ = 0;
};

/// Groups the extruding moves of `g` by layer (every layer of g.layer_z gets an entry,
/// possibly empty). Width: the move's ;WIDTH: if given, else E·(filament area)/(length·height)
/// (a rectangular cross-section, as CuraEngine computes flow); height: ;HEIGHT:, else the
/// difference of consecutive layer Z.
std::vector<LayerPaths> extract_layer_paths(const ParsedGcode& g, const LayerPathsOptions& opt = {});

/// One layer's extrusions straight from the toolpaths the G-code is written
/// from, without writing G-code and reading it back (the Studio's preview):
/// the paths of `groups` appended to `layer` in order, each path one LayerPath
/// of its role's feature type (role_name), a closed path with its closing
/// segment, width from the path, filament from filament_per_mm (the writer's
/// flow, extrusion multiplier 1) with the path's height.
void append_layer_paths(LayerPaths& layer, const std::vector<PathGroup>& groups, double filament_diameter_mm = 1.75);

/// `given` if > 0, else the file's `; filament_diameter =` (PrusaSlicer, ours), else 1.75 mm.
double filament_diameter_of(const ParsedGcode& g, double given = 0);

/// filament_diameter_of from the `; filament_diameter =` value (empty: none) instead of a ParsedGcode.
double filament_diameter_from(const std::string& file_value, double given = 0);

/// Which slicer wrote the file, from its header: "Curvy", "PrusaSlicer", "CuraEngine" or "unknown".
std::string detect_slicer(const ParsedGcode& g);

/// detect_slicer fed line by line (streaming): the header comments, then the `; key =` keys.
class SlicerDetector {
 public:
  void header_comment(std::string_view line);
  void key(std::string_view key);
  std::string name() const;

 private:
  std::string found_;
  bool prusa_key_ = false;
};

}  // namespace curvy
