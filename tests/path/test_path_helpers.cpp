// Rectilinear lines and zigzag chaining on simple regions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "curvy/path/path_helpers.hpp"

namespace curvy {
namespace {

/// Counter-clockwise rectangle [x0,x1] x [y0,y1] in mm.
geo::ExPolygon rect(double x0, double y0, double x1, double y1) {
  return geo::ExPolygon{{geo::to_point({x0, y0}), geo::to_point({x1, y0}), geo::to_point({x1, y1}), geo::to_point({x0, y1})}, {}};
}

TEST(PathHelpers, LinesLieOnTheGlobalGrid) {
  // Two regions offset by a non-multiple of the pitch: their lines share the grid.
  for (double x0 : {0.0, 0.37, 5.1}) {
    const auto lines = rectilinear_lines({rect(x0, 0, x0 + 10, 10)}, 90, 2.0);
    ASSERT_FALSE(lines.empty());
    for (const auto& l : lines) {
      EXPECT_EQ(l.a.X, l.b.X);
      EXPECT_NEAR(std::remainder(geo::unscaled(l.a.X), 2.0), 0, 0.002);
      EXPECT_LT(l.a.Y, l.b.Y);
    }
  }
}

TEST(PathHelpers, ChainsZigzagInAConvexRegionButNotAcrossAHole) {
  const geo::ExPolygons square{rect(0, 0, 10, 10)};
  const auto lines = rectilinear_lines(square, 0, 0.5);
  geo::Point pos{0, 0};
  ChainParams cp;
  cp.line_spacing_mm = 0.5;
  const auto chains = chain_lines(lines, square, cp, pos);
  EXPECT_EQ(chains.size(), 1u);
  size_t points = 0;
  for (const auto& c : chains) points += c.size();
  EXPECT_EQ(points, 2 * lines.size());
  // With a slot the connectors would cross it: more than one chain.
  const geo::ExPolygons slotted = geo::difference_ex(square, {rect(5, 1, 5.4, 10.5)});
  const auto l2 = rectilinear_lines(slotted, 0, 0.5);
  geo::Point p2{0, 0};
  const auto c2 = chain_lines(l2, slotted, cp, p2);
  EXPECT_GE(c2.size(), 2u);
  for (const auto& c : c2)
    for (size_t i = 1; i < c.size(); ++i) {
      // No segment jumps over the slot (below it, at y < 1, lines run across).
      const double xa = geo::unscaled(c[i - 1].X), xb = geo::unscaled(c[i].X);
      const double ymin = std::min(geo::unscaled(c[i - 1].Y), geo::unscaled(c[i].Y));
      EXPECT_FALSE(ymin > 1 && std::min(xa, xb) < 5 && std::max(xa, xb) > 5.4);
    }
}

}  // namespace
}  // namespace curvy
