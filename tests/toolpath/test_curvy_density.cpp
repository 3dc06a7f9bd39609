// Density follows Q (Ulu et al., arXiv:2102.10013, Sec. 3.4.2, density.hpp): a flat overhang whose
// underside has Q = 1 on one half and Q = 0 on the other gets lines about d_min
// apart under the first half and about d_max apart under the second.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/pipeline/options.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/slicing/slicer.hpp"
#include "curvy/support/support_regions.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"
#include "curvy_test_util.hpp"
#include "test_support.hpp"

#include <cstdlib>
#include "curvy/toolpath/debug_pictures.hpp"
using namespace curvy;
using namespace curvy::curvy_test;

namespace {

struct Spacing {
  double median = 0;
  size_t samples = 0;
  double mean_D = 0;
};

// Median distance from samples on one line to the nearest other line, for the
// samples on the given side of x = 20 that are more than `margin` inside the
// line domain: the transition width plus d_max/2, i.e. inside O^i, where the
// field is d and neighbouring lines run parallel (in the band they run across
// the outline, and the distance from a line's end to the line it meets there
// is d_test, not the spacing).
Spacing spacing_on_side(const CurvyLayerDebug& d, const std::vector<Polyline>& lines, const geo::ExPolygons& inner,
                        bool left, double d_max, double margin) {
  const LineIndex idx(lines, 1.0), boundary(rings_of(inner), 1.0);
  std::vector<double> gaps;
  for (size_t a = 0; a < lines.size(); ++a)
    for (const Vec2d& q : resample(lines[a], 0.5)) {
      if ((q.x < 20) != left) continue;
      if (!geo::contains(inner, geo::to_point(q)) || boundary.nearest(q, margin) < margin) continue;
      gaps.push_back(std::min(3 * d_max, idx.nearest(q, 3 * d_max, int(a))));
    }
  Spacing s;
  s.samples = gaps.size();
  s.median = quantile(gaps, 0.5);
  double sum = 0;
  size_t n = 0;
  const auto m = geo::rasterize(d.grid, inner);
  for (size_t i = 0; i < d.grid.size(); ++i)
    if (m[i] && (d.grid.center(i).x < 20) == left) { sum += d.D[i]; ++n; }
  s.mean_D = n ? sum / double(n) : 0;
  return s;
}

}  // namespace

// The T of the support tests with its 40 x 10 x 5 bar split in two shells at
// x = 20: Q = 1 on every vertex of the left half (x < 20), 0 on the right half
// and the post. The support under the left arm (x < 15) carries Q = 1, the one
// under the right arm (x > 25) Q = 0. Checked on the top support layer (where
// D comes from Q) and half way down (where the lines are carried over from above).
TEST(CurvyDensity, SpacingFollowsQ) {
  using curvy::test::make_box;
  const TriangleMesh mesh = curvy::test::merge(
      {make_box(10, 10, 20, {15, 0, 0}), make_box(20, 10, 5, {0, 0, 20}), make_box(20, 10, 5, {20, 0, 20})});
  std::vector<float> Q(mesh.vertices.size(), 0.f);
  for (size_t v = 8; v < 16; ++v) Q[v] = 1.f;  // the left half of the bar

  Settings s;
  s.support.mode = SupportMode::Curvy;
  const auto layers = slice_mesh(mesh, slice_options(s)).layers;
  auto toolpaths = generate_object_toolpaths(layers, print_options(s));
  const SupportResult support = generate_support_regions(layers, support_options(s));
  size_t top = 0;
  for (size_t i = 0; i < support.layers.size(); ++i)
    if (!support.layers[i].E.empty()) top = i;
  ASSERT_GT(top, 10u) << "the bar's underside is carried";
  CurvyOptions co = curvy_options(s);
  co.debug_layers = {top, top / 2};
  std::vector<CurvyLayerDebug> debug;
  add_curvy_support(toolpaths, support, mesh, Q, co, {}, &debug);
  ASSERT_EQ(debug.size(), 2u);
  const double d_max = co.print.d_max_mm, d_min = co.d_min_ratio * d_max;
  for (const auto& d : debug) {
    if (std::getenv("CURVY_TEST_PICTURES")) write_curvy_debug_png(d, "/tmp/density_" + std::to_string(d.index) + ".png");
    const auto inner = geo::offset_ex(d.S, -co.print.width_mm / 2);
    const auto& lines = d.printed_lines;
    const double margin = co.transition_width_mm + d_max / 2;
    const Spacing dense = spacing_on_side(d, lines, inner, true, d_max, margin);
    const Spacing sparse = spacing_on_side(d, lines, inner, false, d_max, margin);
    const std::string what = d.index == top ? "top support layer " + std::to_string(d.index)
                                            : "carried-over layer " + std::to_string(d.index);
    ASSERT_GT(dense.samples, 20u) << what;
    ASSERT_GT(sparse.samples, 20u) << what;
    if (d.index == top) {
      EXPECT_GT(dense.mean_D, 0.9) << what << ": D under the Q = 1 half";
      EXPECT_LT(sparse.mean_D, 0.1) << what << ": D under the Q = 0 half";
    }
    EXPECT_NEAR(dense.median / d_min, 1.0, 0.2) << what << ": spacing under Q = 1 " << dense.median << " mm, d_min " << d_min;
    EXPECT_NEAR(sparse.median / d_max, 1.0, 0.2) << what << ": spacing under Q = 0 " << sparse.median << " mm, d_max " << d_max;
    const double ratio = dense.median / sparse.median;
    EXPECT_GE(ratio, 0.2) << what;
    EXPECT_LE(ratio, 0.55) << what << ": spacing ratio dense / sparse " << ratio;
  }
}
