#pragma once
// What gets printed on a layer: extrusion paths with a role, width and speed,
// in print order. Produced by print/ (the object) and toolpath/ (supports); consumed
// by gcode/. Paths are in integer coordinates (geo::Point, micrometres).
#include <cstddef>
#include <string_view>
#include <vector>

#include "curvy/geometry/polygon.hpp"

namespace curvy {

/// Feature types; names follow PrusaSlicer's `;TYPE:` comments (see role_name).
enum class ExtrusionRole {
  ExternalPerimeter,
  Perimeter,
  InternalInfill,
  SolidInfill,
  TopSolidInfill,
  BridgeInfill,
  Skirt,
  SupportMaterial,
  SupportMaterialInterface,
};

/// PrusaSlicer's role name, e.g. "External perimeter", "Skirt/Brim".
std::string_view role_name(ExtrusionRole role);

/// One continuous extrusion. A closed path (a loop) ends where it starts:
/// the writer extrudes back to points.front().
struct ExtrusionPath {
  ExtrusionRole role = ExtrusionRole::Perimeter;
  geo::Path points;
  bool closed = false;
  double width_mm = 0.45;
  double height_mm = 0.2;
  double speed_mm_s = 45;
  double length_mm() const { return geo::length_mm(points, closed); }
};

/// A group of paths printed together (one island of one layer); travel inside
/// `travel_area` between paths of the group needs no retraction.
struct PathGroup {
  std::vector<ExtrusionPath> paths;
  geo::ExPolygons travel_area;
};

/// Everything printed on one layer.
struct LayerToolpaths {
  size_t index = 0;
  double print_z = 0;   ///< mm
  double height_mm = 0.2;
  std::vector<PathGroup> groups;
};

}  // namespace curvy
