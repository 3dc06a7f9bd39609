// The grazing cut (detail/grazing_cut.hpp) on hand-made lines: a line lying along a
// perimeter loses that piece (wherever it lies), a line crossing it is kept whole.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/toolpath/detail/grazing_cut.hpp"

using namespace curvy;

namespace {

double length(const std::vector<Vec2d>& l) {
  double s = 0;
  for (size_t k = 1; k < l.size(); ++k) s += norm(l[k] - l[k - 1]);
  return s;
}

std::vector<Vec2d> walk(Vec2d a, Vec2d b, double step) {
  std::vector<Vec2d> out;
  const int n = int(std::ceil(norm(b - a) / step));
  for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (double(k) / n));
  return out;
}

}  // namespace

TEST(GrazingCut, CutsTheParallelPieceAndKeepsTheCrossingLine) {
  // A perimeter along y = 5 from x = 4 to x = 8; r = 0.45 (line and perimeter widths).
  const std::vector<std::vector<Vec2d>> perims{{{4, 5}, {8, 5}}};
  const double r = 0.45;
  // Line 0 runs along it 0.1 mm off, from x = 0 to x = 12; line 1 crosses it at x = 6.
  const std::vector<std::vector<Vec2d>> lines{walk({0, 5.1}, {12, 5.1}, 0.2), walk({6, 1}, {6, 9}, 0.2)};

  std::vector<std::vector<Vec2d>> cut = lines;
  EXPECT_EQ(detail::cut_grazing(geo::PolylineSegments(perims), nullptr, {r, 30, 0.4, 0.4}, cut), 1u);
  ASSERT_EQ(cut.size(), 3u);  // line 0 in two pieces, line 1 whole
  double kept = 0;
  for (size_t k = 0; k < 2; ++k) {
    kept += length(cut[k]);
    for (const Vec2d& p : cut[k]) EXPECT_FALSE(p.x > 4.0 && p.x < 8.0) << "a point of the grazing piece stayed: x " << p.x;
  }
  // What touches the perimeter (within r of x = 4..8, about 3.6 .. 8.4) goes, the rest stays.
  EXPECT_NEAR(kept, 12.0 - (8.4 - 3.6), 0.1);
  EXPECT_NEAR(length(cut[2]), 8.0, 1e-9);

  // At 60 degrees to the perimeter nothing is cut.
  std::vector<std::vector<Vec2d>> steep{walk({6 - 4 * 0.5, 5 - 4 * std::sqrt(0.75)}, {6 + 4 * 0.5, 5 + 4 * std::sqrt(0.75)}, 0.2)};
  const auto steep_before = steep;
  EXPECT_EQ(detail::cut_grazing(geo::PolylineSegments(perims), nullptr, {r, 30, 0.4, 0.4}, steep), 0u);
  EXPECT_EQ(steep, steep_before);
}

TEST(GrazingCut, KeepsWhatTheLayerAboveRestsOn) {
  // The grazing line of the test above, with a line of the layer above lying over its
  // part x = 6 .. 12 (as next to an overhang, where the xy rule lets that support come
  // close to the object): only x ~ 3.6 .. 6 is cut, the stack over x >= 6 holds.
  const std::vector<std::vector<Vec2d>> perims{{{4, 5}, {8, 5}}};
  const double r = 0.45, w = 0.4;
  const std::vector<std::vector<Vec2d>> above{walk({6, 5.15}, {12, 5.15}, 0.2)};
  std::vector<std::vector<Vec2d>> lines{walk({0, 5.1}, {12, 5.1}, 0.2)};
  EXPECT_EQ(detail::cut_grazing(geo::PolylineSegments(perims), &above, {r, 30, 0.4, w}, lines), 1u);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NEAR(lines[0].front().x, 0.0, 1e-9);
  EXPECT_NEAR(lines[0].back().x, 3.6, 0.1);
  // Kept from where the layer above comes within w: x = 6 - w.
  EXPECT_NEAR(lines[1].front().x, 6.0 - w, 0.1);
  EXPECT_NEAR(lines[1].back().x, 12.0, 1e-9);
}

TEST(GrazingCut, JudgesEachPerimeterOnItsOwn) {
  // Two carried layers' perimeters at one place: A (layer i+1) runs along x = 6 and the
  // line crosses it at 90 degrees; B (layer i+2) runs along y = 5.1 beside the line's
  // first part. Judged together, the crossing of A touches longest along one segment
  // and hid the graze of B; judged per perimeter, B's piece goes and the crossing of A
  // stays.
  const std::vector<std::vector<Vec2d>> perims{{{6, 0}, {6, 10}}, {{2, 5.1}, {6.5, 5.1}}};
  const double r = 0.45;
  std::vector<std::vector<Vec2d>> lines{walk({0, 5}, {12, 5}, 0.2)};
  EXPECT_EQ(detail::cut_grazing(geo::PolylineSegments(perims), nullptr, {r, 30, 0.4, 0.4}, lines), 1u);
  ASSERT_EQ(lines.size(), 2u);
  // What is within r of B (x from about 1.6 to 6.9) is cut, the crossing of A included
  // (it lies inside that piece); the rest of the line stays on both sides.
  EXPECT_NEAR(lines[0].front().x, 0.0, 1e-9);
  EXPECT_NEAR(lines[0].back().x, 2.0 - std::sqrt(r * r - 0.01), 0.05);
  EXPECT_NEAR(lines[1].front().x, 6.5 + std::sqrt(r * r - 0.01), 0.05);
  EXPECT_NEAR(lines[1].back().x, 12.0, 1e-9);
}
