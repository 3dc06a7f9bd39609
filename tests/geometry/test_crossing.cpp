// geo::group_crossings: the one rule by which the grazing cut and `curvy analyze` split a
// line's touches of a perimeter into contacts and judge each one's angle.
#include <gtest/gtest.h>

#include <vector>

#include "curvy/geometry/crossing.hpp"
#include "curvy/geometry/segment_grid.hpp"

using namespace curvy;
using geo::CrossingTouch;

TEST(GroupCrossings, OverlappingTouchesAreOneContactApartOnesTwo) {
  // Two touches overlapping on [1, 3], one touching [3, 3.5] (they meet: one contact), one apart.
  const std::vector<CrossingTouch> ts{
      {1.0, 2.0, 0.0, 0.5, 80}, {1.5, 3.0, 0.0, 0.5, 70}, {3.0, 3.5, 0.0, 0.2, 60}, {5.0, 6.0, 0.0, 0.9, 10}};
  std::vector<geo::Crossing> cs;
  geo::group_crossings(ts, cs);
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[0].first, 0u);
  EXPECT_EQ(cs[0].last, 3u);
  EXPECT_DOUBLE_EQ(cs[0].s0, 1.0);
  EXPECT_DOUBLE_EQ(cs[0].s1, 3.5);
  EXPECT_EQ(cs[1].first, 3u);
  EXPECT_EQ(cs[1].last, 4u);
  EXPECT_DOUBLE_EQ(cs[1].angle_deg, 10);
  EXPECT_LT(cs[1].angle_deg, geo::kSteepCrossingDeg);
}

TEST(GroupCrossings, AngleIsThatOfTheTouchReachingFarthestAlongThePerimeter) {
  // A line ending on a jag: its end cap overlaps a short steep jag for longer *along the
  // line* (s) than it runs along the side, but along the perimeter (p) the side is longer.
  const std::vector<CrossingTouch> ts{
      {0.0, 1.2, 0.0, 0.3, 85},  // the jag: 1.2 mm of line, 0.3 mm of perimeter
      {0.2, 0.9, 0.0, 0.8, 5},   // the side it runs along: 0.8 mm of perimeter
  };
  std::vector<geo::Crossing> cs;
  geo::group_crossings(ts, cs);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_DOUBLE_EQ(cs[0].angle_deg, 5);
  EXPECT_DOUBLE_EQ(cs[0].s1, 1.2);
}

TEST(GroupCrossings, NoTouchesNoContacts) {
  std::vector<geo::Crossing> cs;
  geo::group_crossings({}, cs);
  EXPECT_TRUE(cs.empty());
}
