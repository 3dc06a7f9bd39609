#include "curvy/print/detail/geom.hpp"

#include <algorithm>

namespace curvy::print_detail {

double seg_dist2(const geo::Point& p, const geo::Point& a, const geo::Point& b) {
  const double dx = double(b.X - a.X), dy = double(b.Y - a.Y);
  const double px = double(p.X - a.X), py = double(p.Y - a.Y);
  const double l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp((px * dx + py * dy) / l2, 0.0, 1.0) : 0.0;
  const double ex = px - t * dx, ey = py - t * dy;
  return ex * ex + ey * ey;
}

static double ring_dist2(const geo::Path& ring, const geo::Point& p) {
  double best = 1e300;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    best = std::min(best, seg_dist2(p, ring[j], ring[i]));
  return best;
}

bool inside_or_near(const geo::ExPolygons& region, const geo::Point& p, double tol_units) {
  if (geo::contains(region, p)) return true;
  const double tol2 = tol_units * tol_units;
  for (const auto& e : region) {
    if (e.contour.empty()) continue;
    const geo::BBox2 b = geo::bbox(e.contour);
    const auto t = static_cast<geo::Coord>(std::ceil(tol_units));
    if (p.X < b.min_x - t || p.X > b.max_x + t || p.Y < b.min_y - t || p.Y > b.max_y + t) continue;
    if (ring_dist2(e.contour, p) <= tol2) return true;
    for (const auto& h : e.holes)
      if (!h.empty() && ring_dist2(h, p) <= tol2) return true;
  }
  return false;
}

size_t nearest_vertex(const geo::Path& ring, const geo::Point& p) {
  size_t best = 0;
  double bd = 1e300;
  for (size_t i = 0; i < ring.size(); ++i) {
    const double d = geo::dist2(ring[i], p);
    if (d < bd) { bd = d; best = i; }
  }
  return best;
}

geo::Path rotated(const geo::Path& ring, size_t start) {
  geo::Path out;
  out.reserve(ring.size());
  for (size_t i = 0; i < ring.size(); ++i) out.push_back(ring[(start + i) % ring.size()]);
  return out;
}

geo::Path convex_hull(const geo::ExPolygons& es) {
  std::vector<geo::Point> pts;
  for (const auto& e : es) pts.insert(pts.end(), e.contour.begin(), e.contour.end());
  std::sort(pts.begin(), pts.end(), [](const geo::Point& a, const geo::Point& b) {
    return a.X < b.X || (a.X == b.X && a.Y < b.Y);
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  auto cross = [](const geo::Point& o, const geo::Point& a, const geo::Point& b) {
    return double(a.X - o.X) * double(b.Y - o.Y) - double(a.Y - o.Y) * double(b.X - o.X);
  };
  // Andrew's monotone chain.
  geo::Path hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace curvy::print_detail
