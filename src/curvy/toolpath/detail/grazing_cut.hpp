#pragma once
// The grazing cut of the curvy pattern (curvy_zigzag.cpp): pieces of support lines
// that run along a perimeter of the object above instead of crossing it.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/toolpath/detail/raster.hpp"

namespace curvy::detail {

// Cuts out of `lines` the pieces that touch a perimeter of the object layers this
// layer carries (`perims`: layers i+1 .. t_layer(i); contact: centrelines closer than
// r) at less than min_angle_deg, outside E^i (`in_e`, cells of `g`). Sec. 3.4 wants the supports
// "perpendicular to both T^{i+1} perimeter and the infill"; a line of C^i, carried
// down from layers whose outline ran elsewhere, can end on the outline running along
// it, and prints a long parallel contact under the perimeter (a scar, and a bond hard
// to break) instead of a crossing. The cut piece lies outside the object of the layers
// above, so no perimeter loses a crossing (the lines of E^i cross it); the rest of the
// line stays where it was, so what is carried still stacks. A contact is judged as the
// analyzer judges a crossing: by the perimeter segment touching longest. Returns the
// number of pieces cut; kept pieces shorter than min_piece_mm are dropped.
size_t cut_grazing(const Grid2& g, const std::vector<uint8_t>& in_e, const std::vector<std::vector<Vec2d>>& perims,
                   double r, double min_angle_deg, double min_piece_mm, std::vector<std::vector<Vec2d>>& lines);

}  // namespace curvy::detail
