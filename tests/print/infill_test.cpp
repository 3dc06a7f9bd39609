// Bridge direction and perimeters on simple regions.
#include <gtest/gtest.h>

#include "curvy/print/infill.hpp"
#include "curvy/print/perimeters.hpp"
#include "print_test_util.hpp"

namespace curvy::test {
namespace {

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
