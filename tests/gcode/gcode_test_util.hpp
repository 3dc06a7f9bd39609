#pragma once
// Small toolpaths built by hand for the writer tests, and helpers to read the
// written text back.
#include <sstream>
#include <string>
#include <vector>

#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/path/toolpaths.hpp"

namespace curvy::test {

/// Axis-aligned square ring [x0, x0+size] x [y0, y0+size] (mm), counter-clockwise.
inline geo::Path square_mm(double x0, double y0, double size) {
  return {geo::to_point({x0, y0}), geo::to_point({x0 + size, y0}), geo::to_point({x0 + size, y0 + size}),
          geo::to_point({x0, y0 + size})};
}

inline ExtrusionPath loop_path(const geo::Path& ring, ExtrusionRole role, double w = 0.45, double h = 0.2,
                               double speed = 40) {
  ExtrusionPath p;
  p.role = role;
  p.points = ring;
  p.closed = true;
  p.width_mm = w;
  p.height_mm = h;
  p.speed_mm_s = speed;
  return p;
}

inline ExtrusionPath line_path(Vec2d a, Vec2d b, ExtrusionRole role, double w = 0.45, double h = 0.2) {
  ExtrusionPath p;
  p.role = role;
  p.points = {geo::to_point(a), geo::to_point(b)};
  p.width_mm = w;
  p.height_mm = h;
  p.speed_mm_s = 60;
  return p;
}

/// `count` layers of 0.2 mm, each with a 20x20 mm square loop at (100,100) and
/// an infill line inside it (one group), plus a second group far away when `two_groups`.
inline std::vector<LayerToolpaths> sample_layers(size_t count, bool two_groups) {
  std::vector<LayerToolpaths> layers;
  for (size_t i = 0; i < count; ++i) {
    LayerToolpaths l;
    l.index = i;
    l.height_mm = 0.2;
    l.print_z = 0.2 * static_cast<double>(i + 1);
    PathGroup g;
    g.paths.push_back(loop_path(square_mm(100, 100, 20), ExtrusionRole::ExternalPerimeter));
    g.paths.push_back(line_path({102, 110}, {118, 110}, ExtrusionRole::InternalInfill));
    g.travel_area = {geo::ExPolygon{square_mm(100, 100, 20), {}}};
    l.groups.push_back(g);
    if (two_groups) {
      PathGroup far;
      far.paths.push_back(loop_path(square_mm(160, 100, 10), ExtrusionRole::Perimeter, 0.42, 0.2, 30));
      far.travel_area = {geo::ExPolygon{square_mm(160, 100, 10), {}}};
      l.groups.push_back(far);
    }
    layers.push_back(l);
  }
  return layers;
}

struct Written {
  std::string text;
  GcodeStats stats;
  ParsedGcode parsed;
};

inline Written write_and_parse(const std::vector<LayerToolpaths>& layers, const GcodeOptions& opt,
                               const std::vector<std::pair<std::string, std::string>>& dump = {}) {
  std::ostringstream out;
  Written w;
  w.stats = write_gcode(out, layers, opt, dump);
  w.text = out.str();
  w.parsed = parse_gcode_text(w.text, "written.gcode");
  return w;
}

/// Number of lines that are exactly `line` or start with it.
inline size_t count_lines_starting(const std::string& text, const std::string& prefix) {
  size_t n = 0;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(prefix, 0) == 0) ++n;
  return n;
}

}  // namespace curvy::test
