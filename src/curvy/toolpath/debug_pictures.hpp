#pragma once
// Debug pictures of the curvy pattern on one layer (the paper's Fig. 5, 8, 9):
// four panels side by side: (a) the regions S, T^{i+1}, C, E, O; (b) D as a
// colour map (white 0 -> red 1) with B as short line glyphs; (c) the
// streamlines in creation order (blue first -> yellow last, gap-filling lines
// green, carried lines grey) and (d) the toolpaths with the connectors in red.
#include <filesystem>
#include <string>

#include "curvy/toolpath/curvy_zigzag.hpp"

namespace curvy {

/// The picture as SVG (units mm).
std::string curvy_debug_svg(const CurvyLayerDebug& d);
/// The same picture as PNG (px_per_mm pixels per millimetre); throws Error(Io).
void write_curvy_debug_png(const CurvyLayerDebug& d, const std::filesystem::path& path, double px_per_mm = 12);

}  // namespace curvy
