#include "curvy/toolpath/debug_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "curvy/core/error.hpp"
#include "curvy/core/png_file.hpp"

namespace curvy {

namespace {

struct Col {
  uint8_t r, g, b;
};

Col ramp(double t) {  // blue -> cyan -> yellow
  t = std::clamp(t, 0.0, 1.0);
  if (t < 0.5) return {uint8_t(30), uint8_t(60 + 340 * t), uint8_t(220 - 40 * t)};
  return {uint8_t(30 + 450 * (t - 0.5)), uint8_t(230), uint8_t(200 - 360 * (t - 0.5))};
}
Col density_col(double d) {
  d = std::clamp(d, 0.0, 1.0);
  return {255, uint8_t(255 - 200 * d), uint8_t(255 - 220 * d)};
}

// What is drawn, as primitives in mm, shared by the SVG and PNG writers.
struct Stroke {
  std::vector<Vec2d> pts;
  Col c;
  double w;  // mm
  bool closed;
};
struct Cell {
  Vec2d lo;
  double s;
  Col c;
};

struct Picture {
  double x0, y0, pw, ph;  // one panel's origin and size (mm)
  std::vector<Stroke> strokes;
  std::vector<Cell> cells;
};

void rings(const geo::ExPolygons& es, Col c, double w, Vec2d off, std::vector<Stroke>& out) {
  for (const auto& e : es) {
    auto add = [&](const geo::Path& p) {
      Stroke s{{}, c, w, true};
      for (const auto& q : p) s.pts.push_back(geo::to_vec(q) + off);
      out.push_back(std::move(s));
    };
    add(e.contour);
    for (const auto& h : e.holes) add(h);
  }
}

Picture build(const CurvyLayerDebug& d) {
  Picture pic;
  const auto& g = d.grid;
  pic.x0 = g.x0;
  pic.y0 = g.y0;
  pic.pw = g.nx * g.cell;
  pic.ph = g.ny * g.cell;
  const double gapx = 2.0;
  const Vec2d A{0, 0}, Bp{pic.pw + gapx, 0}, Cp{0, -(pic.ph + gapx)}, Dp{pic.pw + gapx, -(pic.ph + gapx)};
  // T is clipped to the panel.
  geo::ExPolygon box;
  box.contour = {geo::to_point({g.x0, g.y0}), geo::to_point({g.x0 + pic.pw, g.y0}), geo::to_point({g.x0 + pic.pw, g.y0 + pic.ph}), geo::to_point({g.x0, g.y0 + pic.ph})};
  const geo::ExPolygons T = geo::intersection_ex(d.T, geo::ExPolygons{box});
  // (a) regions
  rings(d.S, {0, 150, 0}, 0.12, A, pic.strokes);
  rings(d.C, {160, 160, 160}, 0.08, A, pic.strokes);
  rings(T, {90, 90, 90}, 0.2, A, pic.strokes);
  rings(d.E, {20, 80, 230}, 0.12, A, pic.strokes);
  rings(d.O, {200, 0, 200}, 0.12, A, pic.strokes);
  // (b) D and B
  const int step = std::max(1, int(std::round(0.5 / g.cell)));
  for (int iy = 0; iy < g.ny; iy += step)
    for (int ix = 0; ix < g.nx; ix += step)
      pic.cells.push_back({Vec2d{g.x0 + ix * g.cell, g.y0 + iy * g.cell} + Bp, step * g.cell, density_col(d.D[g.index(ix, iy)])});
  rings(d.S, {0, 150, 0}, 0.1, Bp, pic.strokes);
  const int gs = std::max(1, int(std::round(1.0 / g.cell)));
  for (int iy = gs / 2; iy < g.ny; iy += gs)
    for (int ix = gs / 2; ix < g.nx; ix += gs) {
      const double a = d.angle[g.index(ix, iy)];
      const Vec2d c = g.center(ix, iy) + Bp;
      const Vec2d h{0.4 * std::cos(a), 0.4 * std::sin(a)};
      pic.strokes.push_back({{c - h, c + h}, {40, 40, 40}, 0.08, false});
    }
  // (c) streamlines in creation order
  rings(d.S, {0, 150, 0}, 0.1, Cp, pic.strokes);
  const double n = double(std::max<size_t>(1, d.lines.size()));
  for (const auto& l : d.lines) {
    Col c = ramp(l.order / n);
    if (l.seed == SeedKind::GapFill) c = {0, 170, 60};
    if (l.seed == SeedKind::Carried) c = {150, 150, 150};
    Stroke s{{}, c, 0.15, false};
    for (const auto& p : l.pts) s.pts.push_back(p + Cp);
    pic.strokes.push_back(std::move(s));
  }
  // Why each line stopped (as VTK's vtkEvenlySpacedStreamlines2D records it): a small ring
  // at each end that did not stop at the boundary; blue too close to another line (d_test),
  // magenta a turn sharper than pi/3, orange a near-singular field, black the length cap.
  for (const auto& l : d.lines) {
    if (l.pts.size() < 2) continue;
    for (const auto& [p, why] : {std::pair{l.pts.front(), l.stop_front}, std::pair{l.pts.back(), l.stop_back}}) {
      Col c{0, 0, 0};
      switch (why) {
        case StopReason::Boundary: continue;
        case StopReason::TooClose: c = {40, 90, 255}; break;
        case StopReason::SharpTurn: c = {220, 0, 220}; break;
        case StopReason::Singular: c = {255, 140, 0}; break;
        case StopReason::MaxLength: break;
      }
      Stroke ring{{}, c, 0.06, true};
      for (int k = 0; k < 8; ++k)
        ring.pts.push_back(p + Cp + Vec2d{0.12 * std::cos(k * kPi / 4), 0.12 * std::sin(k * kPi / 4)});
      pic.strokes.push_back(std::move(ring));
    }
  }
  // (d) lines and connectors
  rings(d.S, {0, 150, 0}, 0.1, Dp, pic.strokes);
  rings(T, {90, 90, 90}, 0.2, Dp, pic.strokes);
  for (const auto& l : d.lines) {
    Stroke s{{}, {30, 30, 30}, 0.15, false};
    for (const auto& p : l.pts) s.pts.push_back(p + Dp);
    pic.strokes.push_back(std::move(s));
  }
  for (const auto& c : d.connectors) {
    Stroke s{{}, {230, 0, 0}, 0.2, false};
    for (const auto& p : c) s.pts.push_back(p + Dp);
    pic.strokes.push_back(std::move(s));
  }
  for (const auto& t : d.teeth) {  // gap teeth, blue
    Stroke s{{}, {20, 90, 230}, 0.2, false};
    for (const auto& p : t) s.pts.push_back(p + Dp);
    pic.strokes.push_back(std::move(s));
  }
  pic.y0 -= pic.ph + gapx;
  pic.pw = 2 * pic.pw + gapx;
  pic.ph = 2 * pic.ph + gapx;
  return pic;
}

std::string hex(Col c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c.r, c.g, c.b);
  return b;
}

}  // namespace

std::string curvy_debug_svg(const CurvyLayerDebug& d) {
  const Picture p = build(d);
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << p.pw * 10 << "\" height=\"" << p.ph * 10
    << "\" viewBox=\"" << p.x0 << " " << -(p.y0 + p.ph) << " " << p.pw << " " << p.ph << "\">\n";
  o << "<title>curvy layer " << d.index << ": regions | D and B | streamlines by creation | paths, connectors red, gap teeth blue</title>\n";
  o << "<rect x=\"" << p.x0 << "\" y=\"" << -(p.y0 + p.ph) << "\" width=\"" << p.pw << "\" height=\"" << p.ph
    << "\" fill=\"white\"/>\n<g transform=\"scale(1,-1)\">\n";
  for (const auto& c : p.cells)
    o << "<rect x=\"" << c.lo.x << "\" y=\"" << c.lo.y << "\" width=\"" << c.s << "\" height=\"" << c.s << "\" fill=\""
      << hex(c.c) << "\"/>\n";
  for (const auto& s : p.strokes) {
    o << (s.closed ? "<polygon" : "<polyline") << " fill=\"none\" stroke=\"" << hex(s.c) << "\" stroke-width=\"" << s.w
      << "\" points=\"";
    for (const auto& q : s.pts) o << q.x << "," << q.y << " ";
    o << "\"/>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

void write_curvy_debug_png(const CurvyLayerDebug& d, const std::filesystem::path& path, double px_per_mm) {
  const Picture p = build(d);
  const int W = std::max(1, int(std::ceil(p.pw * px_per_mm))), H = std::max(1, int(std::ceil(p.ph * px_per_mm)));
  if (double(W) * H > 64e6) throw Error(ErrorKind::BadInput, "debug picture too large; use fewer px per mm");
  std::vector<uint8_t> img(size_t(W) * size_t(H) * 3, 255);
  auto px = [&](double x, double y) {
    return Vec2d{(x - p.x0) * px_per_mm, (p.y0 + p.ph - y) * px_per_mm};
  };
  auto put = [&](int x, int y, Col c) {
    if (x < 0 || y < 0 || x >= W || y >= H) return;
    uint8_t* q = &img[(size_t(y) * size_t(W) + size_t(x)) * 3];
    q[0] = c.r; q[1] = c.g; q[2] = c.b;
  };
  for (const auto& c : p.cells) {
    const Vec2d a = px(c.lo.x, c.lo.y + c.s), b = px(c.lo.x + c.s, c.lo.y);
    for (int y = int(a.y); y < int(std::ceil(b.y)); ++y)
      for (int x = int(a.x); x < int(std::ceil(b.x)); ++x) put(x, y, c.c);
  }
  for (const auto& s : p.strokes) {
    const double r = std::max(0.5, 0.5 * s.w * px_per_mm);
    const size_t m = s.pts.size();
    for (size_t k = 0; k + (s.closed ? 0 : 1) < m; ++k) {
      const Vec2d a = px(s.pts[k].x, s.pts[k].y), b = px(s.pts[(k + 1) % m].x, s.pts[(k + 1) % m].y);
      const int x0 = int(std::floor(std::min(a.x, b.x) - r)), x1 = int(std::ceil(std::max(a.x, b.x) + r));
      const int y0 = int(std::floor(std::min(a.y, b.y) - r)), y1 = int(std::ceil(std::max(a.y, b.y) + r));
      const Vec2d ab = b - a;
      const double l2 = dot(ab, ab);
      for (int y = std::max(0, y0); y <= std::min(H - 1, y1); ++y)
        for (int x = std::max(0, x0); x <= std::min(W - 1, x1); ++x) {
          const Vec2d q{x + 0.5, y + 0.5};
          const double t = l2 > 0 ? std::clamp(dot(q - a, ab) / l2, 0.0, 1.0) : 0.0;
          if (norm(q - (a + ab * t)) <= r) put(x, y, s.c);
        }
    }
  }
  write_png_rgb(path, W, H, img);
}

}  // namespace curvy
