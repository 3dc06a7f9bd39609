#pragma once
// Hand-made slices for the print tests (the slicer is not needed to test toolpaths).
#include <cmath>
#include <functional>
#include <vector>

#include "curvy/geometry/polygon.hpp"
#include "curvy/path/toolpaths.hpp"
#include "curvy/slicing/slicer.hpp"

namespace curvy::test {

/// Counter-clockwise rectangle [x0,x1] x [y0,y1] in mm.
inline geo::Path rect_path(double x0, double y0, double x1, double y1) {
  return {geo::to_point({x0, y0}), geo::to_point({x1, y0}), geo::to_point({x1, y1}),
          geo::to_point({x0, y1})};
}
inline geo::ExPolygon rect(double x0, double y0, double x1, double y1) {
  return geo::ExPolygon{rect_path(x0, y0, x1, y1), {}};
}
/// Rectangle with a rectangular hole (hole clockwise).
inline geo::ExPolygon rect_with_hole(double x0, double y0, double x1, double y1, double hx0,
                                     double hy0, double hx1, double hy1) {
  geo::Path h = rect_path(hx0, hy0, hx1, hy1);
  std::reverse(h.begin(), h.end());
  return geo::ExPolygon{rect_path(x0, y0, x1, y1), {h}};
}

/// n layers of height h whose regions are shape(i).
inline std::vector<SliceLayer> make_layers(size_t n, const std::function<geo::ExPolygons(size_t)>& shape,
                                           double h = 0.2) {
  std::vector<SliceLayer> out(n);
  for (size_t i = 0; i < n; ++i) {
    out[i].index = i;
    out[i].bottom_z = double(i) * h;
    out[i].print_z = double(i + 1) * h;
    out[i].slice_z = (double(i) + 0.5) * h;
    out[i].regions = shape(i);
  }
  return out;
}

/// Paths of one layer with the given role.
inline std::vector<const ExtrusionPath*> paths_with(const LayerToolpaths& l, ExtrusionRole r) {
  std::vector<const ExtrusionPath*> out;
  for (const auto& g : l.groups)
    for (const auto& p : g.paths)
      if (p.role == r) out.push_back(&p);
  return out;
}

/// Distance (mm) from p to the nearest point of a closed ring.
inline double distance_to_ring_mm(const geo::Point& p, const geo::Path& ring) {
  double best = 1e300;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2d a = geo::to_vec(ring[j]), b = geo::to_vec(ring[i]), q = geo::to_vec(p);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy) / l2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(q.x - a.x - t * dx, q.y - a.y - t * dy));
  }
  return best;
}

/// Flow spacing as PrusaSlicer defines it (restated here, independent of the implementation).
inline double spacing(double w, double h) { return w - h * (1 - M_PI / 4); }

}  // namespace curvy::test
