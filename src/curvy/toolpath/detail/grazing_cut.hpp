#pragma once
// The grazing cut of the curvy pattern (curvy_zigzag.cpp): pieces of support lines
// that run along a perimeter of the object above instead of crossing it.
#include <cstddef>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/polyline_segments.hpp"

namespace curvy::detail {

// Cuts out of `lines` the pieces that touch a perimeter of the object layers this
// layer carries (`perims`: layers i+1 .. t_layer(i); contact: centrelines closer than
// r) at less than min_angle_deg. Sec. 3.4 wants the supports "perpendicular to both
// T^{i+1} perimeter and the infill"; a line of C^i, carried down from layers whose
// outline ran elsewhere, can end on the outline running along it, a line of E^i can
// meet a jag or a tip of a perimeter side on, and a connector can follow a perimeter:
// each prints a long parallel contact under the perimeter (a scar, and a bond hard to
// break) instead of a crossing. A cut piece lies under the object's perimeter, and
// mostly nothing of the layer above rests on it; where the lines of the layer above do
// (`above`, its lines and thin parts' centrelines: within above_r of them, e.g. next to
// an overhang, where the xy rule lets that support come within xy_gap_overhang of the
// object), it stays, so the carried lines stack. (The layer above's connectors are not
// in `above`: they are joined afresh on every layer and not carried, Sec. 3.4.3.)
//
// A contact is judged as the analyzer judges a crossing (geo::group_crossings, one rule
// for both): per perimeter (one object path), the touching pieces of one line that
// overlap form one contact, and its angle is that of the touch reaching farthest along
// the perimeter (as it touches the simplified line the G-code prints). Per carried layer, not over all of them at once: a steep crossing of one
// layer's outline must not hide a graze of the next one's. Along the perimeter, not along
// the line: a line ending on a small jag of a perimeter would take the angle of the steep
// segment its end cap overlaps. Returns the number of pieces cut; kept
// pieces shorter than min_piece_mm are dropped.
struct GrazingCutOptions {
  double contact_radius_mm = 0.445;  ///< r: centrelines closer than this touch
  double min_angle_deg = geo::kSteepCrossingDeg;  ///< contacts at a smaller angle are cut out
  double min_piece_mm = 0.4;         ///< kept pieces shorter than this are dropped
  double above_radius_mm = 0.4;      ///< above_r: within this of the layer above's lines nothing is cut
  bool operator==(const GrazingCutOptions&) const = default;
};
size_t cut_grazing(const geo::PolylineSegments& perims, const std::vector<std::vector<Vec2d>>* above,
                   const GrazingCutOptions& opt, std::vector<std::vector<Vec2d>>& lines);

/// Whether the segment a–b passes within contact_mm of one of `perims` that it crosses at
/// less than geo::kSteepCrossingDeg (a piece the pattern adds on its own, a tooth or a
/// rounded corner, must not run along a perimeter there). A point (a = b) grazes nothing.
bool grazes_perimeter(const geo::PolylineSegments& perims, Vec2d a, Vec2d b, double contact_mm);

}  // namespace curvy::detail
