// The pattern's grid rasterizer against point-in-polygon, on polygons whose vertices
// lie exactly on the rows' centres (where rounding once dropped whole rows).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "curvy/geometry/raster_grid.hpp"

using namespace curvy;

TEST(Raster, RowsThroughVerticesAreFilledLikePointInPolygon) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    geo::RasterGrid g;
    g.cell = 0.2;
    g.x0 = std::round((90 + 30 * U(rng)) * 1000) / 1000;  // micrometre origins, as the slices give
    g.y0 = std::round((90 + 30 * U(rng)) * 1000) / 1000;
    g.nx = 40;
    g.ny = 20;
    // A convex polygon around the grid's middle whose vertices sit on row centres.
    const double cx = g.x0 + 4, cy = g.y0 + 2;
    geo::ExPolygon e;
    const int n = 6 + int(6 * U(rng));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * (k + 0.3 * U(rng)) / n;
      const int row = int(std::floor((cy + 1.6 * std::sin(a) - g.y0) / g.cell));
      e.contour.push_back(geo::to_point({cx + 3.5 * std::cos(a), g.y0 + (row + 0.5) * g.cell}));
    }
    if (geo::area_mm2(e.contour) < 0) std::reverse(e.contour.begin(), e.contour.end());
    const auto mask = geo::rasterize(g, {e});
    const auto labels = geo::rasterize_labels(g, {e});
    for (size_t i = 0; i < g.size(); ++i) {
      const geo::Point c = geo::to_point(g.center(i));
      // Centres within a micrometre of an edge may go either way.
      bool near_edge = false;
      for (size_t k = 0; k < e.contour.size(); ++k) {
        const Vec2d a = geo::to_vec(e.contour[k]), b = geo::to_vec(e.contour[(k + 1) % e.contour.size()]);
        const Vec2d p = g.center(i), ab = b - a;
        const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
        if (norm(p - (a + ab * t)) < 0.002) near_edge = true;
      }
      if (near_edge) continue;
      const bool in = geo::contains(geo::ExPolygons{e}, c);
      EXPECT_EQ(bool(mask[i]), in) << "trial " << trial << " cell " << i;
      EXPECT_EQ(labels[i] == 0, in) << "trial " << trial << " cell " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
}
