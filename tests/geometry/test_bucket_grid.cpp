// geo::BucketGrid: the growing bucket grid of the 2D index family (geometry/bucket_grid.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "curvy/geometry/bucket_grid.hpp"

using namespace curvy;

// A box query returns every point inside the box (it may return more: whole cells), never
// misses one, and stops when the callback says so.
TEST(BucketGrid, BoxQueryFindsEveryPointInTheBox) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 25.0);
  std::vector<Vec2d> pts(2000);
  for (auto& p : pts) p = {u(rng), u(rng)};
  geo::BucketGrid<> g({0, 0}, {20, 20}, 1.5);  // points outside [0, 20]² land in the rim cells
  for (uint32_t k = 0; k < pts.size(); ++k) g.add(k, pts[k]);
  for (int q = 0; q < 200; ++q) {
    const Vec2d lo{u(rng), u(rng)}, hi{lo.x + 3 * std::abs(u(rng)) / 25, lo.y + 3};
    std::set<uint32_t> got;
    g.visit(lo, hi, [&](uint32_t id) { got.insert(id); });
    for (uint32_t k = 0; k < pts.size(); ++k) {
      if (pts[k].x >= lo.x && pts[k].x <= hi.x && pts[k].y >= lo.y && pts[k].y <= hi.y) {
        EXPECT_TRUE(got.count(k)) << "point " << k << " in the box, not visited";
      }
    }
  }
  size_t visited = 0;
  g.visit({0, 0}, {20, 20}, [&](uint32_t) { return ++visited == 5; });
  EXPECT_EQ(visited, 5u) << "true from the callback stops the visit";
}

// A segment is listed in every cell of its box; records kept in the buckets come back as
// they were added, cell by cell in insertion order; out-of-grid cell ranges are clamped.
TEST(BucketGrid, BoxesRecordsAndClampedCells) {
  geo::BucketGrid<> g({0, 0}, {10, 10}, 1.0);
  g.add(0, {0.5, 0.5}, {3.5, 0.5});  // cells x 0..3 of row 0
  std::vector<uint32_t> row0;
  g.visit_cells(-5, 50, 0, 0, [&](uint32_t id) { row0.push_back(id); });
  EXPECT_EQ(row0, std::vector<uint32_t>(4, 0u));
  struct Rec {
    Vec2d p;
    int line;
  };
  geo::BucketGrid<Rec> r({0, 0}, 2.0, 3, 3);
  r.add({{1, 1}, 7}, {1, 1});
  r.add({{1.5, 1.2}, 8}, {1.5, 1.2});
  std::vector<int> lines;
  r.visit({0, 0}, {1.9, 1.9}, [&](const Rec& e) { lines.push_back(e.line); });
  EXPECT_EQ(lines, (std::vector<int>{7, 8}));
  EXPECT_EQ(r.cx(100.0), 2) << "clamped to the last column";
  EXPECT_EQ(r.cy(-100.0), 0);
}
