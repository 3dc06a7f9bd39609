#pragma once
// A dense uniform grid over 3D points (counting sort), for neighbourhood scans.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy::geo {

/// Points bucketed in a dense uniform grid, positions (relative to `origin`, as
/// float) and one value per point copied in bucket order so a neighbourhood
/// scan reads contiguous memory.
struct PointGrid {
  double cell = 1;
  Vec3d origin;
  int nx = 1, ny = 1, nz = 1;
  std::vector<uint32_t> start;  ///< cell -> first slot; size cells + 1
  std::vector<float> x, y, z, value;
  std::vector<float> weight;  ///< one per point when the grid was built with weights, else empty

  int cell_of(double p, double o, int n) const { return std::clamp(int((p - o) / cell), 0, n - 1); }
  size_t index(int i, int j, int k) const { return (size_t(k) * size_t(ny) + size_t(j)) * size_t(nx) + size_t(i); }
};

/// The grid over `points` (values[i] carried with points[i]) with cells of edge
/// `cell`, origin at the points' bounding box minimum; cells grow so no axis has
/// more than 256 (a coarser grid is only slower to scan, never wrong).
PointGrid build_point_grid(const std::vector<Vec3d>& points, const std::vector<double>& values, double cell);
/// The same with one weight per point carried along (PointGrid::weight).
PointGrid build_point_grid(const std::vector<Vec3d>& points, const std::vector<double>& values,
                           const std::vector<double>& weights, double cell);

}  // namespace curvy::geo
