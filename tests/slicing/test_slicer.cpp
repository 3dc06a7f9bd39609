// Slicing on constructed meshes whose cross-sections are known by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/slicing/slicer.hpp"
#include "test_support.hpp"

using namespace curvy;
using curvy::test::make_box;
using curvy::test::make_cylinder;
using curvy::test::merge;

namespace {

TriangleMesh inside_out(TriangleMesh m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

SliceOptions opts(double h0 = 0.2, double h = 0.2) {
  SliceOptions o;
  o.first_layer_height_mm = h0;
  o.layer_height_mm = h;
  return o;
}

}  // namespace

TEST(LayerSchedule, CountsLayersWhoseMidHeightIsInside) {
  // 10 mm at 0.2: layers [0,.2] ... [9.8,10]: 50 layers; the 51st mid (10.1) is outside.
  EXPECT_EQ(layer_schedule(10.0, opts()).size(), 50u);
  EXPECT_EQ(layer_schedule(10.09, opts()).size(), 50u);
  EXPECT_EQ(layer_schedule(10.11, opts()).size(), 51u);
  // first layer 0.3 then 0.1: [0,.3], then mids .35, .45, ... < 1.0 -> .35..0.95 = 7 more
  const auto l = layer_schedule(1.0, opts(0.3, 0.1));
  ASSERT_EQ(l.size(), 8u);
  EXPECT_DOUBLE_EQ(l[0].print_z, 0.3);
  EXPECT_NEAR(l[1].slice_z, 0.35, 1e-12);
  EXPECT_NEAR(l.back().print_z, 1.0, 1e-9);
  for (size_t i = 1; i < l.size(); ++i) EXPECT_NEAR(l[i].bottom_z, l[i - 1].print_z, 1e-12);
  // a model thinner than the first layer still gets one layer
  EXPECT_EQ(layer_schedule(0.05, opts()).size(), 1u);
}

TEST(Slicer, BoxGivesOneSquarePerLayer) {
  const auto res = slice_mesh(make_box(20, 10, 6), opts());
  ASSERT_EQ(res.layers.size(), 30u);
  for (const auto& l : res.layers) {
    ASSERT_EQ(l.regions.size(), 1u) << "layer " << l.index;
    EXPECT_TRUE(l.regions[0].holes.empty());
    EXPECT_NEAR(geo::area_mm2(l.regions), 200.0, 1e-6);
    EXPECT_GT(geo::area_mm2(l.regions[0].contour), 0) << "outer contours are counter-clockwise";
    EXPECT_NEAR(l.slice_z, 0.5 * (l.bottom_z + l.print_z), 1e-12);
  }
  EXPECT_EQ(res.report.open_chains_closed, 0u);
}

TEST(Slicer, VerticesExactlyOnTheCuttingPlane) {
  // Two boxes stacked at z = 5.1, which is exactly layer 25's cutting plane
  // (bottom 5.0, top 5.2). The shared plane must give one square, not two or none.
  const auto m = merge({make_box(20, 20, 5.1), make_box(20, 20, 4.9, {0, 0, 5.1})});
  const auto res = slice_mesh(m, opts());
  ASSERT_EQ(res.layers.size(), 50u);
  ASSERT_NEAR(res.layers[25].slice_z, 5.1, 1e-12);
  for (const auto& l : res.layers) {
    ASSERT_EQ(l.regions.size(), 1u) << "layer " << l.index;
    EXPECT_NEAR(geo::area_mm2(l.regions), 400.0, 1e-6) << "layer " << l.index;
  }
}

TEST(Slicer, HoleIsNestedInsideItsContour) {
  const auto tube = merge({make_box(30, 30, 4), inside_out(make_box(10, 10, 4, {10, 10, 0}))});
  const auto res = slice_mesh(tube, opts());
  for (const auto& l : res.layers) {
    ASSERT_EQ(l.regions.size(), 1u);
    ASSERT_EQ(l.regions[0].holes.size(), 1u);
    EXPECT_NEAR(geo::area_mm2(l.regions), 900.0 - 100.0, 1e-6);
    EXPECT_LT(geo::area_mm2(l.regions[0].holes[0]), 0) << "holes are clockwise";
  }
}

TEST(Slicer, OverlappingShellsAreUnited) {
  // T shape: post 10x10x20 under a 40x10x5 bar; and two overlapping boxes.
  const auto t = slice_mesh(curvy::test::make_t_shape(), opts());
  EXPECT_NEAR(geo::area_mm2(t.layers[50].regions), 100.0, 1e-6);   // z = 10.1
  EXPECT_NEAR(geo::area_mm2(t.layers[110].regions), 400.0, 1e-6);  // z = 22.1
  const auto o = slice_mesh(merge({make_box(10, 10, 2), make_box(10, 10, 2, {5, 5, 0})}), opts());
  ASSERT_EQ(o.layers[3].regions.size(), 1u);
  EXPECT_NEAR(geo::area_mm2(o.layers[3].regions), 175.0, 1e-6);
}

TEST(Slicer, CylinderAreaMatchesPolygonArea) {
  const int n = 96;
  const double r = 12;
  const auto res = slice_mesh(make_cylinder(r, 5, n, 50, 50), opts());
  const double expected = 0.5 * n * r * r * std::sin(2 * kPi / n);
  ASSERT_EQ(res.layers.size(), 25u);
  for (const auto& l : res.layers) {
    ASSERT_EQ(l.regions.size(), 1u);
    EXPECT_NEAR(geo::area_mm2(l.regions), expected, expected * 1e-3);
  }
}

TEST(Slicer, OpenMeshContoursAreClosedAndReported) {
  auto box = make_box(20, 20, 4);
  // Remove one side face (two triangles): every layer has an open chain.
  box.faces.erase(box.faces.begin() + 4, box.faces.begin() + 6);
  const auto res = slice_mesh(box, opts());
  EXPECT_EQ(res.report.open_chains_closed, res.layers.size());
  for (const auto& l : res.layers) EXPECT_NEAR(geo::area_mm2(l.regions), 400.0, 1e-6) << l.index;
}

TEST(Slicer, TinyIslandsAreDropped) {
  SliceOptions o = opts();
  o.min_area_mm2 = 0.05;
  const auto m = merge({make_box(10, 10, 1), make_box(0.1, 0.1, 1, {20, 20, 0})});
  const auto res = slice_mesh(m, o);
  for (const auto& l : res.layers) EXPECT_EQ(l.regions.size(), 1u);
}

TEST(Slicer, CancellationStops) {
  CancelToken token;
  token.cancel();
  Progress p;
  p.cancel = &token;
  EXPECT_THROW(slice_mesh(make_box(10, 10, 10), opts(), p), Cancelled);
}
