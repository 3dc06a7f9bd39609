// Open polylines clipped by polygons: hand-made degenerate cases with known lengths,
// and random walks over polygons with holes checked against Clipper's own open-path
// clipping (the implementation it replaced) as the oracle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "curvy/geometry/polygon.hpp"

using namespace curvy;
using namespace curvy::geo;

namespace {

ExPolygon square(double x, double y, double s) {
  return {{to_point({x, y}), to_point({x + s, y}), to_point({x + s, y + s}), to_point({x, y + s})}, {}};
}

double total_mm(const Paths& ps) {
  double l = 0;
  for (const auto& p : ps) l += length_mm(p, false);
  return l;
}

Paths line(std::initializer_list<Vec2d> pts) {
  Path p;
  for (const auto& v : pts) p.push_back(to_point(v));
  return {p};
}

// Clipper 1's open-path clipping, the reference.
Paths clipper_clip(const Paths& lines, const ExPolygons& clip, ClipperLib::ClipType op) {
  ClipperLib::Clipper c;
  for (const auto& l : lines) c.AddPath(l, ClipperLib::ptSubject, false);
  for (const auto& e : clip) {
    c.AddPath(e.contour, ClipperLib::ptClip, true);
    for (const auto& h : e.holes) c.AddPath(h, ClipperLib::ptClip, true);
  }
  ClipperLib::PolyTree tree;
  c.Execute(op, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  Paths out;
  ClipperLib::OpenPathsFromPolyTree(tree, out);
  return out;
}

}  // namespace

TEST(PolylineClip, DegenerateCasesOnASquare) {
  const ExPolygons sq{square(0, 0, 10)};
  // Straight through.
  EXPECT_NEAR(total_mm(intersection_polylines(line({{-5, 5}, {15, 5}}), sq)), 10, 1e-9);
  // Through two opposite corners.
  EXPECT_NEAR(total_mm(intersection_polylines(line({{-5, -5}, {15, 15}}), sq)), 10 * std::sqrt(2.0), 1e-3);
  // Touching a corner from outside: nothing inside.
  EXPECT_NEAR(total_mm(intersection_polylines(line({{-5, 5}, {0, 10}, {-5, 15}}), sq)), 0, 1e-9);
  // Through a corner from inside to outside: the part inside.
  EXPECT_NEAR(total_mm(intersection_polylines(line({{5, 5}, {10, 10}, {15, 15}}), sq)), 5 * std::sqrt(2.0), 1e-3);
  // Starting and ending on the boundary, inside between.
  EXPECT_NEAR(total_mm(intersection_polylines(line({{0, 5}, {5, 5}, {10, 5}}), sq)), 10, 1e-9);
  // In and out several times, with vertices on both sides.
  const Paths zig = line({{-1, 1}, {1, 2}, {-1, 3}, {1, 4}, {-1, 5}});
  const Paths zin = intersection_polylines(zig, sq), zout = difference_polylines(zig, sq);
  EXPECT_EQ(zin.size(), 2u);  // the two tips inside
  EXPECT_NEAR(total_mm(zin) + total_mm(zout), total_mm(zig), 1e-6);
  EXPECT_NEAR(total_mm(zin), total_mm(zig) / 2, 1e-3);  // each segment crosses x = 0 at its middle
  // Pieces keep the direction of their line.
  const Paths back = intersection_polylines(line({{15, 5}, {-5, 5}}), sq);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_GT(back[0].front().X, back[0].back().X);
  // Wholly inside, wholly outside.
  EXPECT_NEAR(total_mm(intersection_polylines(line({{1, 1}, {9, 9}}), sq)), std::hypot(8.0, 8.0), 1e-9);
  EXPECT_TRUE(intersection_polylines(line({{20, 20}, {30, 30}}), sq).empty());
  EXPECT_NEAR(total_mm(difference_polylines(line({{20, 20}, {30, 30}}), sq)), std::hypot(10.0, 10.0), 1e-9);
}

TEST(PolylineClip, RandomWalksOverPolygonsWithHolesAgreeWithClipper) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    // A blob: union of squares, minus smaller squares (holes), slightly rotated by offsetting.
    ExPolygons blob;
    for (int k = 0; k < 6; ++k) blob = union_ex(blob, {square(20 * U(rng), 20 * U(rng), 4 + 8 * U(rng))});
    blob = offset_ex(blob, 0.7, ClipperLib::jtRound);
    for (int k = 0; k < 3; ++k) blob = difference_ex(blob, {square(20 * U(rng), 20 * U(rng), 1 + 3 * U(rng))});
    // Random walks of 0.2 mm steps, some on the 1 mm grid of the squares' corners.
    Paths lines;
    for (int l = 0; l < 40; ++l) {
      Path p;
      Vec2d v{-2 + 30 * U(rng), -2 + 30 * U(rng)};
      double a = 2 * kPi * U(rng);
      const bool grid = l % 4 == 0;
      for (int s = 0; s < 150; ++s) {
        p.push_back(to_point(grid ? Vec2d{std::round(v.x), std::round(v.y)} : v));
        a += 0.3 * (U(rng) - 0.5);
        v = v + Vec2d{std::cos(a), std::sin(a)} * (grid ? 1.0 : 0.2);
      }
      lines.push_back(p);
    }
    const double total = total_mm(lines);
    const Paths in = intersection_polylines(lines, blob), out = difference_polylines(lines, blob);
    EXPECT_NEAR(total_mm(in) + total_mm(out), total, 0.01) << "trial " << trial;
    // The smooth walks against Clipper; the walks on the grid (repeated points, segments
    // doubling back over each other) against sampling, where Clipper itself goes wrong
    // (it counted 9.9 mm inside for a walk with 1.1 mm inside).
    for (size_t l = 0; l < lines.size(); ++l) {
      const Paths one{lines[l]};
      const double mine = total_mm(intersection_polylines(one, blob));
      if (l % 4 != 0) {
        EXPECT_NEAR(mine, total_mm(clipper_clip(one, blob, ClipperLib::ctIntersection)), 0.01) << trial << "/" << l;
      } else if (trial < 6) {
        double sampled = 0;
        const Path& p = lines[l];
        for (size_t k = 0; k + 1 < p.size(); ++k) {
          const Vec2d a = to_vec(p[k]), b = to_vec(p[k + 1]);
          const int n = int(norm(b - a) / 0.004) + 1;
          for (int j = 0; j < n; ++j)
            if (contains(blob, to_point(a + (b - a) * ((j + 0.5) / n)))) sampled += norm(b - a) / n;
        }
        EXPECT_NEAR(mine, sampled, 0.01) << trial << "/" << l;
      }
    }
    // Every kept segment lies inside (its midpoint; the boundary counts as inside).
    for (const auto& p : in)
      for (size_t k = 0; k + 1 < p.size(); ++k) {
        if (dist2(p[k], p[k + 1]) < 25.0) continue;  // a few um: the rounding of a crossing decides
        const Point m{(p[k].X + p[k + 1].X) / 2, (p[k].Y + p[k + 1].Y) / 2};
        EXPECT_TRUE(contains(blob, m)) << "trial " << trial;
      }
  }
}
