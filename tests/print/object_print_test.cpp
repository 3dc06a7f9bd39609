// Toolpaths of hand-made slices: perimeters, top/bottom skins, sparse infill,
// bridges, small islands, islands as groups, holes, first layer, skirt.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "curvy/print/object_print.hpp"
#include "print_test_util.hpp"

namespace curvy::test {
namespace {

constexpr double kH = 0.2;

std::vector<LayerToolpaths> box_toolpaths(const PrintOptions& opt = {}) {
  const auto layers = make_layers(30, [](size_t) { return geo::ExPolygons{rect(0, 0, 20, 20)}; });
  return generate_object_toolpaths(layers, opt);
}

bool is_infill(ExtrusionRole r) {
  return r == ExtrusionRole::InternalInfill || r == ExtrusionRole::SolidInfill ||
         r == ExtrusionRole::TopSolidInfill || r == ExtrusionRole::BridgeInfill;
}

// Directions (deg in [0,180)) of segments longer than min_len_mm.
std::vector<double> long_segment_angles(const std::vector<const ExtrusionPath*>& paths, double min_len_mm) {
  std::vector<double> out;
  for (const auto* p : paths)
    for (size_t i = 1; i < p->points.size(); ++i) {
      const Vec2d a = geo::to_vec(p->points[i - 1]), b = geo::to_vec(p->points[i]);
      if (std::hypot(b.x - a.x, b.y - a.y) < min_len_mm) continue;
      double ang = std::atan2(b.y - a.y, b.x - a.x) * 180 / M_PI;
      if (ang < 0) ang += 180;
      if (ang >= 179.5) ang -= 180;
      out.push_back(ang);
    }
  return out;
}

TEST(ObjectPrint, BoxHasTwoClosedPerimeterLoopsPerLayer) {
  const auto tp = box_toolpaths();
  ASSERT_EQ(tp.size(), 30u);
  const double s = spacing(0.45, kH);
  for (const auto& l : tp) {
    const auto ext = paths_with(l, ExtrusionRole::ExternalPerimeter);
    const auto per = paths_with(l, ExtrusionRole::Perimeter);
    ASSERT_EQ(ext.size(), 1u) << "layer " << l.index;
    ASSERT_EQ(per.size(), 1u) << "layer " << l.index;
    EXPECT_TRUE(ext[0]->closed && per[0]->closed);
    const geo::BBox2 be = geo::bbox(ext[0]->points), bp = geo::bbox(per[0]->points);
    EXPECT_NEAR(geo::unscaled(be.min_x), 0.225, 0.002);
    EXPECT_NEAR(geo::unscaled(be.max_y), 20 - 0.225, 0.002);
    EXPECT_NEAR(geo::unscaled(bp.min_x), 0.225 + s, 0.002);
    EXPECT_NEAR(geo::unscaled(bp.max_x), 20 - 0.225 - s, 0.002);
    // Inner first, external last (PrusaSlicer's default order).
    const auto& paths = l.groups.at(0).paths;
    EXPECT_EQ(paths.at(0).role, ExtrusionRole::Perimeter);
    EXPECT_EQ(paths.at(1).role, ExtrusionRole::ExternalPerimeter);
    EXPECT_NEAR(paths[0].height_mm, kH, 1e-9);
  }
}

TEST(ObjectPrint, BoxBottomAndTopLayersAreFullySolid) {
  const auto tp = box_toolpaths();
  const double s = spacing(0.45, kH);
  // Infill region: inside the inner loop by s/2, grown by 25% of s.
  const double side = 20 - 2 * (0.225 + s + s / 2 - 0.25 * s);
  for (size_t i : {0u, 1u, 2u, 27u, 28u, 29u}) {
    const auto& l = tp[i];
    EXPECT_TRUE(paths_with(l, ExtrusionRole::InternalInfill).empty()) << "layer " << i;
    const ExtrusionRole role = i == 29 ? ExtrusionRole::TopSolidInfill : ExtrusionRole::SolidInfill;
    const double pitch = i == 29 ? spacing(0.40, kH) : s;
    double covered = 0;
    for (const auto* p : paths_with(l, role)) covered += p->length_mm() * pitch;
    EXPECT_NEAR(covered / (side * side), 1.0, 0.05) << "layer " << i;
    EXPECT_TRUE(paths_with(l, ExtrusionRole::BridgeInfill).empty());
  }
  EXPECT_TRUE(paths_with(tp[28], ExtrusionRole::TopSolidInfill).empty());
}

TEST(ObjectPrint, BoxMiddleLayersAreSparseWithAlternatingDirection) {
  const auto tp = box_toolpaths();
  const double pitch = spacing(0.45, kH) / 0.2;  // 2.04 mm
  double prev_angle = -1;
  for (size_t i = 3; i < 27; ++i) {
    const auto& l = tp[i];
    EXPECT_TRUE(paths_with(l, ExtrusionRole::SolidInfill).empty()) << "layer " << i;
    const auto sparse = paths_with(l, ExtrusionRole::InternalInfill);
    ASSERT_FALSE(sparse.empty()) << "layer " << i;
    const auto angles = long_segment_angles(sparse, 5.0);
    ASSERT_GE(angles.size(), 7u);
    for (double a : angles) EXPECT_NEAR(a, angles[0], 0.5);
    if (prev_angle >= 0) {
      EXPECT_NEAR(std::abs(angles[0] - prev_angle), 90, 0.5) << "layer " << i;
    }
    prev_angle = angles[0];
    // Offsets of the lines across their direction are a multiple of the pitch from the origin.
    const double a = angles[0] * M_PI / 180;
    std::vector<double> offs;
    for (const auto* p : sparse)
      for (size_t k = 1; k < p->points.size(); ++k) {
        const Vec2d u = geo::to_vec(p->points[k - 1]), v = geo::to_vec(p->points[k]);
        if (std::hypot(v.x - u.x, v.y - u.y) < 5) continue;
        offs.push_back(-std::sin(a) * u.x + std::cos(a) * u.y);
      }
    std::sort(offs.begin(), offs.end());
    for (size_t k = 1; k < offs.size(); ++k) EXPECT_NEAR(offs[k] - offs[k - 1], pitch, 0.01);
    for (double o : offs) EXPECT_NEAR(std::remainder(o, pitch), 0, 0.01);
    // Connected into zigzags: far fewer paths than lines.
    EXPECT_LE(sparse.size(), 2u) << "layer " << i;
  }
}

TEST(ObjectPrint, AllPointsInsideTheSliceWithinHalfAWidth) {
  const auto tp = box_toolpaths();
  for (const auto& l : tp)
    for (const auto& g : l.groups)
      for (const auto& p : g.paths)
        for (const auto& q : p.points) {
          const Vec2d v = geo::to_vec(q);
          const double tol = p.width_mm / 2 - 1e-3;  // the bead's edge stays inside
          ASSERT_TRUE(v.x >= tol && v.x <= 20 - tol && v.y >= tol && v.y <= 20 - tol)
              << "layer " << l.index << " role " << role_name(p.role) << " at " << v.x << "," << v.y;
        }
}

TEST(ObjectPrint, TShapeBridgesOnlyTheOverhangOfTheFirstBarLayer) {
  // Post 10x10 at x in [15,25] for 100 layers, then a 40x10 bar for 25 layers.
  const auto layers = make_layers(125, [](size_t i) {
    return i < 100 ? geo::ExPolygons{rect(15, 0, 25, 10)} : geo::ExPolygons{rect(0, 0, 40, 10)};
  });
  // Without the skin margin, so the 10 mm post keeps sparse infill above it
  // (the margin is tested in skin_margin_test.cpp).
  PrintOptions opt;
  opt.external_infill_margin_mm = 0;
  const auto tp = generate_object_toolpaths(layers, opt);
  for (size_t i = 0; i < tp.size(); ++i) {
    const auto bridges = paths_with(tp[i], ExtrusionRole::BridgeInfill);
    if (i != 100) {
      EXPECT_TRUE(bridges.empty()) << "layer " << i;
      continue;
    }
    ASSERT_FALSE(bridges.empty());
    double len = 0;
    for (const auto* p : bridges) {
      len += p->length_mm();
      for (const auto& q : p->points) {
        const double x = geo::unscaled(q.X);
        EXPECT_TRUE(x < 15 + 0.3 || x > 25 - 0.3) << "bridge point over the post at x=" << x;
      }
    }
    // Lines across the shortest span (the 10 mm width, along y).
    for (double a : long_segment_angles(bridges, 3.0)) EXPECT_NEAR(a, 90, 0.5);
    // The two overhangs (about 15 x 8.5 mm each) are covered at the solid pitch.
    EXPECT_GT(len * spacing(0.45, kH), 2 * 13.0 * 8.0);
    // Over the post the bar is supported: sparse there.
    EXPECT_FALSE(paths_with(tp[i], ExtrusionRole::InternalInfill).empty());
  }
  // The next two layers are bottom skins over the overhangs (solid, not bridge).
  for (size_t i : {101u, 102u}) EXPECT_FALSE(paths_with(tp[i], ExtrusionRole::SolidInfill).empty());
}

TEST(ObjectPrint, SmallIslandGetsSolidInfill) {
  const auto layers = make_layers(20, [](size_t) { return geo::ExPolygons{rect(0, 0, 8, 8)}; });
  const auto tp = generate_object_toolpaths(layers, PrintOptions{});
  for (size_t i = 3; i < 17; ++i) {
    EXPECT_TRUE(paths_with(tp[i], ExtrusionRole::InternalInfill).empty()) << "layer " << i;
    EXPECT_FALSE(paths_with(tp[i], ExtrusionRole::SolidInfill).empty()) << "layer " << i;
  }
}

TEST(ObjectPrint, TwoIslandsGiveTwoGroups) {
  const auto layers = make_layers(10, [](size_t) {
    return geo::ExPolygons{rect(0, 0, 15, 15), rect(30, 0, 45, 15)};
  });
  const auto tp = generate_object_toolpaths(layers, PrintOptions{});
  for (const auto& l : tp) {
    ASSERT_EQ(l.groups.size(), 2u);
    for (const auto& g : l.groups) {
      ASSERT_FALSE(g.travel_area.empty());
      // Each group's paths stay on its own island.
      const double x0 = geo::unscaled(geo::bbox(g.travel_area).min_x);
      for (const auto& p : g.paths)
        for (const auto& q : p.points) EXPECT_NEAR(geo::unscaled(q.X), x0 + 7.3, 7.6);
    }
  }
  // The island nearest the bed origin is printed first.
  EXPECT_LT(geo::bbox(tp[5].groups[0].travel_area).min_x, geo::bbox(tp[5].groups[1].travel_area).min_x);
}

TEST(ObjectPrint, HoleGetsItsOwnPerimeterLoops) {
  const auto layers = make_layers(10, [](size_t) {
    return geo::ExPolygons{rect_with_hole(0, 0, 30, 30, 10, 10, 20, 20)};
  });
  const auto tp = generate_object_toolpaths(layers, PrintOptions{});
  const double s = spacing(0.45, kH);
  for (const auto& l : tp) {
    const auto ext = paths_with(l, ExtrusionRole::ExternalPerimeter);
    const auto per = paths_with(l, ExtrusionRole::Perimeter);
    ASSERT_EQ(ext.size(), 2u);
    ASSERT_EQ(per.size(), 2u);
    int hole_ext = 0, hole_per = 0;
    for (const auto* p : ext)
      if (geo::unscaled(geo::bbox(p->points).min_x) > 9) {
        ++hole_ext;
        EXPECT_NEAR(geo::unscaled(geo::bbox(p->points).min_x), 10 - 0.225, 0.002);
      }
    for (const auto* p : per)
      if (geo::unscaled(geo::bbox(p->points).min_x) > 9) {
        ++hole_per;
        EXPECT_NEAR(geo::unscaled(geo::bbox(p->points).min_x), 10 - 0.225 - s, 0.002);
      }
    EXPECT_EQ(hole_ext, 1);
    EXPECT_EQ(hole_per, 1);
    // No infill inside the hole.
    for (const auto& g : l.groups)
      for (const auto& p : g.paths)
        for (const auto& q : p.points) {
          const Vec2d v = geo::to_vec(q);
          EXPECT_FALSE(v.x > 10 && v.x < 20 && v.y > 10 && v.y < 20);
        }
  }
}

TEST(ObjectPrint, FirstLayerUsesFirstLayerSpeedAndWidth) {
  PrintOptions opt;
  opt.first_layer_width_mm = 0.5;
  const auto tp = box_toolpaths(opt);
  for (const auto& g : tp[0].groups)
    for (const auto& p : g.paths) {
      EXPECT_DOUBLE_EQ(p.speed_mm_s, opt.first_layer_speed);
      EXPECT_DOUBLE_EQ(p.width_mm, 0.5);
    }
  const auto ext0 = paths_with(tp[0], ExtrusionRole::ExternalPerimeter);
  ASSERT_EQ(ext0.size(), 1u);
  EXPECT_NEAR(geo::unscaled(geo::bbox(ext0[0]->points).min_x), 0.25, 0.002);
  for (const auto* p : paths_with(tp[1], ExtrusionRole::ExternalPerimeter))
    EXPECT_DOUBLE_EQ(p->speed_mm_s, opt.external_perimeter_speed);
  for (const auto* p : paths_with(tp[1], ExtrusionRole::Perimeter))
    EXPECT_DOUBLE_EQ(p->speed_mm_s, opt.perimeter_speed);
  for (const auto* p : paths_with(tp[5], ExtrusionRole::InternalInfill))
    EXPECT_DOUBLE_EQ(p->speed_mm_s, opt.infill_speed);
}

TEST(ObjectPrint, SkirtLoopsComeFirstOnTheFirstLayers) {
  PrintOptions opt;
  opt.skirt_loops = 2;
  opt.skirt_height_layers = 2;
  const auto tp = box_toolpaths(opt);
  for (size_t i = 0; i < 3; ++i) {
    const auto sk = paths_with(tp[i], ExtrusionRole::Skirt);
    if (i == 2) {
      EXPECT_TRUE(sk.empty());
      continue;
    }
    ASSERT_EQ(sk.size(), 2u);
    EXPECT_EQ(tp[i].groups.front().paths.front().role, ExtrusionRole::Skirt);
    for (const auto* p : sk) {
      EXPECT_TRUE(p->closed);
      for (const auto& q : p->points) {
        const Vec2d v = geo::to_vec(q);
        const double dx = std::max({0.0, -v.x, v.x - 20}), dy = std::max({0.0, -v.y, v.y - 20});
        EXPECT_GE(std::hypot(dx, dy), opt.skirt_distance_mm);
      }
    }
  }
}

TEST(ObjectPrint, ProgressIsReportedAndCancellationStops) {
  const auto layers = make_layers(30, [](size_t) { return geo::ExPolygons{rect(0, 0, 20, 20)}; });
  double last = -1;
  bool monotone = true;
  Progress pr;
  pr.report = [&](std::string_view stage, double f) {
    EXPECT_EQ(stage, "toolpaths");
    monotone = monotone && f >= last - 1e-12;
    last = f;
  };
  generate_object_toolpaths(layers, PrintOptions{}, pr);
  EXPECT_TRUE(monotone);
  EXPECT_DOUBLE_EQ(last, 1.0);
  CancelToken token;
  token.cancel();
  Progress cancelled;
  cancelled.cancel = &token;
  EXPECT_THROW(generate_object_toolpaths(layers, PrintOptions{}, cancelled), Cancelled);
}

// Random rectangles and L shapes: perimeter loops are one spacing apart (no
// overlap beyond the flow model), infill ends do not run into the inner loop.
TEST(ObjectPrint, RandomShapesKeepLoopSpacing) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> size(6, 40);
  const double s = spacing(0.45, kH);
  for (int trial = 0; trial < 12; ++trial) {
    const double a = size(rng), b = size(rng);
    geo::ExPolygons shape{rect(0, 0, a, b)};
    if (trial % 2 == 1) {  // L: cut the top-right quadrant away
      shape = geo::difference_ex(shape, {rect(a / 2, b / 2, a + 1, b + 1)});
    }
    const auto layers = make_layers(8, [&](size_t) { return shape; });
    const auto tp = generate_object_toolpaths(layers, PrintOptions{});
    const auto& l = tp[5];
    const auto ext = paths_with(l, ExtrusionRole::ExternalPerimeter);
    const auto per = paths_with(l, ExtrusionRole::Perimeter);
    ASSERT_EQ(ext.size(), 1u) << "trial " << trial;
    ASSERT_EQ(per.size(), 1u) << "trial " << trial;
    std::vector<double> d;
    for (const auto& q : per[0]->points) d.push_back(distance_to_ring_mm(q, ext[0]->points));
    for (double x : d) EXPECT_GE(x, s - 0.005) << "trial " << trial;
    std::sort(d.begin(), d.end());
    EXPECT_NEAR(d[d.size() / 2], s, 0.005) << "trial " << trial;
    // Infill centrelines stay at least 3/4 of a spacing from the inner loop's centreline.
    for (const auto& g : l.groups)
      for (const auto& p : g.paths) {
        if (!is_infill(p.role)) continue;
        for (const auto& q : p.points)
          EXPECT_GE(distance_to_ring_mm(q, per[0]->points), 0.75 * s - 0.03) << "trial " << trial;
      }
  }
}

}  // namespace
}  // namespace curvy::test
