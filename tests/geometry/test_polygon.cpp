// Integer polygon operations on shapes with hand-computed areas.
#include <gtest/gtest.h>

#include "curvy/geometry/polygon.hpp"

using namespace curvy;
using namespace curvy::geo;

static ExPolygon square(double x, double y, double s) {
  return {{to_point({x, y}), to_point({x + s, y}), to_point({x + s, y + s}), to_point({x, y + s})}, {}};
}

TEST(Polygon, BooleansAndAreas) {
  const ExPolygons a{square(0, 0, 10)}, b{square(5, 5, 10)};
  EXPECT_NEAR(area_mm2(union_ex(a, b)), 175, 1e-9);
  EXPECT_NEAR(area_mm2(intersection_ex(a, b)), 25, 1e-9);
  EXPECT_NEAR(area_mm2(difference_ex(a, b)), 75, 1e-9);
  const ExPolygons ring = difference_ex(a, {square(2, 2, 6)});
  ASSERT_EQ(ring.size(), 1u);
  ASSERT_EQ(ring[0].holes.size(), 1u);
  EXPECT_NEAR(area_mm2(ring), 64, 1e-9);
  EXPECT_TRUE(contains(ring, to_point({1, 1})));
  EXPECT_FALSE(contains(ring, to_point({5, 5})));
}

TEST(Polygon, OffsetsShrinkAndGrow) {
  const ExPolygons a{square(0, 0, 10)};
  EXPECT_NEAR(area_mm2(offset_ex(a, -1)), 64, 1e-6);
  EXPECT_NEAR(area_mm2(offset_ex(a, 1)), 144, 1e-6);  // miter joins keep corners square
  EXPECT_TRUE(offset_ex(a, -5.1).empty());
  EXPECT_NEAR(area_mm2(opening_ex(union_ex(a, {square(10, 4, 0.5)}), 0.5)), 100, 0.05);
}

TEST(Polygon, PolylineClipping) {
  const ExPolygons a{square(0, 0, 10)};
  const Paths lines{{to_point({-5, 5}), to_point({15, 5})}};
  const Paths in = intersection_polylines(lines, a);
  ASSERT_EQ(in.size(), 1u);
  EXPECT_NEAR(length_mm(in[0], false), 10, 1e-9);
  double out = 0;
  for (const auto& p : difference_polylines(lines, a)) out += length_mm(p, false);
  EXPECT_NEAR(out, 10, 1e-9);
}

TEST(Polygon, SimplifyKeepsShapeWithinTolerance) {
  Path circle;
  for (int i = 0; i < 2000; ++i) {
    const double t = 2 * kPi * i / 2000;
    circle.push_back(to_point({10 * std::cos(t), 10 * std::sin(t)}));
  }
  const ExPolygons s = simplify({ExPolygon{circle, {}}}, 0.01);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_LT(s[0].contour.size(), 200u);
  EXPECT_NEAR(area_mm2(s), kPi * 100, 0.2);
}
