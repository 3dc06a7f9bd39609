// The external infill margin (PrusaSlicer's EXTERNAL_INFILL_MARGIN): exposed
// tops and bottoms grow into the sparse area of their layer, clipped to its
// fill area, and the grown skins are propagated top_layers / bottom_layers deep.
#include <gtest/gtest.h>

#include <algorithm>

#include "curvy/print/object_print.hpp"
#include "print_test_util.hpp"

namespace curvy::test {
namespace {

constexpr double kH = 0.2;

// x extent (mm) of the points of the paths.
std::pair<double, double> x_range(const std::vector<const ExtrusionPath*>& paths) {
  double lo = 1e300, hi = -1e300;
  for (const auto* p : paths)
    for (const auto& q : p->points) {
      lo = std::min(lo, geo::unscaled(q.X));
      hi = std::max(hi, geo::unscaled(q.X));
    }
  return {lo, hi};
}

// The skin roles of a layer (solid, top or bridge infill).
std::vector<const ExtrusionPath*> skins(const LayerToolpaths& l) {
  auto out = paths_with(l, ExtrusionRole::SolidInfill);
  for (auto r : {ExtrusionRole::TopSolidInfill, ExtrusionRole::BridgeInfill})
    for (const auto* p : paths_with(l, r)) out.push_back(p);
  return out;
}

// A 40 x 20 box of 30 layers with a step on its left half (x < 20) for 15 more:
// layer 29's top is exposed on x > 20.
std::vector<LayerToolpaths> step_toolpaths(double margin_mm) {
  const auto layers = make_layers(45, [](size_t i) {
    return i < 30 ? geo::ExPolygons{rect(0, 0, 40, 20)} : geo::ExPolygons{rect(0, 0, 20, 20)};
  });
  PrintOptions opt;
  opt.external_infill_margin_mm = margin_mm;
  return generate_object_toolpaths(layers, opt);
}

TEST(SkinMargin, TopSkinUnderAStepGrowsByTheMarginIntoTheSparseArea) {
  const auto with = step_toolpaths(3.0), without = step_toolpaths(0.0);
  const double fill_edge = 40 - (0.225 + 1.5 * spacing(0.45, kH) - 0.25 * spacing(0.45, kH));
  for (size_t i : {27u, 28u, 29u}) {
    // Without the margin the skin starts where the step ends (x = 20).
    const auto [lo0, hi0] = x_range(skins(without[i]));
    EXPECT_NEAR(lo0, 20, 0.5) << "layer " << i;
    // With it, 3 mm further under the step, and still inside the fill area on the right.
    const auto [lo, hi] = x_range(skins(with[i]));
    EXPECT_NEAR(lo, 17, 0.5) << "layer " << i;
    EXPECT_LE(hi, fill_edge + 1e-3) << "layer " << i;
    EXPECT_NEAR(hi, hi0, 0.5) << "layer " << i;
    // The rest of the box under the step stays sparse.
    const auto sparse = paths_with(with[i], ExtrusionRole::InternalInfill);
    ASSERT_FALSE(sparse.empty()) << "layer " << i;
    EXPECT_LE(x_range(sparse).second, 17 + 0.5) << "layer " << i;
  }
  // On the exposed layer itself the grown part is top skin (as in PrusaSlicer).
  EXPECT_NEAR(x_range(paths_with(with[29], ExtrusionRole::TopSolidInfill)).first, 17, 0.5);
  // Deeper than top_layers: no skin.
  EXPECT_TRUE(skins(with[26]).empty());
  // Above the step the layers are as before: skins only on the step's last three.
  for (size_t i = 30; i < 42; ++i) EXPECT_TRUE(skins(with[i]).empty()) << "layer " << i;
}

TEST(SkinMargin, BottomSkinOverAnOverhangGrowsOverTheSupportedPart) {
  // A 20 mm post (x in [10, 30]) for 50 layers, then a 40 mm bar: the overhangs
  // bridge, and the bottom skins reach 3 mm over the post.
  const auto layers = make_layers(70, [](size_t i) {
    return i < 50 ? geo::ExPolygons{rect(10, 0, 30, 20)} : geo::ExPolygons{rect(0, 0, 40, 20)};
  });
  const auto tp = generate_object_toolpaths(layers, PrintOptions{});
  for (size_t i : {50u, 51u, 52u}) {
    const auto sparse = paths_with(tp[i], ExtrusionRole::InternalInfill);
    ASSERT_FALSE(sparse.empty()) << "layer " << i;
    // Sparse lines (2 mm pitch) only between the margins.
    const auto [lo, hi] = x_range(sparse);
    EXPECT_GE(lo, 13 - 0.1) << "layer " << i;
    EXPECT_LE(hi, 27 + 0.1) << "layer " << i;
    // Skins up to the margins and not beyond.
    double left_max = -1e300, right_min = 1e300;
    for (const auto* p : skins(tp[i]))
      for (const auto& q : p->points) {
        const double x = geo::unscaled(q.X);
        EXPECT_FALSE(x > 13.5 && x < 26.5) << "layer " << i << " skin at x=" << x;
        if (x < 20) left_max = std::max(left_max, x);
        else right_min = std::min(right_min, x);
      }
    EXPECT_NEAR(left_max, 13, 0.5) << "layer " << i;
    EXPECT_NEAR(right_min, 27, 0.5) << "layer " << i;
  }
  // Bridges stay over air: the margin over the post is solid infill.
  for (const auto* p : paths_with(tp[50], ExtrusionRole::BridgeInfill))
    for (const auto& q : p->points) {
      const double x = geo::unscaled(q.X);
      EXPECT_TRUE(x < 10 + 0.3 || x > 30 - 0.3) << "bridge point over the post at x=" << x;
    }
  // The margin of layer 50 reaches layers 50..52 only.
  EXPECT_TRUE(paths_with(tp[53], ExtrusionRole::SolidInfill).empty());
}

TEST(SkinMargin, NarrowSolidShellsGrowByThreeSolidWidths) {
  // The step ends 2 mm short of the box's right side: layer 29's exposed top is a
  // strip about 1.1 mm wide inside the fill area; the shells under it are grown.
  const auto layers = make_layers(45, [](size_t i) {
    return i < 30 ? geo::ExPolygons{rect(0, 0, 40, 20)} : geo::ExPolygons{rect(0, 0, 38, 20)};
  });
  PrintOptions grown, plain;
  grown.external_infill_margin_mm = plain.external_infill_margin_mm = 0;
  plain.narrow_solid_growth_widths = 0;
  const auto tg = generate_object_toolpaths(layers, grown), tp = generate_object_toolpaths(layers, plain);
  for (size_t i : {27u, 28u}) {
    const auto g = paths_with(tg[i], ExtrusionRole::SolidInfill);
    ASSERT_FALSE(g.empty()) << "layer " << i;
    EXPECT_NEAR(x_range(g).first, 38 - 3 * 0.45, 0.5) << "layer " << i;
    // Without the growth the strip is only about 1 mm wide.
    const auto p = paths_with(tp[i], ExtrusionRole::SolidInfill);
    if (!p.empty()) {
      EXPECT_GT(x_range(p).first, 37.5) << "layer " << i;
    }
  }
}

TEST(SkinMargin, ZeroMarginAndNoTopLayersChangeNothingElse) {
  // A plain box has no exposure except its first and last layers: the margin changes nothing.
  const auto layers = make_layers(20, [](size_t) { return geo::ExPolygons{rect(0, 0, 20, 20)}; });
  PrintOptions a, b;
  b.external_infill_margin_mm = 0;
  const auto ta = generate_object_toolpaths(layers, a), tb = generate_object_toolpaths(layers, b);
  for (size_t i = 0; i < layers.size(); ++i)
    for (auto r : {ExtrusionRole::InternalInfill, ExtrusionRole::SolidInfill, ExtrusionRole::TopSolidInfill}) {
      double la = 0, lb = 0;
      for (const auto* p : paths_with(ta[i], r)) la += p->length_mm();
      for (const auto* p : paths_with(tb[i], r)) lb += p->length_mm();
      EXPECT_NEAR(la, lb, 1e-6 + 1e-3 * lb) << "layer " << i << " " << role_name(r);
    }
  // No top layers: the margin adds no top skin.
  PrintOptions c;
  c.top_layers = 0;
  const auto tc = generate_object_toolpaths(layers, c);
  EXPECT_TRUE(paths_with(tc.back(), ExtrusionRole::TopSolidInfill).empty());
}

}  // namespace
}  // namespace curvy::test
