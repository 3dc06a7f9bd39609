#pragma once
// A regular grid over a region of the plane, in millimetres, and rasters on it: the
// curvy pattern keeps its per-layer fields on one (D^i, B^i, the domain mask, distances
// to the streamlines). Cell (ix, iy) has its centre at origin + (ix + 0.5, iy + 0.5)·cell.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/polygon.hpp"

namespace curvy::geo {

struct RasterGrid {
  double x0 = 0, y0 = 0;  ///< mm, lower-left corner
  double cell = 0.25;     ///< mm
  int nx = 0, ny = 0;

  /// A grid covering `box` (integer units) grown by margin_mm.
  static RasterGrid covering(const geo::BBox2& box, double cell_mm, double margin_mm);
  size_t size() const { return size_t(nx) * size_t(ny); }
  size_t index(int ix, int iy) const { return size_t(iy) * size_t(nx) + size_t(ix); }
  Vec2d center(int ix, int iy) const { return {x0 + (ix + 0.5) * cell, y0 + (iy + 0.5) * cell}; }
  Vec2d center(size_t i) const { return center(int(i % size_t(nx)), int(i / size_t(nx))); }
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  /// The cell holding p, or false when p is off the grid (inline: the streamlines and
  /// the smoothing ask it for every step).
  bool locate(const Vec2d& p, int& ix, int& iy) const {
    const double fx = std::floor((p.x - x0) / cell), fy = std::floor((p.y - y0) / cell);
    if (!(fx >= 0 && fy >= 0 && fx < nx && fy < ny)) return false;
    ix = int(fx);
    iy = int(fy);
    return true;
  }
};

/// 1 for the cells whose centre is inside `region` (non-zero winding over all
/// rings: contours counter-clockwise, holes clockwise), else 0.
std::vector<uint8_t> rasterize(const RasterGrid& g, const geo::ExPolygons& region);

/// For each cell, the index of the polygon of `region` whose inside holds its
/// centre (non-zero winding per polygon), or -1. One pass over each polygon's rows.
std::vector<int> rasterize_labels(const RasterGrid& g, const geo::ExPolygons& region);

/// Whether a cell within r cells (Chebyshev) of the one holding p is off the grid or 0 in
/// `mask` (p near the rim of the masked region); true when p is off the grid.
bool near_outside(const RasterGrid& g, const std::vector<uint8_t>& mask, const Vec2d& p, int r);

/// Bilinear interpolation of a float field at p (clamped to the grid). Inline: every
/// streamline step samples the field a few times.
inline float sample_bilinear(const RasterGrid& g, const std::vector<float>& f, const Vec2d& p) {
  double fx = (p.x - g.x0) / g.cell - 0.5, fy = (p.y - g.y0) / g.cell - 0.5;
  fx = std::clamp(fx, 0.0, double(g.nx - 1));
  fy = std::clamp(fy, 0.0, double(g.ny - 1));
  const int ix = std::min(int(fx), g.nx - 2 < 0 ? 0 : g.nx - 2), iy = std::min(int(fy), g.ny - 2 < 0 ? 0 : g.ny - 2);
  const int jx = std::min(ix + 1, g.nx - 1), jy = std::min(iy + 1, g.ny - 1);
  const double tx = fx - ix, ty = fy - iy;
  const double a = f[g.index(ix, iy)], b = f[g.index(jx, iy)], c = f[g.index(ix, jy)], d = f[g.index(jx, jy)];
  return float((a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty);
}

/// Fills the cells where known[i] == 0 with the value of (approximately) the
/// nearest known cell: two-pass 3x3 chamfer propagation (Borgefors), which
/// carries each source's value with its distance. Returns false if nothing was known.
bool extend_nearest(const RasterGrid& g, std::vector<float>& value, const std::vector<uint8_t>& known);

}  // namespace curvy::geo
