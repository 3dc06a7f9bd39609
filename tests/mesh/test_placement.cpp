// Placement: scale, up axis, rotation, drop to z = 0, centring, and the
// too-big error that says which axis and by how much.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "curvy/core/error.hpp"
#include "curvy/mesh/placement.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

std::string error_of(TriangleMesh m, const PlacementOptions& o) {
  try {
    place_on_bed(m, o);
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput));
    return e.what();
  }
  return "";
}

TEST(Placement, FittedAffineMapIsThePlacementAndInverts) {
  const TriangleMesh file = test::make_box(10, 20, 30);
  PlacementOptions po;
  po.scale = 2.5;
  po.up = UpAxis::Y;
  po.rotate_deg = {10, 20, 30};
  TriangleMesh placed = file;
  place_on_bed(placed, po);
  const auto map = fit_affine_map(file.vertices, placed.vertices);
  ASSERT_TRUE(map.has_value());
  const Vec3d p{3, -4, 5};  // any point follows, not only the vertices
  const auto inv = map->inverse();
  ASSERT_TRUE(inv.has_value());
  EXPECT_LT(norm(inv->apply(map->apply(p)) - p), 1e-9);
  EXPECT_NEAR(norm(map->apply_linear({1, 0, 0})), 2.5, 1e-9) << "the scale";
  // A flat point set, or one no affine map explains, has none.
  const std::vector<Vec3d> flat{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_FALSE(fit_affine_map(flat, flat).has_value());
  std::vector<Vec3d> bent = placed.vertices;
  bent[5].x += 1;
  EXPECT_FALSE(fit_affine_map(file.vertices, bent).has_value());
}

TEST(Placement, YUpModelEndsZUpDroppedAndCentred) {
  // Tall along Y (like the graphics models): 10 x 40 x 20 at an odd offset.
  TriangleMesh m = test::make_box(10, 40, 20, {5, -7, 3});
  PlacementOptions o;
  o.up = UpAxis::Y;
  o.scale = 2;
  const PlacementResult r = place_on_bed(m, o);
  const BBox3d b = m.bbox();
  EXPECT_NEAR(b.size().x, 20, 1e-9);
  EXPECT_NEAR(b.size().y, 40, 1e-9);  // the old Z extent, now along -Y
  EXPECT_NEAR(b.size().z, 80, 1e-9);  // the old Y extent is now height
  EXPECT_EQ(b.min.z, 0.0);
  EXPECT_NEAR(b.center().x, 110, 1e-9);
  EXPECT_NEAR(b.center().y, 110, 1e-9);
  EXPECT_NEAR(r.size_mm.z, 80, 1e-9);
  EXPECT_GT(m.volume(), 0);  // a rotation keeps the orientation
}

TEST(Placement, YUpMapsPlusYToPlusZAndZToMinusY) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 1, 2}};
  PlacementOptions o;
  o.up = UpAxis::Y;
  o.center = false;
  place_on_bed(m, o);
  // (x, y, z) -> (x, -z, y), then lifted so the lowest point is at 0 (already is).
  EXPECT_NEAR(m.vertices[1].z, 1, 1e-12);
  EXPECT_NEAR(m.vertices[1].y, 0, 1e-12);
  EXPECT_NEAR(m.vertices[2].y, -1, 1e-12);
  EXPECT_NEAR(m.vertices[2].z, 0, 1e-12);
}

TEST(Placement, RotationOrderIsXThenYThenZ) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {0, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  PlacementOptions o;
  o.center = false;
  o.rotate_deg = {90, 90, 0};
  place_on_bed(m, o);
  // X 90: (1,0,0) stays; Y 90: (1,0,0) -> (0,0,-1). Lifting by 1 puts it at z = 0.
  EXPECT_NEAR(m.vertices[0].x, 0, 1e-12);
  EXPECT_NEAR(m.vertices[0].z, 0, 1e-12);
  // (0,1,0): X 90 -> (0,0,1); Y 90 -> (1,0,0); lifted by 1 -> (1,0,1).
  EXPECT_NEAR(m.vertices[2].x, 1, 1e-12);
  EXPECT_NEAR(m.vertices[2].z, 1, 1e-12);
}

TEST(Placement, TooBigNamesAxisSizeLimitAndScale) {
  const TriangleMesh m = test::make_box(250, 30, 30);
  const std::string e = error_of(m, PlacementOptions{});
  EXPECT_NE(e.find("250.0 mm in X"), std::string::npos) << e;
  EXPECT_NE(e.find("30.0 mm more than the bed (220 mm)"), std::string::npos) << e;
  EXPECT_NE(e.find("--set model.scale=0.88"), std::string::npos) << e;

  PlacementOptions o;
  o.scale = 10;
  const std::string ez = error_of(test::make_box(10, 10, 30), o);
  EXPECT_NE(ez.find("300.0 mm in Z"), std::string::npos) << ez;
  EXPECT_NE(ez.find("maximum height (250 mm)"), std::string::npos) << ez;
  EXPECT_NE(ez.find("model.scale=8.33"), std::string::npos) << ez;
}

TEST(Placement, BadScaleIsAnError) {
  const TriangleMesh m = test::make_box(1, 1, 1);
  for (double s : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    PlacementOptions o;
    o.scale = s;
    EXPECT_NE(error_of(m, o).find("model.scale"), std::string::npos) << s;
  }
}

TEST(Placement, FailedPlacementLeavesMeshUnchanged) {
  TriangleMesh m = test::make_box(300, 1, 1);
  const TriangleMesh before = m;
  EXPECT_THROW(place_on_bed(m, PlacementOptions{}), Error);
  EXPECT_EQ(m.vertices, before.vertices);
}

}  // namespace
}  // namespace curvy
