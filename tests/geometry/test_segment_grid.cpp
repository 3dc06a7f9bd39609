// The exact segment tests of the segment grid, with answers worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include <cmath>
#include <random>
#include <set>

#include "curvy/geometry/segment_grid.hpp"

namespace curvy {
namespace {

constexpr double kTol = 1e-6;

TEST(SegmentGrid, CapsuleIntervalExact) {
  // The x axis from 0 to 10 against a point-like capsule at (5, 0.6) of radius 1:
  // |x − 5| ≤ 0.8.
  auto iv = geo::capsule_interval({0, 0}, {10, 0}, {5, 0.6}, {5, 0.6}, 1.0);
  ASSERT_TRUE(iv);
  EXPECT_NEAR(iv->t0, 0.42, kTol);
  EXPECT_NEAR(iv->t1, 0.58, kTol);
  EXPECT_FALSE(geo::capsule_interval({0, 0}, {10, 0}, {5, 2}, {6, 2}, 1.0));
  auto par = geo::capsule_interval({0, 0}, {10, 0}, {2, 0.5}, {4, 0.5}, 1.0);
  ASSERT_TRUE(par);  // rectangle part [2, 4] widened by the end disks √(1 − 0.25)
  EXPECT_NEAR(par->t0, (2 - std::sqrt(0.75)) / 10, kTol);
  EXPECT_NEAR(par->t1, (4 + std::sqrt(0.75)) / 10, kTol);
}

// Queries reaching far beyond the grid (one end 1e7 to 1e75 mm away, as fuzzed arcs give) are
// clipped to the grid before they are cut into pieces: they must still visit every listed
// segment within r of them.
TEST(SegmentGrid, FarReachingQueriesVisitEverySegmentNearThem) {
  struct S { Vec2d a, b; };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<S> segs;
  for (int k = 0; k < 400; ++k) {
    const Vec2d a{10 * U(rng), 10 * U(rng)};
    segs.push_back({a, a + Vec2d{U(rng) - 0.5, U(rng) - 0.5}});
  }
  std::vector<uint32_t> ids(segs.size());
  for (uint32_t k = 0; k < ids.size(); ++k) ids[k] = k;
  const geo::SegmentGrid grid(segs, ids, 0.5);
  int near_total = 0;
  for (int q = 0; q < 300; ++q) {
    const Vec2d p{10 * U(rng), 10 * U(rng)};
    const double far = std::pow(10.0, 3.5 + 71.5 * U(rng)), ang = 2 * kPi * U(rng);  // beyond kClipMm
    const Vec2d e = p + Vec2d{std::cos(ang), std::sin(ang)} * far;
    const double r = 0.3;
    std::set<uint32_t> seen;
    grid.visit(q % 2 ? p : e, q % 2 ? e : p, r, [&](uint32_t id) { seen.insert(id); });
    for (uint32_t k = 0; k < segs.size(); ++k) {
      // The distance from the segment to the query line's part near the grid (exact enough:
      // the direction is a unit vector, the far end only sets where it stops).
      const Vec2d d{std::cos(ang), std::sin(ang)};
      const Vec2d cut = p + d * 50.0;  // the query is a ray from p for our 10 mm grid
      if (geo::segment_distance(p, cut, segs[k].a, segs[k].b) < r) {
        ++near_total;
        EXPECT_TRUE(seen.count(k)) << "query " << q << " missed segment " << k;
      }
    }
  }
  EXPECT_GT(near_total, 300);
}

// fuzz_gcode: 1001 layers of one 4e35 mm line each took 16 s under ASan, clearing a
// grid of 65536 cells per layer (the cap along one axis). A grid of few segments gets few
// cells whatever its shape, and still finds what is near a query.
TEST(SegmentGrid, FewSegmentsGetFewCellsWhateverTheirExtent) {
  struct S { Vec2d a, b; };
  for (const double len : {10.0, 1e6, 4e35}) {
    const std::vector<S> segs{{{4, 0}, {4, len}}, {{10, 0}, {10, 7}}};
    const geo::SegmentGrid grid(segs, {0, 1}, 1.0);
    const double w = 6, h = len;
    const double cells = std::ceil(w / grid.cell_mm() + 1e-9) * std::ceil(h / grid.cell_mm() + 1e-9);
    EXPECT_LE(cells, 4096 + 2 * 4096) << len;  // at most 4096, and one more row and column
    if (len == 10.0) {
      EXPECT_EQ(grid.cell_mm(), 1.0);  // a small layer keeps its 1 mm cells
    }
    std::set<uint32_t> seen;
    grid.visit({9.5, 3}, {9.6, 3}, 0.6, [&](uint32_t id) { seen.insert(id); });
    EXPECT_TRUE(seen.count(1)) << len;
    if (len == 10.0) {
      EXPECT_FALSE(seen.count(0));  // 5.5 mm away, beyond the cells around the query
    }
  }
}

}  // namespace
// The grid is immutable: threads may query one grid at once and each gets the answer a
// lone query gets (the dedup scratch is per thread, not in the grid).
TEST(SegmentGrid, ConcurrentQueriesOfOneGridAgree) {
  struct S { Vec2d a, b; };
  std::vector<S> segs;
  std::vector<uint32_t> ids;
  for (int i = 0; i < 400; ++i) {
    const double t = 0.1 * i;
    segs.push_back({{t, std::sin(t) * 5}, {t + 3 * std::cos(t), std::sin(t) * 5 + 2}});
    ids.push_back(uint32_t(i));
  }
  const geo::SegmentGrid grid(segs, ids, 1.0);
  auto answer = [&](int q) {
    std::vector<uint32_t> got;
    const Vec2d p{0.07 * q, -3.0 + 0.01 * q}, e{0.07 * q + 4, 3.0};
    grid.visit(p, e, 0.8, [&](uint32_t id) { got.push_back(id); });
    std::sort(got.begin(), got.end());
    return got;
  };
  std::vector<std::vector<uint32_t>> alone;
  for (int q = 0; q < 500; ++q) alone.push_back(answer(q));
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep)
        for (int q = 0; q < 500; ++q) {
          const auto got = answer(q);
          if (got != alone[size_t(q)] || std::adjacent_find(got.begin(), got.end()) != got.end()) ++mismatches[size_t(t)];
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(mismatches[size_t(t)], 0) << "thread " << t;
}

// A query's callback that starts another query on the same thread is a bug the grid names.
TEST(SegmentGrid, NestedQueryIsAnInternalError) {
  struct S { Vec2d a, b; };
  const std::vector<S> segs = {{{0, 0}, {1, 0}}};
  const geo::SegmentGrid grid(segs, {0}, 1.0);
  try {
    grid.visit({0, 0}, {1, 0}, 0.1, [&](uint32_t) { grid.visit({0, 0}, {1, 0}, 0.1, [](uint32_t) {}); });
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal);
    EXPECT_NE(std::string(e.what()).find("internal error"), std::string::npos) << e.what();
  }
  // The grid is usable afterwards.
  size_t n = 0;
  grid.visit({0, 0}, {1, 0}, 0.1, [&](uint32_t) { ++n; });
  EXPECT_EQ(n, 1u);
}

}  // namespace curvy
