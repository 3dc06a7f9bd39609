// The baseline zigzag on hand-made support regions: pitch, direction, stacking
// from layer to layer, staying inside S^i, roles, and placement in the layer.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "curvy/toolpath/zigzag.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

geo::ExPolygons rect(double x0, double y0, double x1, double y1) {
  geo::Path p{geo::to_point({x0, y0}), geo::to_point({x1, y0}), geo::to_point({x1, y1}), geo::to_point({x0, y1})};
  return geo::union_ex(geo::Paths{p});
}

SupportLayer layer_with(const geo::ExPolygons& S, size_t index = 5) {
  SupportLayer l;
  l.index = index;
  l.print_z = 0.2 * double(index + 1);
  l.height_mm = 0.2;
  l.S = S;
  return l;
}

// Segments (rounded to micrometres) of every path with the given role.
std::set<std::pair<std::pair<long long, long long>, std::pair<long long, long long>>> segments(
    const std::vector<PathGroup>& groups, ExtrusionRole role) {
  std::set<std::pair<std::pair<long long, long long>, std::pair<long long, long long>>> out;
  for (const auto& g : groups)
    for (const auto& p : g.paths) {
      if (p.role != role) continue;
      for (size_t i = 0; i + 1 < p.points.size(); ++i) {
        auto a = std::make_pair(p.points[i].X, p.points[i].Y), b = std::make_pair(p.points[i + 1].X, p.points[i + 1].Y);
        if (b < a) std::swap(a, b);
        out.insert({a, b});
      }
    }
  return out;
}

// y of the long segments along x (the lines themselves, not the connectors).
std::set<long long> line_ys(const std::vector<PathGroup>& groups, ExtrusionRole role, double min_len_mm) {
  std::set<long long> ys;
  for (const auto& [a, b] : segments(groups, role))
    if (a.second == b.second && geo::unscaled(std::llabs(b.first - a.first)) >= min_len_mm) ys.insert(a.second);
  return ys;
}

}  // namespace

TEST(Zigzag, LinesAtPitchInTheFixedDirection) {
  ZigzagOptions o;
  const auto groups = zigzag_support_layer(layer_with(rect(0.3, 0.3, 30.3, 20.3)), o);
  ASSERT_EQ(groups.size(), 1u);
  const auto ys = line_ys(groups, ExtrusionRole::SupportMaterial, 5.0);
  ASSERT_GE(ys.size(), 9u);  // 20 mm at 2 mm pitch (less a bead width) -> 10 lines
  for (const long long y : ys) EXPECT_EQ(y % geo::scaled(o.d_max_mm), 0) << "on the bed-origin grid";
  for (auto it = std::next(ys.begin()); it != ys.end(); ++it)
    EXPECT_EQ(*it - *std::prev(it), geo::scaled(o.d_max_mm));
  // One zigzag: lines joined along the boundary.
  size_t paths = 0;
  for (const auto& p : groups[0].paths) {
    ++paths;
    EXPECT_EQ(p.role, ExtrusionRole::SupportMaterial);
    EXPECT_FALSE(p.closed);
    EXPECT_DOUBLE_EQ(p.width_mm, o.width_mm);
    EXPECT_DOUBLE_EQ(p.speed_mm_s, o.speed_mm_s);
    EXPECT_DOUBLE_EQ(p.height_mm, 0.2);
  }
  EXPECT_EQ(paths, 1u);
}

TEST(Zigzag, StacksIdenticallyLayerToLayer) {
  // The same region on two layers gives the same lines; a larger one below
  // contains every line of the smaller one above (on the same grid).
  ZigzagOptions o;
  o.angle_deg = 30;
  const auto S = geo::difference_ex(rect(0, 0, 40, 25), rect(15, 5, 25, 15));
  const auto a = segments(zigzag_support_layer(layer_with(S, 7), o), ExtrusionRole::SupportMaterial);
  const auto b = segments(zigzag_support_layer(layer_with(S, 12), o), ExtrusionRole::SupportMaterial);
  EXPECT_EQ(a, b);
  ZigzagOptions flat;
  const auto up = zigzag_support_layer(layer_with(rect(0, 0, 20, 20), 9), flat);
  const auto down = zigzag_support_layer(layer_with(rect(0, 0, 40, 20), 8), flat);
  const auto yu = line_ys(up, ExtrusionRole::SupportMaterial, 5), yd = line_ys(down, ExtrusionRole::SupportMaterial, 5);
  for (const long long y : yu) EXPECT_TRUE(yd.count(y)) << "line y = " << geo::unscaled(y) << " not continued below";
}

TEST(Zigzag, StaysHalfAWidthInsideTheRegion) {
  ZigzagOptions o;
  const auto S = geo::difference_ex(rect(0, 0, 30, 30), rect(10, 10, 20, 20));
  const auto groups = zigzag_support_layer(layer_with(S), o);
  const auto inner = geo::offset_ex(S, -o.width_mm / 2 + 0.005);
  double total = 0;
  for (const auto& g : groups)
    for (const auto& p : g.paths) {
      total += p.length_mm();
      for (const auto& q : p.points) EXPECT_TRUE(geo::contains(inner, q)) << geo::unscaled(q.X) << ", " << geo::unscaled(q.Y);
    }
  // About area / pitch of lines, plus connectors.
  EXPECT_GT(total, 0.9 * geo::area_mm2(S) / o.d_max_mm);
  EXPECT_LT(total, 1.6 * geo::area_mm2(S) / o.d_max_mm);
}

TEST(Zigzag, OneGroupPerIslandWithItsTravelArea) {
  const auto S = geo::union_ex(rect(0, 0, 10, 10), rect(20, 0, 30, 10));
  const auto groups = zigzag_support_layer(layer_with(S), ZigzagOptions{});
  ASSERT_EQ(groups.size(), 2u);
  for (const auto& g : groups) {
    ASSERT_EQ(g.travel_area.size(), 1u);
    EXPECT_NEAR(geo::area_mm2(g.travel_area), 100, 1e-6);
    for (const auto& p : g.paths)
      for (const auto& q : p.points) EXPECT_TRUE(geo::contains(g.travel_area, q));
  }
}

TEST(Zigzag, InterfaceIsDenseAndAcross) {
  ZigzagOptions o;
  o.interface_density = 0.5;  // pitch 0.8 mm
  auto l = layer_with(rect(0, 0, 20, 20));
  l.interface = rect(0, 0, 10, 20);
  const auto groups = zigzag_support_layer(l, o);
  // Interface lines run along y (perpendicular to the base's x), 0.8 mm apart.
  std::set<long long> xs;
  for (const auto& [a, b] : segments(groups, ExtrusionRole::SupportMaterialInterface))
    if (a.first == b.first && geo::unscaled(b.second - a.second) > 5) {
      xs.insert(a.first);
      EXPECT_LE(geo::unscaled(a.first), 10.0 + 1e-3);
    }
  ASSERT_GE(xs.size(), 10u);
  for (auto it = std::next(xs.begin()); it != xs.end(); ++it) EXPECT_EQ(*it - *std::prev(it), geo::scaled(0.8));
  // The base fills the rest only.
  for (const auto& [a, b] : segments(groups, ExtrusionRole::SupportMaterial))
    EXPECT_GE(geo::unscaled(std::min(a.first, b.first)), 10.0 - 1e-3);
}

TEST(Zigzag, FirstLayerSpeedCap) {
  ZigzagOptions o;
  o.speed_mm_s = 80;
  o.first_layer_speed_mm_s = 20;
  for (const auto& g : zigzag_support_layer(layer_with(rect(0, 0, 10, 10), 0), o))
    for (const auto& p : g.paths) EXPECT_DOUBLE_EQ(p.speed_mm_s, 20);
}

TEST(Zigzag, AddedBeforeTheObjectAfterTheSkirt) {
  std::vector<LayerToolpaths> layers(2);
  for (size_t i = 0; i < 2; ++i) {
    layers[i].index = i;
    PathGroup skirt, obj;
    skirt.paths.push_back(ExtrusionPath{ExtrusionRole::Skirt, {{0, 0}, {1000, 0}}, false});
    obj.paths.push_back(ExtrusionPath{ExtrusionRole::ExternalPerimeter, {{0, 0}, {1000, 0}}, true});
    if (i == 0) layers[i].groups.push_back(skirt);
    layers[i].groups.push_back(obj);
  }
  SupportResult r;
  r.layers = {layer_with(rect(0, 0, 10, 10), 0), layer_with(rect(0, 0, 10, 10), 1)};
  add_zigzag_support(layers, r, ZigzagOptions{});
  ASSERT_EQ(layers[0].groups.size(), 3u);
  EXPECT_EQ(layers[0].groups[0].paths[0].role, ExtrusionRole::Skirt);
  EXPECT_EQ(layers[0].groups[1].paths[0].role, ExtrusionRole::SupportMaterial);
  EXPECT_EQ(layers[0].groups[2].paths[0].role, ExtrusionRole::ExternalPerimeter);
  ASSERT_EQ(layers[1].groups.size(), 2u);
  EXPECT_EQ(layers[1].groups[0].paths[0].role, ExtrusionRole::SupportMaterial);
}

TEST(Zigzag, EmptyRegionGivesNothing) {
  EXPECT_TRUE(zigzag_support_layer(layer_with({}), ZigzagOptions{}).empty());
  // A numerical sliver (0.03 mm): nothing.
  EXPECT_TRUE(zigzag_support_layer(layer_with(rect(0, 0, 10, 0.03)), ZigzagOptions{}).empty());
}

TEST(Zigzag, TooThinForALineGetsOneAlongItsMiddle) {
  // 0.3 mm wide: no zigzag line fits half a width inside, yet the strip (an
  // overhang's rim) must be carried: one line of width w along y = 0.15, as two
  // half-width passes close to the middle.
  ZigzagOptions o;
  for (const double t : {0.3, 0.1}) {
    const auto groups = zigzag_support_layer(layer_with(rect(0, 0, 10, t)), o);
    ASSERT_EQ(groups.size(), 1u) << t;
    double len = 0;
    for (const auto& p : groups[0].paths) {
      EXPECT_EQ(p.role, ExtrusionRole::SupportMaterial);
      EXPECT_NEAR(p.width_mm, o.width_mm / 2, 1e-12);
      len += p.length_mm();
      for (const auto& q : p.points) {
        EXPECT_NEAR(geo::unscaled(q.Y), t / 2, o.width_mm / 4 + 1e-3) << t;
        EXPECT_GE(geo::unscaled(q.X), 0.0);
        EXPECT_LE(geo::unscaled(q.X), 10.0);
      }
    }
    // Two passes along most of the strip: the material of one full line.
    EXPECT_GT(len, 2 * (10 - o.width_mm)) << t;
    EXPECT_LT(len, 2 * 10.0 + 1) << t;
  }
  // A ring 0.2 mm wide around a wide region's hole... a thin ring on its own: closed loops on it.
  const auto ring = geo::difference_ex(rect(0, 0, 20, 20), rect(0.2, 0.2, 19.8, 19.8));
  const auto groups = zigzag_support_layer(layer_with(ring), o);
  ASSERT_EQ(groups.size(), 1u);
  double len = 0;
  for (const auto& p : groups[0].paths) len += p.length_mm();
  EXPECT_NEAR(len, 2 * 4 * 19.8, 2.0);
  // A wide region gets no extra loops beside its zigzag (only chips smaller than w^2 are left).
  for (const auto& g : zigzag_support_layer(layer_with(rect(0, 0, 20, 20)), o))
    for (const auto& p : g.paths) EXPECT_NEAR(p.width_mm, o.width_mm, 1e-12);
}
