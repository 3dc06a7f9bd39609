#include "curvy/analysis/preview.hpp"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <cstdio>
#include <limits>

#include "curvy/analysis/layer_paths.hpp"
#include "curvy/core/error.hpp"
#include "curvy/core/png_file.hpp"

namespace curvy {

namespace {
/// Drawing colours that are not features.
constexpr Rgb kBackground{38, 38, 42};
constexpr Rgb kTravel{150, 160, 220};
constexpr Rgb kBelow{120, 255, 120};
constexpr Rgb kText{230, 230, 230};
constexpr double kTravelAlpha = 0.45, kBelowAlpha = 0.5;
constexpr double kTravelWidthPx = 1.0;
/// The legend's name for the support drawn from the layers below.
constexpr const char* kBelowName = "Support below (faint)";
/// stb_easy_font glyphs are drawn at this integer scale; a text line is this many pixels.
constexpr int kTextScale = 2, kLinePx = 12 * kTextScale, kSwatchPx = 8 * kTextScale;

struct Stroke {
  Vec2d a, b;
  double width_mm;  ///< 0: a hairline of kTravelWidthPx
  Rgb colour;
  double alpha;
};

struct Scene {
  std::vector<Stroke> strokes;
  std::vector<std::string> legend;  ///< feature types present, in first-drawn order
  bool below = false;               ///< support of the layers below is drawn
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  double z_mm = 0;
  void grow(Vec2d p, double r) {
    xmin = std::min(xmin, p.x - r);
    xmax = std::max(xmax, p.x + r);
    ymin = std::min(ymin, p.y - r);
    ymax = std::max(ymax, p.y + r);
  }
};

/// Collects a PreviewLayer from layers given in file order (a stream or a parsed file).
struct PreviewCollector {
  const PreviewOptions& opt;
  PreviewLayer out;
  /// Support segments and Z of the latest layers before the target: those that may still be
  /// in the run below it (a layer more than below_window_mm under a later one never is).
  std::deque<std::pair<double, std::vector<PathSegment>>> recent;

  explicit PreviewCollector(const PreviewOptions& o) : opt(o) {}
  bool is_target(size_t layer) const { return opt.layer >= 0 && layer == size_t(opt.layer); }
  void travel(const GcodeMove& m) {
    if (opt.travel && m.layer >= 0 && is_target(size_t(m.layer)) && !m.extrudes() && m.xy_length() > 0)
      out.travels.push_back({{m.from.x, m.from.y}, {m.to.x, m.to.y}});
  }
  void layer(size_t index, LayerPaths&& L) {
    out.layer_count = index + 1;
    if (is_target(index)) {
      out.found = true;
      // The run of layers directly below: at most below_window_mm under it, not above it.
      for (size_t j = recent.size(); opt.below && j-- > 0;) {
        const double dz = L.z_mm - recent[j].first;
        if (dz > opt.below_window_mm || dz < 0) break;
        out.below.push_back(std::move(recent[j].second));
      }
      recent.clear();
      out.layer = std::move(L);
      return;
    }
    if (!opt.below || out.found) return;
    std::vector<PathSegment> sup;
    for (const PathSegment& s : L.segments)
      if (L.paths[s.path].role == PathRole::Support) sup.push_back(s);
    // A layer farther than the window under this one is never in the run below a later
    // target (that run would hold this layer, so the target is at least as high): drop it
    // and everything older.
    size_t drop = 0;
    for (size_t j = 0; j < recent.size(); ++j)
      if (L.z_mm - recent[j].first > opt.below_window_mm) drop = j + 1;
    recent.erase(recent.begin(), recent.begin() + long(drop));
    recent.emplace_back(L.z_mm, std::move(sup));
  }
};

struct PreviewSink : GcodeSink {
  PreviewCollector c;
  std::unique_ptr<LayerPathsBuilder> paths;
  explicit PreviewSink(const PreviewOptions& o) : c(o) {}
  void start(const GcodeFacts& facts) override {
    paths = std::make_unique<LayerPathsBuilder>(LayerPathsOptions{}, filament_diameter_from(facts.filament_diameter));
  }
  void move(const GcodeMove& m) override {
    ++c.out.moves;
    paths->move(m);
    c.travel(m);
  }
  void layer_end(size_t layer, double z_mm) override { c.layer(layer, paths->end_layer(z_mm)); }
};

Scene build_scene(const PreviewLayer& in, const PreviewOptions& opt) {
  const size_t n = in.layer_count;
  if (opt.layer < 0 || !in.found)
    throw Error(ErrorKind::BadInput, "layer " + std::to_string(opt.layer) + " does not exist: the G-code has " +
                                         std::to_string(n) + " layers (0.." + std::to_string(long(n) - 1) + ")");
  Scene sc;
  const LayerPaths& L = in.layer;
  sc.z_mm = L.z_mm;
  for (const PathSegment& s : L.segments) {
    const std::string& type = L.paths[s.path].type;
    sc.strokes.push_back({s.a, s.b, s.width_mm, feature_colour(type), 1.0});
    sc.grow(s.a, s.width_mm / 2);
    sc.grow(s.b, s.width_mm / 2);
    if (std::find(sc.legend.begin(), sc.legend.end(), type) == sc.legend.end()) sc.legend.push_back(type);
  }
  // The support that carries this layer, drawn over it so the bridges between it show.
  for (const auto& B : in.below)
    for (const PathSegment& s : B) {
      sc.strokes.push_back({s.a, s.b, s.width_mm, kBelow, kBelowAlpha});
      sc.grow(s.a, s.width_mm / 2);
      sc.grow(s.b, s.width_mm / 2);
      sc.below = true;
    }
  if (sc.below) sc.legend.push_back(kBelowName);
  for (const auto& [a, b] : in.travels) sc.strokes.push_back({a, b, 0, kTravel, kTravelAlpha});
  if (sc.xmin > sc.xmax) {  // nothing extruded on this layer: a 10 mm square around the origin
    sc.grow({0, 0}, 5);
  }
  return sc;
}

/// Distance from p to the segment a–b.
double dist_to_segment(Vec2d p, Vec2d a, Vec2d b) {
  const Vec2d d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return norm(p - (a + d * t));
}

void blend(PreviewImage& img, int x, int y, Rgb c, double a) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || a <= 0) return;
  uint8_t* p = &img.rgb[(size_t(y) * size_t(img.width) + size_t(x)) * 3];
  const uint8_t src[3] = {c[0], c[1], c[2]};
  for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::lround(p[k] * (1 - a) + src[k] * a));
}

/// Coverage of each pixel centre by the capsule: 1 inside, ramping to 0 over one pixel at the edge.
void draw_capsule(PreviewImage& img, Vec2d a, Vec2d b, double r, Rgb c, double alpha) {
  const int x0 = static_cast<int>(std::floor(std::min(a.x, b.x) - r - 1));
  const int x1 = static_cast<int>(std::ceil(std::max(a.x, b.x) + r + 1));
  const int y0 = static_cast<int>(std::floor(std::min(a.y, b.y) - r - 1));
  const int y1 = static_cast<int>(std::ceil(std::max(a.y, b.y) + r + 1));
  for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) {
      const double d = dist_to_segment({x + 0.5, y + 0.5}, a, b);
      const double cover = std::clamp(r + 0.5 - d, 0.0, 1.0);
      if (cover > 0) blend(img, x, y, c, cover * alpha);
    }
}

void fill_rect(PreviewImage& img, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) blend(img, x, y, c, 1.0);
}

/// Draws text with stb_easy_font's quads (axis-aligned rectangles), scaled up.
void draw_text(PreviewImage& img, int x, int y, const std::string& text, Rgb c) {
  static char buf[64 * 1024];
  std::string t = text;
  const int quads = stb_easy_font_print(0, 0, t.data(), nullptr, buf, sizeof buf);
  for (int q = 0; q < quads; ++q) {
    const float* v0 = reinterpret_cast<const float*>(buf + q * 64);
    const float* v2 = reinterpret_cast<const float*>(buf + q * 64 + 32);
    fill_rect(img, x + int(v0[0]) * kTextScale, y + int(v0[1]) * kTextScale, x + int(v2[0]) * kTextScale,
              y + int(v2[1]) * kTextScale, c);
  }
}

int text_width_px(const std::string& text) {
  std::string t = text;
  return stb_easy_font_width(t.data()) * kTextScale;
}

/// Legend rows: entries flow left to right and wrap at the image width.
struct LegendItem {
  int x, y;
  std::string name;
};
std::vector<LegendItem> layout_legend(const std::vector<std::string>& names, int width, int top) {
  std::vector<LegendItem> out;
  int x = 6, y = top;
  for (const std::string& n : names) {
    const int w = kSwatchPx + 6 + text_width_px(n) + 16;
    if (x + w > width && x > 6) {
      x = 6;
      y += kLinePx;
    }
    out.push_back({x, y, n});
    x += w;
  }
  return out;
}

Rgb swatch_colour(const std::string& name) { return name == kBelowName ? kBelow : feature_colour(name); }

std::string title_of(const Scene& sc, const PreviewOptions& opt) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "layer %d   z = %.3f mm", opt.layer, sc.z_mm);
  return buf;
}
}  // namespace

Rgb feature_colour(const std::string& type) {
  struct Entry {
    const char* type;
    Rgb c;
  };
  // PrusaSlicer 2.5's GCodeViewer extrusion-role colours.
  static const Entry kColours[] = {
      {"Perimeter", {255, 230, 77}},          {"External perimeter", {255, 125, 56}},
      {"Overhang perimeter", {31, 31, 255}},  {"Internal infill", {176, 48, 41}},
      {"Solid infill", {150, 84, 204}},       {"Top solid infill", {240, 64, 64}},
      {"Ironing", {255, 140, 105}},           {"Bridge infill", {77, 128, 186}},
      {"Gap fill", {255, 255, 255}},          {"Skirt/Brim", {0, 135, 110}},
      {"Support material", {0, 255, 0}},      {"Support material interface", {0, 128, 0}},
      {"Wipe tower", {179, 227, 171}},        {"Custom", {94, 209, 148}},
  };
  for (const Entry& e : kColours)
    if (type == e.type) return e.c;
  return {160, 160, 160};
}

std::pair<int, int> PreviewImage::pixel_of(Vec2d mm) const {
  return {static_cast<int>(std::floor((mm.x - x0_mm) * px_per_mm)),
          top_px + static_cast<int>(std::floor((y1_mm - mm.y) * px_per_mm))};
}

PreviewLayer read_preview_layer(const std::filesystem::path& gcode, const PreviewOptions& opt) {
  PreviewSink sink(opt);
  stream_gcode_file(gcode, sink);
  return std::move(sink.c.out);
}

PreviewLayer preview_layer_of(const ParsedGcode& g, const PreviewOptions& opt) {
  PreviewCollector c(opt);
  std::vector<LayerPaths> layers = extract_layer_paths(g);
  for (size_t l = 0; l < layers.size(); ++l) c.layer(l, std::move(layers[l]));
  for (const GcodeMove& m : g.moves) c.travel(m);
  c.out.moves = g.moves.size();
  return std::move(c.out);
}

PreviewImage render_layer(const ParsedGcode& g, const PreviewOptions& opt) { return render_layer(preview_layer_of(g, opt), opt); }

std::string render_layer_svg(const ParsedGcode& g, const PreviewOptions& opt) {
  return render_layer_svg(preview_layer_of(g, opt), opt);
}

PreviewImage render_layer(const PreviewLayer& in, const PreviewOptions& opt) {
  if (opt.width_px < 16 || opt.width_px > 16384)
    throw Error(ErrorKind::BadInput, "image width " + std::to_string(opt.width_px) + " px: use 16..16384");
  const Scene sc = build_scene(in, opt);
  PreviewImage img;
  img.z_mm = sc.z_mm;
  img.width = opt.width_px;
  const double w_mm = sc.xmax - sc.xmin + 2 * opt.margin_mm, h_mm = sc.ymax - sc.ymin + 2 * opt.margin_mm;
  img.px_per_mm = img.width / w_mm;
  img.x0_mm = sc.xmin - opt.margin_mm;
  img.y1_mm = sc.ymax + opt.margin_mm;
  std::vector<LegendItem> legend;
  if (opt.text) {
    legend = layout_legend(sc.legend, img.width, kLinePx + 4);
    img.top_px = (legend.empty() ? kLinePx : legend.back().y + kLinePx) + 4;
  }
  img.height = img.top_px + std::max(1, static_cast<int>(std::ceil(h_mm * img.px_per_mm)));
  img.rgb.resize(size_t(img.width) * size_t(img.height) * 3);
  for (size_t i = 0; i < img.rgb.size(); i += 3) {
    img.rgb[i] = kBackground[0];
    img.rgb[i + 1] = kBackground[1];
    img.rgb[i + 2] = kBackground[2];
  }
  auto px = [&img](Vec2d p) {
    return Vec2d{(p.x - img.x0_mm) * img.px_per_mm, img.top_px + (img.y1_mm - p.y) * img.px_per_mm};
  };
  for (const Stroke& s : sc.strokes) {
    const double r = s.width_mm > 0 ? s.width_mm * img.px_per_mm / 2 : kTravelWidthPx / 2;
    draw_capsule(img, px(s.a), px(s.b), r, s.colour, s.alpha);
  }
  if (opt.text) {
    fill_rect(img, 0, 0, img.width, img.top_px, kBackground);
    draw_text(img, 6, 4, title_of(sc, opt), kText);
    for (const LegendItem& it : legend) {
      fill_rect(img, it.x, it.y, it.x + kSwatchPx, it.y + kSwatchPx, swatch_colour(it.name));
      draw_text(img, it.x + kSwatchPx + 6, it.y + 1, it.name, kText);
    }
  }
  return img;
}

std::string render_layer_svg(const PreviewLayer& in, const PreviewOptions& opt) {
  const Scene sc = build_scene(in, opt);
  const double x0 = sc.xmin - opt.margin_mm, y1 = sc.ymax + opt.margin_mm;
  const double w = sc.xmax - sc.xmin + 2 * opt.margin_mm, h = sc.ymax - sc.ymin + 2 * opt.margin_mm;
  const double band = opt.text ? 4.0 + 3.0 * double(sc.legend.size()) : 0.0;  // mm of text band
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%dpx\" viewBox=\"0 %.3f %.3f %.3f\">\n"
                "<rect x=\"0\" y=\"%.3f\" width=\"%.3f\" height=\"%.3f\" fill=\"rgb(%d,%d,%d)\"/>\n",
                opt.width_px, -band, w, h + band, -band, w, h + band, kBackground[0], kBackground[1], kBackground[2]);
  out += buf;
  out += "<g fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const Stroke& s : sc.strokes) {
    const double sw = s.width_mm > 0 ? s.width_mm : 0.05;
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.4f\" y1=\"%.4f\" x2=\"%.4f\" y2=\"%.4f\" stroke=\"rgb(%d,%d,%d)\" "
                  "stroke-opacity=\"%.2f\" stroke-width=\"%.4f\"/>\n",
                  s.a.x - x0, y1 - s.a.y, s.b.x - x0, y1 - s.b.y, s.colour[0], s.colour[1], s.colour[2], s.alpha, sw);
    out += buf;
  }
  out += "</g>\n";
  if (opt.text) {
    std::snprintf(buf, sizeof buf,
                  "<text x=\"1\" y=\"%.3f\" font-size=\"2.2\" font-family=\"sans-serif\" fill=\"rgb(%d,%d,%d)\">%s</text>\n",
                  -band + 2.5, kText[0], kText[1], kText[2], title_of(sc, opt).c_str());
    out += buf;
    for (size_t i = 0; i < sc.legend.size(); ++i) {
      const Rgb c = swatch_colour(sc.legend[i]);
      const double y = -band + 4.0 + 3.0 * double(i);
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"1\" y=\"%.3f\" width=\"2\" height=\"2\" fill=\"rgb(%d,%d,%d)\"/>"
                    "<text x=\"4\" y=\"%.3f\" font-size=\"2\" font-family=\"sans-serif\" fill=\"rgb(%d,%d,%d)\">%s</text>\n",
                    y, c[0], c[1], c[2], y + 1.8, kText[0], kText[1], kText[2], sc.legend[i].c_str());
      out += buf;
    }
  }
  out += "</svg>\n";
  return out;
}


}  // namespace curvy
