// Rectilinear lines, zigzag chaining and bridge direction on simple regions.
#include <gtest/gtest.h>

#include "curvy/print/infill.hpp"
#include "curvy/print/perimeters.hpp"
#include "print_test_util.hpp"

namespace curvy::test {
namespace {

TEST(Infill, LinesLieOnTheGlobalGrid) {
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

TEST(Infill, ChainsZigzagInAConvexRegionButNotAcrossAHole) {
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

TEST(Infill, BridgeBetweenTwoSupportsRunsAcrossTheGap) {
  // A 20 x 6 bridge with supports left and right: lines along x anchor both ends.
  const geo::ExPolygons bridge{rect(0, 0, 20, 6)};
  const geo::ExPolygons below{rect(-5, -2, 0, 8), rect(20, -2, 25, 8)};
  EXPECT_NEAR(best_bridge_angle(bridge, below, 0.4, 0.45), 0, 1e-9);
  // Supports at the long sides instead: lines along y.
  const geo::ExPolygons below2{rect(-2, -5, 22, 0), rect(-2, 6, 22, 11)};
  EXPECT_NEAR(best_bridge_angle(bridge, below2, 0.4, 0.45), 90, 1e-9);
}

TEST(Perimeters, ThinPartsGetFewerLoops) {
  // A 0.8 mm wide strip fits one loop (0.45 bead) but not two.
  const auto ip = make_island_perimeters(rect(0, 0, 20, 0.8), PerimeterParams{});
  EXPECT_EQ(ip.loops.size(), 1u);
  const auto none = make_island_perimeters(rect(0, 0, 20, 0.3), PerimeterParams{});
  EXPECT_TRUE(none.loops.empty());
  EXPECT_TRUE(none.infill_area.empty());
}

}  // namespace
}  // namespace curvy::test
