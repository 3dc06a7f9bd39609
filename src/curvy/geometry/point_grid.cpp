#include "curvy/geometry/point_grid.hpp"

#include <cmath>

namespace curvy::geo {

PointGrid build_point_grid(const std::vector<Vec3d>& points, const std::vector<double>& values, double cell) {
  return build_point_grid(points, values, {}, cell);
}

PointGrid build_point_grid(const std::vector<Vec3d>& points, const std::vector<double>& values,
                           const std::vector<double>& weights, double cell) {
  // Cap cells per axis so a tiny cell cannot make the grid explode; a
  // coarser grid is only slower, never wrong.
  constexpr int kMaxCellsPerAxis = 256;
  PointGrid g;
  BBox3d box;
  for (const auto& p : points) box.add(p);
  const Vec3d size = box.size();
  g.cell = std::max({cell, size.x / kMaxCellsPerAxis, size.y / kMaxCellsPerAxis, size.z / kMaxCellsPerAxis});
  g.origin = box.min;
  g.nx = std::max(1, int(std::ceil(size.x / g.cell)));
  g.ny = std::max(1, int(std::ceil(size.y / g.cell)));
  g.nz = std::max(1, int(std::ceil(size.z / g.cell)));
  const size_t cells = size_t(g.nx) * size_t(g.ny) * size_t(g.nz);
  std::vector<uint32_t> cell_of(points.size());
  g.start.assign(cells + 1, 0);
  for (size_t v = 0; v < points.size(); ++v) {
    const Vec3d& p = points[v];
    cell_of[v] = uint32_t(g.index(g.cell_of(p.x, box.min.x, g.nx), g.cell_of(p.y, box.min.y, g.ny),
                                  g.cell_of(p.z, box.min.z, g.nz)));
    ++g.start[cell_of[v] + 1];
  }
  for (size_t c = 0; c < cells; ++c) g.start[c + 1] += g.start[c];
  std::vector<uint32_t> fill(g.start.begin(), g.start.end() - 1);
  const size_t n = points.size();
  g.x.resize(n), g.y.resize(n), g.z.resize(n), g.value.resize(n);
  if (!weights.empty()) g.weight.resize(n);
  for (size_t v = 0; v < n; ++v) {
    const uint32_t s = fill[cell_of[v]]++;
    g.x[s] = float(points[v].x - g.origin.x);
    g.y[s] = float(points[v].y - g.origin.y);
    g.z[s] = float(points[v].z - g.origin.z);
    g.value[s] = float(values[v]);
    if (!weights.empty()) g.weight[s] = float(weights[v]);
  }
  return g;
}

}  // namespace curvy::geo
