// Quality pictures: Q's colours land where the model is, the background
// where it is not, the nearer surface wins, overhangs show green from below.
#include <gtest/gtest.h>

#include <stb/stb_image.h>

#include <cmath>
#include <cstdlib>

#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/render/render.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

/// UV sphere of radius r about the origin (outward normals).
TriangleMesh make_sphere(double r, int rings, int segments) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, -r});
  for (int i = 1; i < rings; ++i) {
    const double t = kPi * i / rings, z = -r * std::cos(t), s = r * std::sin(t);
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * kPi * j / segments;
      m.vertices.push_back({s * std::cos(a), s * std::sin(a), z});
    }
  }
  m.vertices.push_back({0, 0, r});
  auto at = [&](int i, int j) { return uint32_t(1 + (i - 1) * segments + (j % segments)); };
  const uint32_t top = uint32_t(m.vertices.size() - 1);
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  for (int j = 0; j < segments; ++j) m.faces.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
  return m;
}

::testing::AssertionResult near_colour(const std::array<uint8_t, 3>& a, const std::array<uint8_t, 3>& b, int tol) {
  for (size_t i = 0; i < 3; ++i)
    if (std::abs(int(a[i]) - int(b[i])) > tol)
      return ::testing::AssertionFailure() << "pixel (" << int(a[0]) << ", " << int(a[1]) << ", " << int(a[2])
                                           << ") vs expected (" << int(b[0]) << ", " << int(b[1]) << ", " << int(b[2])
                                           << ")";
  return ::testing::AssertionSuccess();
}

/// Box with every vertex at quality q, appended to `m` / `quality`.
void add_box(TriangleMesh& m, std::vector<float>& quality, double sx, double sy, double sz, Vec3d o, float q) {
  const TriangleMesh b = test::make_box(sx, sy, sz, o);
  const uint32_t base = uint32_t(m.vertices.size());
  for (const Vec3d& v : b.vertices) m.vertices.push_back(v), quality.push_back(q);
  for (Face f : b.faces) m.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

}  // namespace

TEST(QualityColour, BlueGreyRed) {
  const auto lo = quality_colour(0), mid = quality_colour(0.5f), hi = quality_colour(1);
  EXPECT_GT(lo[2], lo[0] + 100);  // blue
  EXPECT_TRUE(near_colour({mid[0], mid[0], mid[0]}, mid, 0));  // grey
  EXPECT_GT(hi[0], hi[2] + 100);  // red
  EXPECT_EQ(quality_colour(-3), lo);  // clamped
  EXPECT_EQ(quality_colour(7), hi);
}

TEST(Render, ImageSizeAndBackgroundAroundTheModel) {
  TriangleMesh m;
  std::vector<float> q;
  add_box(m, q, 10, 10, 10, {0, 0, 0}, 1);
  RenderOptions o;
  o.width = 200, o.height = 150, o.view = RenderView::Front;
  const Image img = render_mesh(m, q, {}, o);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 150);
  ASSERT_EQ(img.rgb.size(), size_t(200 * 150 * 3));
  const std::array<uint8_t, 3> white = {255, 255, 255};
  // The square box fills the middle 135 x 135 px (5% margin of the height).
  EXPECT_EQ(img.at(2, 2), white);
  EXPECT_EQ(img.at(197, 147), white);
  EXPECT_EQ(img.at(20, 75), white);  // left of the box
  EXPECT_TRUE(near_colour(img.at(100, 75), quality_colour(1), 1));  // front face, lit head-on
  RenderOptions d;
  d.width = 64;
  EXPECT_EQ(render_mesh(m, q, {}, d).height, 48);  // default height: 3/4 of the width
}

TEST(Render, QualityColoursAtKnownPositions) {
  // Two boxes side by side, Q = 0 (left) and Q = 1 (right), seen from the front:
  // extent 20 x 10 mm, scale min(180/20, 135/10) = 9 px/mm, centred.
  TriangleMesh m;
  std::vector<float> q;
  add_box(m, q, 10, 10, 10, {0, 0, 0}, 0);
  add_box(m, q, 10, 10, 10, {10, 0, 0}, 1);
  RenderOptions o;
  o.width = 200, o.height = 150, o.view = RenderView::Front;
  for (bool smooth : {true, false}) {
    o.smooth = smooth;
    const Image img = render_mesh(m, q, {}, o);
    EXPECT_TRUE(near_colour(img.at(55, 75), quality_colour(0), 1)) << smooth;   // x = 5 mm
    EXPECT_TRUE(near_colour(img.at(145, 75), quality_colour(1), 1)) << smooth;  // x = 15 mm
    EXPECT_EQ(img.at(100, 20), (std::array<uint8_t, 3>{255, 255, 255}));         // above the boxes
  }
}

TEST(Render, SphereQualityFollowsTheVertices) {
  // Q = (1 + x / r) / 2: blue on the left, grey in the middle, red on the right.
  const TriangleMesh m = make_sphere(10, 48, 96);
  std::vector<float> q;
  for (const Vec3d& v : m.vertices) q.push_back(float((1 + v.x / 10) / 2));
  RenderOptions o;
  o.width = o.height = 201;
  o.view = RenderView::Front;
  const Image img = render_mesh(m, q, {}, o);
  const auto c = img.at(100, 100), l = img.at(40, 100), r = img.at(160, 100);
  EXPECT_TRUE(near_colour(c, quality_colour(0.5f), 8)) << int(c[0]) << " " << int(c[1]) << " " << int(c[2]);
  EXPECT_GT(l[2], l[0] + 40);  // bluish
  EXPECT_GT(r[0], r[2] + 40);  // reddish
  // Shading darkens towards the rim: same hue, less light.
  const auto rim = img.at(100, 12);
  EXPECT_LT(int(rim[0]) + rim[1] + rim[2], int(c[0]) + c[1] + c[2]);
  EXPECT_EQ(img.at(5, 5), (std::array<uint8_t, 3>{255, 255, 255}));  // outside the disc
}

TEST(Render, NearerSurfaceWinsWhateverTheFaceOrder) {
  // A small red box in front of (smaller y) a large blue one; the blue one comes
  // last in the face list, so painting in order would show blue.
  TriangleMesh m;
  std::vector<float> q;
  add_box(m, q, 4, 4, 4, {8, -10, 8}, 1);
  add_box(m, q, 20, 5, 20, {0, 0, 0}, 0);
  RenderOptions o;
  o.width = o.height = 100, o.view = RenderView::Front;
  const Image img = render_mesh(m, q, {}, o);
  EXPECT_TRUE(near_colour(img.at(50, 50), quality_colour(1), 1));
  EXPECT_TRUE(near_colour(img.at(15, 15), quality_colour(0), 1));
  o.view = RenderView::Side;  // from +x they stand side by side: red at y -10..-6, blue at y 0..5
  const Image side = render_mesh(m, q, {}, o);
  EXPECT_TRUE(near_colour(side.at(25, 50), quality_colour(1), 1));
  EXPECT_TRUE(near_colour(side.at(66, 50), quality_colour(0), 1));
}

TEST(Render, OverhangsAreGreenUnderTheTBar) {
  const TriangleMesh t = test::make_t_shape();  // bar x 0..40 at z 20..25, post x 15..25 on the bed
  const auto need = faces_needing_support(t, 45);
  RenderOptions o;
  o.width = 400, o.height = 100, o.view = RenderView::Bottom;  // 40 x 10 mm: 9 px/mm, x from 20 px
  const Image img = render_mesh(t, {}, need, o);
  for (int x : {40, 100, 300, 360})  // bar underside, either side of the post (x = 2..8 and 32..38 mm)
    EXPECT_TRUE(near_colour(img.at(x, 50), kOverhangColour, 1)) << x;
  const auto post = img.at(200, 50);  // the post's foot rests on the bed: no support, grey
  EXPECT_TRUE(near_colour(post, quality_colour(0.5f), 1));
}

TEST(Render, RejectsBadInput) {
  const TriangleMesh m = test::make_box(1, 1, 1);
  EXPECT_THROW(render_mesh(m, std::vector<float>(3, 0.5f), {}), Error);
  EXPECT_THROW(render_mesh(m, {}, std::vector<char>(2, 1)), Error);
  RenderOptions o;
  o.width = 0;
  EXPECT_THROW(render_mesh(m, {}, {}, o), Error);
  EXPECT_THROW(parse_render_view("diagonal"), Error);
  EXPECT_EQ(parse_render_view("bottom"), RenderView::Bottom);
  // An empty mesh is all background.
  const Image e = render_mesh(TriangleMesh{}, {}, {}, RenderOptions{});
  EXPECT_EQ(e.at(400, 300), (std::array<uint8_t, 3>{255, 255, 255}));
}

TEST(Render, PngRoundTrip) {
  TriangleMesh m;
  std::vector<float> q;
  add_box(m, q, 10, 10, 10, {0, 0, 0}, 0.25f);
  RenderOptions o;
  o.width = 120, o.height = 90;
  const Image img = render_mesh(m, q, {}, o);
  const auto path = test::temp_dir("render") / "box.png";
  write_png(img, path);
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(path.string().c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 120);
  EXPECT_EQ(h, 90);
  EXPECT_TRUE(std::equal(img.rgb.begin(), img.rgb.end(), px));
  stbi_image_free(px);
  EXPECT_THROW(write_png(img, "/nonexistent-dir/x.png"), Error);
}
