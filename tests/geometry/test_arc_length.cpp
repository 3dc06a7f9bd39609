// Arc length along polylines and rings (geometry/arc_length.hpp): the lengths, the point at
// a length on each edge, the clamped ends, a ring's closing edge, zero-length edges.
#include <gtest/gtest.h>

#include "curvy/geometry/arc_length.hpp"

namespace curvy::geo {
namespace {

void expect_at(const std::vector<Vec2d>& pts, const std::vector<double>& cum, double s, Vec2d p, size_t edge) {
  const ArcPoint a = point_at_arc(pts, cum, s);
  EXPECT_NEAR(a.point.x, p.x, 1e-12) << s;
  EXPECT_NEAR(a.point.y, p.y, 1e-12) << s;
  EXPECT_EQ(a.edge, edge) << s;
}

TEST(ArcLength, AlongAnOpenPolyline) {
  const std::vector<Vec2d> l = {{0, 0}, {3, 0}, {3, 4}};
  const auto cum = cumulative_lengths(l);
  EXPECT_EQ(cum, (std::vector<double>{0, 3, 7}));
  expect_at(l, cum, 1.5, {1.5, 0}, 0);
  expect_at(l, cum, 3, {3, 0}, 1);
  expect_at(l, cum, 5, {3, 2}, 1);
  expect_at(l, cum, -1, {0, 0}, 0);  // clamped
  expect_at(l, cum, 9, {3, 4}, 1);
}

TEST(ArcLength, AroundARingThroughItsClosingEdge) {
  const std::vector<Vec2d> sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const auto cum = cumulative_lengths(sq, true);
  EXPECT_EQ(cum, (std::vector<double>{0, 2, 4, 6, 8}));
  expect_at(sq, cum, 7, {0, 1}, 3);  // on the edge back to the first vertex
  expect_at(sq, cum, 8, {0, 0}, 3);
}

TEST(ArcLength, RepeatedPointsAndEmptyInput) {
  const std::vector<Vec2d> l = {{0, 0}, {1, 0}, {1, 0}, {1, 1}};
  const auto cum = cumulative_lengths(l);
  expect_at(l, cum, 1, {1, 0}, 2);
  expect_at(l, cum, 1.5, {1, 0.5}, 2);
  EXPECT_TRUE(cumulative_lengths({}).empty());
}

}  // namespace
}  // namespace curvy::geo
