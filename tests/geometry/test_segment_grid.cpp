// The exact segment tests of the segment grid, with answers worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace curvy
