#pragma once
// A uniform grid of buckets over a box (mm, double), for items added one at a time: ids of
// points, or of segments listed in every cell their box covers, or small records kept in
// the buckets themselves (T) where a hot loop reads them. The family's other members:
// SegmentGrid (segments, built once, each listed only in the cells its pieces touch, with
// each candidate visited once), the clipper's EdgeGrid (polyline_clip.cpp: ring edges in
// integer coordinates, built once, the same once-per-query visit) and PointGrid (3D
// points, counting-sorted). A BucketGrid may
// grow between queries, and a query may visit an id once per cell it is listed in; queries
// write nothing, so threads may query one grid that no thread is growing.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "curvy/core/assert.hpp"
#include "curvy/core/vec.hpp"

namespace curvy::geo {

template <class T = uint32_t>
class BucketGrid {
 public:
  /// Cells of edge `cell` from `lo`, enough of them to reach `hi` (at least one).
  BucketGrid(Vec2d lo, Vec2d hi, double cell)
      : BucketGrid(lo, cell, std::max(1, int((hi.x - lo.x) / cell) + 1), std::max(1, int((hi.y - lo.y) / cell) + 1)) {}
  /// nx × ny cells of edge `cell` from `origin`.
  BucketGrid(Vec2d origin, double cell, int nx, int ny)
      : x0_(origin.x), y0_(origin.y), cell_(cell), nx_(std::max(1, nx)), ny_(std::max(1, ny)),
        b_(size_t(nx_) * size_t(ny_)) {
    CURVY_ASSERT(cell > 0, "a bucket grid's cell is positive");
  }

  /// The cell column / row of a coordinate, clamped to the grid.
  int cx(double x) const { return std::clamp(int((x - x0_) / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(int((y - y0_) / cell_), 0, ny_ - 1); }

  /// Lists `item` in every cell the box [lo, hi] covers.
  void add(const T& item, Vec2d lo, Vec2d hi) {
    for (int y = cy(lo.y); y <= cy(hi.y); ++y)
      for (int x = cx(lo.x); x <= cx(hi.x); ++x) b_[size_t(y) * size_t(nx_) + size_t(x)].push_back(item);
  }
  void add(const T& item, Vec2d p) { add(item, p, p); }

  /// Calls f(item) for the items of the cells [x0, x1] × [y0, y1] (clamped to the grid), row
  /// by row, each cell's in the order they were added. When f returns bool, true stops the visit.
  template <class F>
  void visit_cells(int x0, int x1, int y0, int y1, F&& f) const {
    x0 = std::max(x0, 0); y0 = std::max(y0, 0);
    x1 = std::min(x1, nx_ - 1); y1 = std::min(y1, ny_ - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (const T& item : b_[size_t(y) * size_t(nx_) + size_t(x)]) {
          if constexpr (std::is_same_v<std::invoke_result_t<F&, const T&>, bool>) {
            if (f(item)) return;
          } else {
            f(item);
          }
        }
  }
  /// The same over the cells the box [lo, hi] covers.
  template <class F>
  void visit(Vec2d lo, Vec2d hi, F&& f) const {
    visit_cells(cx(lo.x), cx(hi.x), cy(lo.y), cy(hi.y), std::forward<F>(f));
  }

 private:
  double x0_, y0_, cell_;
  int nx_, ny_;
  std::vector<std::vector<T>> b_;
};

}  // namespace curvy::geo
