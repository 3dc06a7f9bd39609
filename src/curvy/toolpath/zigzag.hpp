#pragma once
// The baseline support pattern the paper compares against (the zigzag of
// Simplify3D and Cura): parallel lines at pitch d_max in one fixed direction,
// on a grid anchored at the bed origin so they are identical from layer to
// layer and stack, joined into zigzags by segments along the region boundary
// (Cura's "zigzag": consecutive lines connected along the outline).
// Interface layers: denser lines (pitch width / interface_density) across them.
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/path/toolpaths.hpp"
#include "curvy/support/support_regions.hpp"

namespace curvy {

/// How the zigzag is laid out and printed (support.* settings).
struct ZigzagOptions {
  double d_max_mm = 2.0;            ///< centre-to-centre pitch of the base lines
  double angle_deg = 0;             ///< line direction, from +x counter-clockwise
  double width_mm = 0.4;            ///< line width
  double interface_density = 0.7;   ///< 0..1: interface pitch = width / density
  double speed_mm_s = 50;
  double interface_speed_mm_s = 50;
  double first_layer_speed_mm_s = 20;  ///< cap on layer 0 (as for the object)
  /// Neighbouring lines are joined when the boundary between their ends is at
  /// most this many pitches long (longer connectors would leave the support's shape).
  double max_connect_pitches = 4.0;
  bool operator==(const ZigzagOptions&) const = default;
};

/// The zigzag of one support layer: one PathGroup per island of S^i (travel
/// area = that island), base lines (SupportMaterial) then interface lines
/// (SupportMaterialInterface). Lines keep width/2 inside S^i so the bead does too.
/// Parts of S^i too thin for that (outside its opening by width/2, e.g. the
/// sliver under an overhang's rim) get one line along their middle instead,
/// printed as closed loops of half width around the part shrunk almost to a
/// line; such a bead may reach up to width/2 beyond S^i (into the xy_gap).
std::vector<PathGroup> zigzag_support_layer(const SupportLayer& layer, const ZigzagOptions& opt);

/// The styles of a support layer's paths: base (SupportMaterial) and interface
/// (SupportMaterialInterface), speeds capped on layer 0. Shared with the curvy pattern.
std::pair<ExtrusionPath, ExtrusionPath> support_styles(const SupportLayer& layer, const ZigzagOptions& opt);

/// Lines of `region` at `angle_deg` and `pitch_mm` on the bed-origin grid,
/// zigzagged along its boundary (connectors up to connect_pitches pitches long).
void append_zigzag_lines(const geo::ExPolygons& region, double angle_deg, double pitch_mm, double connect_pitches,
                         const ExtrusionPath& style, geo::Point& pos, std::vector<ExtrusionPath>& out);

/// Dense interface lines over `dense` (at 90° to the base lines, pitch width / density).
void append_interface_lines(const geo::ExPolygons& dense, const ZigzagOptions& opt, const ExtrusionPath& top,
                            geo::Point& pos, std::vector<ExtrusionPath>& out);

/// One-line paths for the parts of `island` too thin for a line (outside the
/// opening `inner` = island shrunk by w/2), see zigzag_support_layer.
void append_thin_support(const geo::ExPolygon& island, const geo::ExPolygons& inner, const SupportLayer& layer,
                         double w, const ExtrusionPath& base, const ExtrusionPath& top, std::vector<ExtrusionPath>& out);

/// Puts support groups into a layer after its skirt (which opens the layer), before the object.
void insert_support_groups(LayerToolpaths& layer, std::vector<PathGroup> groups);

/// The zigzag of every support layer (per layer index; empty where there is no
/// support), parallel over layers.
std::vector<std::vector<PathGroup>> zigzag_support(const SupportResult& support, const ZigzagOptions& opt,
                                                   const Progress& progress = {});

/// Adds the zigzag of every support layer to the layer of the same index,
/// before the object's paths (after a skirt, which opens the layer). `layers`
/// and `support.layers` are the same schedule. Parallel over layers.
void add_zigzag_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                        const ZigzagOptions& opt, const Progress& progress = {});

}  // namespace curvy
