#include "curvy/geometry/raster_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace curvy::geo {

RasterGrid RasterGrid::covering(const geo::BBox2& box, double cell_mm, double margin_mm) {
  RasterGrid g;
  g.cell = cell_mm;
  if (box.empty()) return g;
  g.x0 = geo::unscaled(box.min_x) - margin_mm;
  g.y0 = geo::unscaled(box.min_y) - margin_mm;
  g.nx = std::max(1, int(std::ceil((geo::unscaled(box.max_x) + margin_mm - g.x0) / cell_mm)));
  g.ny = std::max(1, int(std::ceil((geo::unscaled(box.max_y) + margin_mm - g.y0) / cell_mm)));
  return g;
}

namespace {

// Scanline fill at the cell centres with the non-zero winding rule: each ring
// edge crossing a row adds its direction (contours counter-clockwise, holes
// clockwise), so touching or overlapping rings cannot flip a whole row. Calls
// fill(row, c0, c1) for the runs inside; only the rows the polygons span.
template <class Fill>
void scan(const RasterGrid& g, const geo::ExPolygons& region, Fill fill) {
  if (g.size() == 0 || region.empty()) return;
  const geo::BBox2 bb = geo::bbox(region);
  const int rlo = std::max(0, int(std::floor((geo::unscaled(bb.min_y) - g.y0) / g.cell)) - 1);
  const int rhi = std::min(g.ny - 1, int(std::ceil((geo::unscaled(bb.max_y) - g.y0) / g.cell)) + 1);
  if (rlo > rhi) return;
  std::vector<std::vector<std::pair<double, int>>> xs(size_t(rhi - rlo + 1));
  auto add_ring = [&](const geo::Path& ring) {
    const size_t n = ring.size();
    for (size_t k = 0; k < n; ++k) {
      const Vec2d a = geo::to_vec(ring[k]), b = geo::to_vec(ring[(k + 1) % n]);
      if (a.y == b.y) continue;
      const int dir = b.y > a.y ? 1 : -1;
      const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
      // One row more on each side: which rows an edge crosses is decided by the test
      // below alone, on the same row y for every edge. (Decided by this rounding too, a
      // row through a vertex could lose both of its edges, and with them the whole row.)
      const int r0 = std::max(rlo, int(std::ceil((ylo - g.y0) / g.cell - 0.5)) - 1);
      const int r1 = std::min(rhi, int(std::ceil((yhi - g.y0) / g.cell - 0.5)) + 1);
      for (int r = r0; r <= r1; ++r) {
        const double y = g.y0 + (r + 0.5) * g.cell;
        if (y < ylo || y >= yhi) continue;
        xs[size_t(r - rlo)].push_back({a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y), dir});
      }
    }
  };
  for (const auto& e : region) {
    add_ring(e.contour);
    for (const auto& h : e.holes) add_ring(h);
  }
  for (int r = rlo; r <= rhi; ++r) {
    auto& row = xs[size_t(r - rlo)];
    std::sort(row.begin(), row.end());
    int wind = 0;
    for (size_t k = 0; k + 1 < row.size(); ++k) {
      wind += row[k].second;
      if (wind == 0) continue;
      const int c0 = std::max(0, int(std::ceil((row[k].first - g.x0) / g.cell - 0.5)));
      const int c1 = std::min(g.nx - 1, int(std::floor((row[k + 1].first - g.x0) / g.cell - 0.5)));
      if (c0 <= c1) fill(r, c0, c1);
    }
  }
}

}  // namespace

std::vector<uint8_t> rasterize(const RasterGrid& g, const geo::ExPolygons& region) {
  std::vector<uint8_t> mask(g.size(), 0);
  scan(g, region, [&](int r, int c0, int c1) {
    for (int c = c0; c <= c1; ++c) mask[g.index(c, r)] = 1;
  });
  return mask;
}

std::vector<int> rasterize_labels(const RasterGrid& g, const geo::ExPolygons& region) {
  std::vector<int> label(g.size(), -1);
  for (size_t k = 0; k < region.size(); ++k)
    scan(g, geo::ExPolygons{region[k]}, [&](int r, int c0, int c1) {
      for (int c = c0; c <= c1; ++c) label[g.index(c, r)] = int(k);
    });
  return label;
}

bool near_outside(const RasterGrid& g, const std::vector<uint8_t>& mask, const Vec2d& p, int r) {
  int cx, cy;
  if (!g.locate(p, cx, cy)) return true;
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x)
      if (!g.inside(x, y) || !mask[g.index(x, y)]) return true;
  return false;
}

bool extend_nearest(const RasterGrid& g, std::vector<float>& value, const std::vector<uint8_t>& known) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> dist(g.size(), inf);
  bool any = false;
  for (size_t i = 0; i < g.size(); ++i)
    if (known[i]) { dist[i] = 0; any = true; }
  if (!any) return false;
  const float a = 1.0f, b = 1.41421356f;
  auto relax = [&](int x, int y, int dx, int dy, float w) {
    if (!g.inside(x + dx, y + dy)) return;
    const size_t i = g.index(x, y), j = g.index(x + dx, y + dy);
    if (dist[j] + w < dist[i]) { dist[i] = dist[j] + w; value[i] = value[j]; }
  };
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x) {
      relax(x, y, -1, 0, a); relax(x, y, 0, -1, a); relax(x, y, -1, -1, b); relax(x, y, 1, -1, b);
    }
  for (int y = g.ny - 1; y >= 0; --y)
    for (int x = g.nx - 1; x >= 0; --x) {
      relax(x, y, 1, 0, a); relax(x, y, 0, 1, a); relax(x, y, 1, 1, b); relax(x, y, -1, 1, b);
    }
  return true;
}

}  // namespace curvy::geo
