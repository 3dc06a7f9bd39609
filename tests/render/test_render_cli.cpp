// `curvy render` as a user meets it: a PNG of the right size, exit codes, and
// --overhangs showing what orient.mode=auto changed.
#include <gtest/gtest.h>

#include <stb/stb_image.h>

#include "curvy/io/mesh_io.hpp"
#include "curvy/render/render.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

struct Png {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
};

Png read_png(const std::filesystem::path& p) {
  Png out;
  int n = 0;
  unsigned char* px = stbi_load(p.string().c_str(), &out.w, &out.h, &n, 3);
  if (px) out.rgb.assign(px, px + 3 * size_t(out.w) * size_t(out.h)), stbi_image_free(px);
  return out;
}

size_t count_colour(const Png& img, const std::array<uint8_t, 3>& c) {
  size_t n = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3) n += img.rgb[i] == c[0] && img.rgb[i + 1] == c[1] && img.rgb[i + 2] == c[2];
  return n;
}

}  // namespace

TEST(RenderCli, WritesAPngOfTheRequestedSize) {
  const auto dir = test::temp_dir("render-cli");
  const auto out = dir / "bunny.png";
  const auto r = test::run_cli("render " + (test::shared_models_dir() / "bunny.obj").string() +
                               " --set model.scale=40 --set model.up=y --view front --width 320 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("quality from saliency"), std::string::npos) << r.out;
  const Png img = read_png(out);
  EXPECT_EQ(img.w, 320);
  EXPECT_EQ(img.h, 240);
  EXPECT_GT(count_colour(img, {255, 255, 255}), size_t(320 * 240 / 10));  // background around the bunny
  EXPECT_LT(count_colour(img, {255, 255, 255}), size_t(320 * 240 * 9 / 10));  // and the bunny
}

TEST(RenderCli, ExitCodes) {
  const auto dir = test::temp_dir("render-cli-codes");
  const std::string box = (dir / "box.stl").string();
  write_stl(test::make_box(10, 10, 10), box);
  EXPECT_EQ(test::run_cli("render " + box + " -o " + (dir / "a.png").string()).code, 0);
  const auto bad_view = test::run_cli("render " + box + " --view diagonal -o " + (dir / "b.png").string());
  EXPECT_EQ(bad_view.code, 1);
  EXPECT_NE(bad_view.out.find("front, side, top, bottom or iso"), std::string::npos) << bad_view.out;
  EXPECT_EQ(test::run_cli("render " + box + " -o " + (dir / "c.jpg").string()).code, 1);
  EXPECT_EQ(test::run_cli("render " + (dir / "missing.stl").string() + " -o " + (dir / "d.png").string()).code, 1);
  EXPECT_EQ(test::run_cli("render " + box).code, 1);  // -o is required
  EXPECT_FALSE(std::filesystem::exists(dir / "b.png"));
}

TEST(RenderCli, OverhangsShowWhatOrientationChanged) {
  // The T shape upright needs support under its bar; oriented (omega = 0: support
  // area only) it lies on its side and nothing is green any more.
  const auto dir = test::temp_dir("render-cli-t");
  const std::string t = (dir / "t.stl").string();
  write_stl(test::make_t_shape(), t);
  const auto before = dir / "before.png", after = dir / "after.png";
  const std::string common = " --set quality.source=uniform --overhangs --view iso --width 300 -o ";
  ASSERT_EQ(test::run_cli("render " + t + common + before.string()).code, 0);
  const auto r = test::run_cli("render " + t + " --set orient.mode=auto --set orient.omega=0" + common + after.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("orient: stable pose"), std::string::npos) << r.out;  // the default print objective
  EXPECT_NE(r.out.find(" 0 of "), std::string::npos) << r.out;  // no face needs support
  // Upright, the bar's underside is green seen from below.
  const auto below = dir / "below.png";
  ASSERT_EQ(test::run_cli("render " + t + " --set quality.source=uniform --overhangs --view bottom -o " + below.string()).code, 0);
  const Png b = read_png(below), a = read_png(after);
  EXPECT_GT(count_colour(b, kOverhangColour), size_t(1000));
  EXPECT_EQ(count_colour(a, kOverhangColour), size_t(0));
}
