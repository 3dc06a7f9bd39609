// The layer preview: image size, feature colours at known positions, the layer below,
// SVG output and the error for a missing layer.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include "curvy/analysis/preview.hpp"
#include "curvy/core/error.hpp"
#include "gcode_builder.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {
using test::GcodeBuilder;

/// Layer 0: support along y = 10; layer 1: an external perimeter along y = 0 and a
/// support line along y = 10 (both 1 mm wide, x from 0 to 20).
ParsedGcode two_layers() {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(1.0).path(0, 10, 20, 10);
  b.layer(0.4).type("External perimeter").width(1.0).path(0, 0, 20, 0);
  b.type("Support material").path(0, 10, 20, 10).travel(0, 5);
  return parse_gcode_text(b.str());
}

TEST(Preview, SizeAndColoursAtKnownPositions) {
  PreviewOptions o;
  o.layer = 1;
  o.width_px = 200;
  o.text = false;
  const PreviewImage img = render_layer(two_layers(), o);
  // Drawn area: x ∈ [−0.5, 20.5], y ∈ [−0.5, 10.5] plus 2 mm margins: 25 × 15 mm.
  EXPECT_EQ(img.width, 200);
  EXPECT_NEAR(img.px_per_mm, 200 / 25.0, 1e-9);
  EXPECT_EQ(img.height, static_cast<int>(std::ceil(15 * 8.0)));
  const auto [px, py] = img.pixel_of({10, 0});
  EXPECT_EQ(img.at(px, py), feature_colour("External perimeter"));
  const auto [sx, sy] = img.pixel_of({10, 10});
  EXPECT_EQ(img.at(sx, sy), feature_colour("Support material"));
  const auto [bx, by] = img.pixel_of({10, 5});
  const Rgb bg = img.at(bx, by);
  EXPECT_NE(bg, feature_colour("Support material"));
  EXPECT_EQ(bg, img.at(0, 0));  // background everywhere away from the paths
  // Width to scale: 1 mm = 8 px, so 0.75 mm off the centreline is outside the stroke.
  const auto [ox, oy] = img.pixel_of({10, 0.75});
  EXPECT_EQ(img.at(ox, oy), bg);
  const auto [ix, iy] = img.pixel_of({10, 0.3});
  EXPECT_EQ(img.at(ix, iy), feature_colour("External perimeter"));
}

TEST(Preview, PngRoundTripWithTextBand) {
  PreviewOptions o;
  o.layer = 1;
  o.width_px = 300;
  const PreviewImage img = render_layer(two_layers(), o);
  EXPECT_GT(img.top_px, 0);
  const auto file = test::temp_dir("preview") / "layer.png";
  write_png(img, file);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(file.string().c_str(), &w, &h, &n, 3);
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(w, img.width);
  EXPECT_EQ(h, img.height);
  const auto [px, py] = img.pixel_of({10, 0});
  const unsigned char* p = data + (size_t(py) * size_t(w) + size_t(px)) * 3;
  const Rgb c = feature_colour("External perimeter");
  EXPECT_EQ(p[0], c.r);
  EXPECT_EQ(p[1], c.g);
  EXPECT_EQ(p[2], c.b);
  // The title text puts light pixels in the band.
  bool light = false;
  for (int y = 0; y < img.top_px && !light; ++y)
    for (int x = 0; x < w && !light; ++x) light = data[(size_t(y) * size_t(w) + size_t(x)) * 3] > 200;
  EXPECT_TRUE(light);
  stbi_image_free(data);
}

TEST(Preview, BelowAndTravelAreFaint) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(1.0).path(0, 10, 20, 10);
  b.layer(0.4).type("External perimeter").width(1.0).path(0, 0, 20, 0).travel(20, 5).travel(0, 5);
  b.type("Perimeter").path(0, 12, 20, 12);  // the same drawn area with and without the layer below
  const ParsedGcode g = parse_gcode_text(b.str());
  PreviewOptions o;
  o.layer = 1;
  o.width_px = 200;
  o.text = false;
  o.below = true;
  o.travel = true;
  const PreviewImage img = render_layer(g, o);
  const auto [sx, sy] = img.pixel_of({10, 10});
  const Rgb below = img.at(sx, sy);
  const Rgb bg = img.at(0, 0);
  EXPECT_NE(below, bg);
  EXPECT_NE(below, feature_colour("Support material"));  // faint, not full colour
  EXPECT_GT(below.g, below.r);                           // but greenish
  const auto [tx, ty] = img.pixel_of({10, 5});
  EXPECT_NE(img.at(tx, ty), bg);
  o.below = o.travel = false;
  const PreviewImage plain = render_layer(g, o);
  EXPECT_EQ(plain.at(tx, ty), plain.at(0, 0));
}

TEST(Preview, SvgHasOneLinePerMove) {
  PreviewOptions o;
  o.layer = 1;
  const std::string svg = render_layer_svg(two_layers(), o);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  size_t lines = 0;
  for (size_t p = svg.find("<line"); p != std::string::npos; p = svg.find("<line", p + 1)) ++lines;
  EXPECT_EQ(lines, 2u);
  EXPECT_NE(svg.find("rgb(255,125,56)"), std::string::npos);  // external perimeter orange
}

TEST(Preview, MissingLayerSaysHowManyThereAre) {
  PreviewOptions o;
  o.layer = 7;
  try {
    (void)render_layer(two_layers(), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("2 layers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace curvy
