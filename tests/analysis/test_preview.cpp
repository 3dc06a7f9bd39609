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
  EXPECT_EQ(p[0], c[0]);
  EXPECT_EQ(p[1], c[1]);
  EXPECT_EQ(p[2], c[2]);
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
  EXPECT_GT(below[1], below[0]);                           // but greenish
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

namespace curvy {
namespace {

// `curvy preview` streams the file: it keeps the layer, the support below it
// and its travels, not the file. The pictures are those of the parsed file, pixel for
// pixel and byte for byte (SVG), on the peers' G-code, every option, every 3rd layer.
TEST(PreviewStreaming, SamePictureAsFromTheParsedFile) {
  const std::filesystem::path dir = std::filesystem::path(CURVY_ANALYSIS_TEST_DATA);
  for (const char* name : {"prusa_u.gcode", "cura_u.gcode"}) {
    const ParsedGcode g = parse_gcode_file(dir / name);
    ASSERT_GT(g.layer_z.size(), 10u);
    for (size_t l = 0; l < g.layer_z.size(); l += 3)
      for (const int flags : {0, 1, 3}) {
        PreviewOptions opt;
        opt.layer = int(l);
        opt.width_px = 200;
        opt.below = flags & 1;
        opt.travel = flags & 2;
        const PreviewLayer in = read_preview_layer(dir / name, opt);
        EXPECT_EQ(in.layer_count, g.layer_z.size());
        EXPECT_EQ(in.moves, g.moves.size());
        const PreviewImage a = render_layer(in, opt), b = render_layer(g, opt);
        ASSERT_EQ(a.width, b.width);
        ASSERT_EQ(a.height, b.height);
        EXPECT_TRUE(a.rgb == b.rgb) << name << " layer " << l << " flags " << flags;
        EXPECT_EQ(render_layer_svg(in, opt), render_layer_svg(g, opt)) << name << " layer " << l;
      }
  }
  PreviewOptions opt;
  opt.layer = 100000;
  try {
    const PreviewLayer in = read_preview_layer(dir / "prusa_u.gcode", opt);
    render_layer(in, opt);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

// The layers below are the run directly under the layer, down to the first that is more
// than below_window_mm lower or above it (a sequential print starts again at the bed).
TEST(PreviewStreaming, BelowIsTheRunDirectlyUnderTheLayer) {
  GcodeBuilder b;
  for (int l = 0; l < 5; ++l) b.layer(0.2 * (l + 1)).type("Support material").width(0.4).path(0, l, 10, l);
  b.layer(0.2).type("Support material").width(0.4).path(0, 20, 10, 20);  // the next object, at the bed again
  b.layer(0.4).type("External perimeter").width(0.45).path(0, 0, 10, 0);
  PreviewOptions opt;
  opt.below = true;
  opt.layer = 4;  // z 1.0: layers 3 (0.8) and 2 (0.6) lie within 0.45 mm
  PreviewLayer in = preview_layer_of(parse_gcode_text(b.str()), opt);
  EXPECT_EQ(in.below.size(), 2u);
  opt.layer = 6;  // z 0.4 after z 0.2 (layer 5); layer 4 at z 1.0 lies above: the run stops
  in = preview_layer_of(parse_gcode_text(b.str()), opt);
  ASSERT_EQ(in.below.size(), 1u);
  EXPECT_NEAR(in.below[0][0].a.y, 20, 1e-9);
}

}  // namespace
}  // namespace curvy
