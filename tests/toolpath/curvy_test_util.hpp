#pragma once
// Helpers for the curvy pattern tests: synthetic support polygons (a rectangle,
// a disc, an L), one synthetic layer built the way the pipeline builds it
// (grid, B, D, the line domain S shrunk by half a line width), and exact
// distances from points to polylines (the tests measure on the segments, not on
// the implementation's own point samples or grids).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "curvy/geometry/polygon.hpp"
#include "curvy/toolpath/bidirectional_field.hpp"
#include "curvy/toolpath/connect_streamlines.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"
#include "curvy/geometry/raster_grid.hpp"
#include "curvy/toolpath/streamlines.hpp"

namespace curvy::curvy_test {

using Polyline = std::vector<Vec2d>;

inline geo::ExPolygons polygon(const std::vector<Vec2d>& pts) {
  geo::Path p;
  for (const auto& v : pts) p.push_back(geo::to_point(v));
  return geo::union_ex(geo::Paths{p});
}
inline geo::ExPolygons rect(double x0, double y0, double x1, double y1) {
  return polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}
inline geo::ExPolygons disc(double cx, double cy, double r, int n = 128) {
  std::vector<Vec2d> pts;
  for (int k = 0; k < n; ++k) pts.push_back({cx + r * std::cos(2 * kPi * k / n), cy + r * std::sin(2 * kPi * k / n)});
  return polygon(pts);
}
/// An L: a 30 x 10 foot and a 10 x 30 leg (one reflex corner at (10, 10)).
inline geo::ExPolygons l_shape() { return polygon({{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 30}, {0, 30}}); }

/// Acute angle (degrees, [0, 90]) between the lines along u and v (sign ignored).
inline double line_angle_deg(const Vec2d& u, const Vec2d& v) {
  const double c = std::abs(dot(u, v)) / (norm(u) * norm(v));
  return rad_to_deg(std::acos(std::clamp(c, 0.0, 1.0)));
}
inline Vec2d dir(double rad) { return {std::cos(rad), std::sin(rad)}; }

inline double seg_dist(const Vec2d& p, const Vec2d& a, const Vec2d& b, Vec2d* closest = nullptr) {
  const Vec2d ab = b - a;
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  const Vec2d q = a + ab * t;
  if (closest) *closest = q;
  return norm(p - q);
}

inline double polyline_length(const Polyline& l) {
  double s = 0;
  for (size_t k = 1; k < l.size(); ++k) s += norm(l[k] - l[k - 1]);
  return s;
}

/// Points every `step` mm along a polyline (its first point included).
inline std::vector<Vec2d> resample(const Polyline& l, double step) {
  std::vector<Vec2d> out;
  if (l.empty()) return out;
  out.push_back(l.front());
  double carry = step;
  for (size_t k = 1; k < l.size(); ++k) {
    const Vec2d a = l[k - 1], b = l[k];
    const double len = norm(b - a);
    double s = carry;
    for (; s <= len; s += step) out.push_back(a + (b - a) * (s / len));
    carry = s - len;
  }
  return out;
}

/// Segments of many polylines bucketed on a uniform grid: exact distance from a
/// point to the nearest segment of a polyline other than a given one.
class LineIndex {
 public:
  LineIndex(const std::vector<Polyline>& lines, double cell) : cell_(cell) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& l : lines)
      for (const auto& p : l) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
    if (x0 > x1) { x0 = y0 = 0; x1 = y1 = 1; }
    x0_ = x0 - cell; y0_ = y0 - cell;
    nx_ = int((x1 - x0_) / cell) + 2;
    ny_ = int((y1 - y0_) / cell) + 2;
    b_.resize(size_t(nx_) * size_t(ny_));
    for (size_t li = 0; li < lines.size(); ++li)
      for (size_t k = 1; k < lines[li].size(); ++k) {
        const Vec2d a = lines[li][k - 1], b = lines[li][k];
        const uint32_t id = uint32_t(segs_.size());
        segs_.push_back({a, b, int(li)});
        for (int y = by(std::min(a.y, b.y)); y <= by(std::max(a.y, b.y)); ++y)
          for (int x = bx(std::min(a.x, b.x)); x <= bx(std::max(a.x, b.x)); ++x) b_[size_t(y) * size_t(nx_) + size_t(x)].push_back(id);
      }
  }
  /// Calls f(line, distance, closest point) once per segment within r of p (lines other than `exclude`).
  void each_within(const Vec2d& p, double r, int exclude, const std::function<void(int, double, Vec2d)>& f) const {
    const int rr = int(std::ceil(r / cell_));
    const int cx = bx(p.x), cy = by(p.y);
    for (int y = std::max(0, cy - rr); y <= std::min(ny_ - 1, cy + rr); ++y)
      for (int x = std::max(0, cx - rr); x <= std::min(nx_ - 1, cx + rr); ++x)
        for (uint32_t s : b_[size_t(y) * size_t(nx_) + size_t(x)]) {
          const Seg& sg = segs_[s];
          if (sg.line == exclude) continue;
          Vec2d q;
          const double d = seg_dist(p, sg.a, sg.b, &q);
          if (d <= r) f(sg.line, d, q);
        }
  }
  /// Distance to the nearest segment of another line within r (infinity if none).
  double nearest(const Vec2d& p, double r, int exclude = -1, int* line = nullptr, Vec2d* at = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    each_within(p, r, exclude, [&](int l, double d, Vec2d q) {
      if (d < best) { best = d; if (line) *line = l; if (at) *at = q; }
    });
    return best;
  }
  /// The segments (a, b) of all lines, for crossing tests.
  template <class F>
  void each_segment_near(const Vec2d& a, const Vec2d& b, F f) const {
    for (int y = by(std::min(a.y, b.y)); y <= by(std::max(a.y, b.y)); ++y)
      for (int x = bx(std::min(a.x, b.x)); x <= bx(std::max(a.x, b.x)); ++x)
        for (uint32_t s : b_[size_t(y) * size_t(nx_) + size_t(x)]) f(segs_[s].a, segs_[s].b, segs_[s].line);
  }

 private:
  struct Seg {
    Vec2d a, b;
    int line;
  };
  int bx(double x) const { return std::clamp(int((x - x0_) / cell_), 0, nx_ - 1); }
  int by(double y) const { return std::clamp(int((y - y0_) / cell_), 0, ny_ - 1); }
  double cell_, x0_ = 0, y0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<Seg> segs_;
  std::vector<std::vector<uint32_t>> b_;
};

/// The rings of an ExPolygons as closed polylines (first point repeated at the end).
inline std::vector<Polyline> rings_of(const geo::ExPolygons& es) {
  std::vector<Polyline> out;
  auto add = [&](const geo::Path& r) {
    Polyline l;
    for (const auto& p : r) l.push_back(geo::to_vec(p));
    if (!l.empty()) l.push_back(l.front());
    out.push_back(std::move(l));
  };
  for (const auto& e : es) {
    add(e.contour);
    for (const auto& h : e.holes) add(h);
  }
  return out;
}

/// Vertices of the rings where the boundary turns by at least min_turn_deg (the corners).
inline std::vector<Vec2d> corners_of(const geo::ExPolygons& es, double min_turn_deg) {
  std::vector<Vec2d> out;
  for (const auto& r : rings_of(es)) {
    const size_t n = r.size() - 1;  // closed: last = first
    for (size_t k = 0; k < n; ++k) {
      const Vec2d a = r[(k + n - 1) % n], b = r[k], c = r[(k + 1) % n];
      const Vec2d u = b - a, v = c - b;
      const double turn = rad_to_deg(std::abs(std::atan2(cross(u, v), dot(u, v))));
      if (turn >= min_turn_deg) out.push_back(b);
    }
  }
  return out;
}

inline geo::Paths to_paths(const std::vector<Polyline>& lines) {
  geo::Paths out;
  for (const auto& l : lines) {
    geo::Path p;
    for (const auto& v : l) {
      const geo::Point q = geo::to_point(v);
      if (p.empty() || p.back() != q) p.push_back(q);
    }
    if (p.size() >= 2) out.push_back(std::move(p));
  }
  return out;
}
inline std::vector<Polyline> to_polylines(const geo::Paths& paths) {
  std::vector<Polyline> out;
  for (const auto& p : paths) {
    Polyline l;
    for (const auto& q : p) l.push_back(geo::to_vec(q));
    out.push_back(std::move(l));
  }
  return out;
}

/// One synthetic support layer with S = E, built the way the pipeline builds it:
/// the field's grid (0.2 mm cells), B over S, the line domain (S shrunk by half
/// a 0.4 mm line width) and a density field D.
struct SyntheticLayer {
  geo::ExPolygons S, inner;
  geo::RasterGrid g;
  BidirectionalField B;
  std::vector<uint8_t> dom;
  std::vector<float> D;
  double d_min = 0.6, d_max = 2.0;
  SpacingField spacing() const { return SpacingField{&g, &D, d_min, d_max}; }
  double d_sep(double Dv) const { return d_min + (1 - Dv) * (d_max - d_min); }
};

constexpr double kCell = 0.2;
constexpr double kWidth = 0.4;

inline InfillDirections one_direction(double f_rad) {
  InfillDirections f;
  f.per_island_rad = std::vector<double>(8, f_rad);
  f.fallback_rad = f_rad;
  f.c_rad = f_rad;
  return f;
}

inline SyntheticLayer make_layer(const geo::ExPolygons& S, double f_rad, const std::function<float(Vec2d)>& D,
                                 FieldRepresentation rep = FieldRepresentation::DoubledAngle, double tw = 2.0) {
  SyntheticLayer L;
  L.S = S;
  L.inner = geo::offset_ex(S, -kWidth / 2);
  L.g = geo::RasterGrid::covering(geo::bbox(S), kCell, 2 * kCell);
  FieldOptions fo;
  fo.transition_width_mm = tw;
  fo.representation = rep;
  L.B = BidirectionalField(L.g, S, S, one_direction(f_rad), fo);
  L.dom = geo::rasterize(L.g, L.inner);
  L.D.resize(L.g.size());
  for (size_t i = 0; i < L.g.size(); ++i) L.D[i] = D(L.g.center(i));
  return L;
}

/// The pipeline's streamline options for d_max = 2, d_min = 0.3 d_max (the defaults).
inline StreamlineOptions pipeline_streamline_options() { return curvy_streamline_options(CurvyOptions{}); }
/// The pipeline's joining options for d_max = 2.
inline ConnectOptions pipeline_connect_options(JoinMethod m) {
  ConnectOptions c = curvy_connect_options(CurvyOptions{});
  c.method = m;
  return c;
}

inline std::vector<Polyline> points_of(const std::vector<Streamline>& ls) {
  std::vector<Polyline> out;
  for (const auto& l : ls) out.push_back(l.pts);
  return out;
}

/// Lines trimmed to the line domain as the pipeline does (short pieces dropped).
inline std::vector<Polyline> trimmed(const std::vector<Streamline>& ls, const geo::ExPolygons& inner, double min_len) {
  std::vector<Polyline> out;
  for (auto& l : to_polylines(geo::intersection_polylines(to_paths(points_of(ls)), inner)))
    if (polyline_length(l) >= min_len) out.push_back(std::move(l));
  return out;
}

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

/// Checks one joining result against its lines and domain; failures name `what`.
inline void check_connectors(const std::vector<Polyline>& lines, const geo::ExPolygons& domain, const ConnectResult& r,
                      const std::string& what) {
  const LineIndex line_idx(lines, 1.0);
  size_t crossings = 0, straight_crossings = 0, connector_crossings = 0, over_end = 0, outside = 0;
  const auto grown = geo::offset_ex(domain, 0.01);
  std::vector<Vec2d> ends;
  for (const auto& l : lines) {
    ends.push_back(l.front());
    ends.push_back(l.back());
  }
  for (size_t c = 0; c < r.connectors.size(); ++c) {
    const auto& con = r.connectors[c];
    ASSERT_GE(con.size(), 2u) << what;
    for (size_t k = 1; k < con.size(); ++k) {
      const Vec2d a = con[k - 1], b = con[k];
      line_idx.each_segment_near(a, b, [&](Vec2d p, Vec2d q, int) {
        // Where the connector meets its own lines' ends it touches them; the
        // trim leaves those ends within rounding of the ring, on either side of
        // it, so a "crossing" there within 0.01 mm of the connector's ends is a touch.
        bool x = segments_cross(a, b, p, q);
        if (x) {
          const double t = cross(p - a, q - p) / cross(b - a, q - p);
          const Vec2d X = a + (b - a) * t;
          if (norm(X - con.front()) < 0.01 || norm(X - con.back()) < 0.01) x = false;
        }
        crossings += x;
        straight_crossings += x && con.size() == 2;
      });
      for (size_t o = c + 1; o < r.connectors.size(); ++o)
        for (size_t m = 1; m < r.connectors[o].size(); ++m)
          connector_crossings += segments_cross(a, b, r.connectors[o][m - 1], r.connectors[o][m]);
    }
    for (const Vec2d& q : resample(con, 0.1))
      if (!geo::contains(grown, geo::to_point(q))) ++outside;
    for (const Vec2d& q : con)
      if (!geo::contains(grown, geo::to_point(q))) ++outside;
    // Another line's end on the connector: the connector would print over it.
    for (const Vec2d& e : ends) {
      if (norm(e - con.front()) < 1e-3 || norm(e - con.back()) < 1e-3) continue;
      for (size_t k = 1; k < con.size(); ++k)
        if (seg_dist(e, con[k - 1], con[k]) < 0.01) { ++over_end; break; }
    }
  }
  EXPECT_EQ(crossings, 0u) << what << ": connector segments crossing a streamline (" << straight_crossings
                           << " of them by straight connectors, the rest by boundary-following ones)";
  EXPECT_EQ(connector_crossings, 0u) << what << ": connectors crossing each other";
  // FAILS against 6c6606a (implementation, not test): 1-4 connectors per case on disc, holed, rect D1 and anchor layer 0.
  EXPECT_EQ(over_end, 0u) << what << ": connectors running over another line's end";
  EXPECT_EQ(outside, 0u) << what << ": connector points outside the domain";
  // The paths are the lines, each once, joined by the connectors.
  double lines_len = 0, con_len = 0, path_len = 0;
  for (const auto& l : lines) lines_len += polyline_length(l);
  for (const auto& c : r.connectors) con_len += polyline_length(c);
  for (const auto& p : r.paths) path_len += polyline_length(p);
  EXPECT_NEAR(path_len, lines_len + con_len, 1e-6 * (lines_len + con_len) + 1e-6) << what;
  EXPECT_EQ(r.paths.size() + r.connectors.size(), lines.size()) << what << ": every connector joins two paths into one";
  EXPECT_EQ(r.straight + r.along_boundary, r.connectors.size()) << what;
}

}  // namespace curvy::curvy_test
