// A small orthographic software rasteriser for quality pictures: project,
// fit to the image, fill triangles with edge functions and a z-buffer,
// interpolate Q and the headlight shading per pixel.
#include "curvy/render/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "curvy/core/error.hpp"
#include "curvy/core/png_file.hpp"

namespace curvy {

namespace {

/// Light that reaches faces seen edge-on (so silhouettes stay visible).
constexpr double kAmbient = 0.3;

/// Camera basis: forward (into the picture), right, up.
struct Camera {
  Vec3d f, r, u;
};

Camera camera_for(RenderView v) {
  switch (v) {
    case RenderView::Front: return {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    case RenderView::Side: return {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    case RenderView::Top: return {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}};
    case RenderView::Bottom: return {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};
    case RenderView::Iso: break;
  }
  const Vec3d f = normalized(Vec3d{-1, 1, -1});
  const Vec3d r = normalized(cross(f, Vec3d{0, 0, 1}));
  return {f, r, cross(r, f)};
}

Rgb lerp(const Rgb& a, const Rgb& b, double t) {
  Rgb c{};
  for (size_t i = 0; i < 3; ++i) c[i] = uint8_t(std::lround(a[i] + (b[i] - a[i]) * t));
  return c;
}

/// A projected vertex: pixel position and depth along the view.
struct Screen {
  double x = 0, y = 0, z = 0;
};

/// Per-corner shading: the vertex normal where the surface is smooth, the
/// face normal across creases (a box stays flat-faced).
std::vector<double> corner_shades(const TriangleMesh& mesh, const Camera& cam, const RenderOptions& opt) {
  const size_t nf = mesh.faces.size();
  std::vector<Vec3d> vn(mesh.vertices.size());
  if (opt.smooth)  // angle-weighted (Thuermer and Wuethrich 1998): independent of how a flat face is split
    for (size_t f = 0; f < nf; ++f) {
      const Vec3d fn = normalized(mesh.face_normal(f));
      for (size_t c = 0; c < 3; ++c) {
        const Face& t = mesh.faces[f];
        const Vec3d a = normalized(mesh.vertices[t[(c + 1) % 3]] - mesh.vertices[t[c]]);
        const Vec3d b = normalized(mesh.vertices[t[(c + 2) % 3]] - mesh.vertices[t[c]]);
        vn[t[c]] += fn * std::acos(std::clamp(dot(a, b), -1.0, 1.0));
      }
    }
  const double crease = std::cos(deg_to_rad(opt.crease_deg));
  auto shade = [&](const Vec3d& n) { return kAmbient + (1 - kAmbient) * std::abs(dot(n, cam.f)); };
  std::vector<double> s(3 * nf);
  for (size_t f = 0; f < nf; ++f) {
    const Vec3d fn = normalized(mesh.face_normal(f));
    for (size_t c = 0; c < 3; ++c) {
      const Vec3d n = normalized(vn[mesh.faces[f][c]]);
      s[3 * f + c] = shade(opt.smooth && dot(n, fn) >= crease ? n : fn);
    }
  }
  return s;
}

/// Pixel positions: the model's projection fitted into the image within the margin.
std::vector<Screen> project(const TriangleMesh& mesh, const Camera& cam, int w, int h, double margin) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Vec3d& p : mesh.vertices) {
    const double x = dot(p, cam.r), y = dot(p, cam.u);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  const double ex = std::max(x1 - x0, 1e-12), ey = std::max(y1 - y0, 1e-12);
  const double scale = std::min(w * (1 - 2 * margin) / ex, h * (1 - 2 * margin) / ey);
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  std::vector<Screen> s(mesh.vertices.size());
  for (size_t v = 0; v < s.size(); ++v) {
    const Vec3d& p = mesh.vertices[v];
    s[v] = {w / 2.0 + (dot(p, cam.r) - cx) * scale, h / 2.0 - (dot(p, cam.u) - cy) * scale, dot(p, cam.f)};
  }
  return s;
}

}  // namespace

RenderView parse_render_view(const std::string& name) {
  if (name == "front") return RenderView::Front;
  if (name == "side") return RenderView::Side;
  if (name == "top") return RenderView::Top;
  if (name == "bottom") return RenderView::Bottom;
  if (name == "iso") return RenderView::Iso;
  throw Error(ErrorKind::BadInput, "view '" + name + "': use front, side, top, bottom or iso");
}

Rgb quality_colour(float q) {
  // The paper's figures: blue = low quality, grey = neutral, red = high.
  constexpr Rgb kLow = {40, 80, 220}, kMid = {190, 190, 190}, kHigh = {220, 40, 30};
  const double t = std::isfinite(q) ? std::clamp(double(q), 0.0, 1.0) : 0.0;
  return t < 0.5 ? lerp(kLow, kMid, 2 * t) : lerp(kMid, kHigh, 2 * t - 1);
}

Image render_mesh(const TriangleMesh& mesh, const std::vector<float>& quality, const std::vector<char>& highlight,
                  const RenderOptions& opt) {
  if (!quality.empty() && quality.size() != mesh.vertices.size())
    throw Error(ErrorKind::BadInput, "render: " + std::to_string(quality.size()) + " quality values for " +
                                         std::to_string(mesh.vertices.size()) + " vertices");
  if (!highlight.empty() && highlight.size() != mesh.faces.size())
    throw Error(ErrorKind::BadInput, "render: " + std::to_string(highlight.size()) + " face flags for " +
                                         std::to_string(mesh.faces.size()) + " faces");
  const int w = opt.width, h = opt.height > 0 ? opt.height : opt.width * 3 / 4;
  constexpr int kMaxSide = 16384;
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide)
    throw Error(ErrorKind::BadInput, "render: image size " + std::to_string(w) + " x " + std::to_string(h) +
                                         " px; use 1.." + std::to_string(kMaxSide) + " per side");
  Image img{w, h, std::vector<uint8_t>(3 * size_t(w) * size_t(h))};
  for (size_t i = 0; i < img.rgb.size(); i += 3) std::copy(opt.background.begin(), opt.background.end(), img.rgb.begin() + long(i));
  if (mesh.faces.empty() || mesh.vertices.empty()) return img;
  const Camera cam = camera_for(opt.view);
  const std::vector<Screen> s = project(mesh, cam, w, h, opt.margin);
  const std::vector<double> shade = corner_shades(mesh, cam, opt);
  std::vector<float> depth(size_t(w) * size_t(h), std::numeric_limits<float>::infinity());
  auto edge = [](const Screen& a, const Screen& b, double px, double py) {
    return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
  };
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    const Screen &a = s[t[0]], &b = s[t[1]], &c = s[t[2]];
    const double area = edge(a, b, c.x, c.y);
    if (std::abs(area) < 1e-12) continue;  // seen edge-on
    const int xa = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))),
              xb = std::min(w - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
    const int ya = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))),
              yb = std::min(h - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
    const bool green = !highlight.empty() && highlight[f];
    const double q[3] = {quality.empty() ? 0.5 : quality[t[0]], quality.empty() ? 0.5 : quality[t[1]],
                         quality.empty() ? 0.5 : quality[t[2]]};
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) {
        const double px = x + 0.5, py = y + 0.5;  // pixel centre
        const double l0 = edge(b, c, px, py) / area, l1 = edge(c, a, px, py) / area, l2 = 1 - l0 - l1;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const float z = float(l0 * a.z + l1 * b.z + l2 * c.z);
        float& dz = depth[size_t(y) * size_t(w) + size_t(x)];
        if (!(z < dz)) continue;
        dz = z;
        const auto base = green ? kOverhangColour : quality_colour(float(l0 * q[0] + l1 * q[1] + l2 * q[2]));
        const double lit = l0 * shade[3 * f] + l1 * shade[3 * f + 1] + l2 * shade[3 * f + 2];
        uint8_t* out = &img.rgb[3 * (size_t(y) * size_t(w) + size_t(x))];
        for (size_t i = 0; i < 3; ++i) out[i] = uint8_t(std::clamp(std::lround(base[i] * lit), 0L, 255L));
      }
  }
  return img;
}

}  // namespace curvy
