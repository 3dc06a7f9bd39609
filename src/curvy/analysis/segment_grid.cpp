#include "curvy/analysis/detail/segment_grid.hpp"

#include <cmath>
#include <limits>

namespace curvy::detail {

namespace {
/// Squared lengths below this (mm²) are degenerate segments.
constexpr double kDegenerate2 = 1e-18;
/// The grid never has more cells than this; the cell grows instead.
constexpr double kMaxCells = 4e6;

/// {t : lo <= c0 + c1·t <= hi} intersected with [0, 1], as [t0, t1] (t0 > t1: empty).
ParamInterval linear_band(double c0, double c1, double lo, double hi) {
  if (std::abs(c1) < 1e-15) {
    if (c0 >= lo && c0 <= hi) return {0, 1};
    return {1, 0};
  }
  double a = (lo - c0) / c1, b = (hi - c0) / c1;
  if (a > b) std::swap(a, b);
  return {std::max(0.0, a), std::min(1.0, b)};
}

/// {t : |p0 + t·d − c| <= r} ∩ [0, 1].
ParamInterval disk(Vec2d p0, Vec2d d, Vec2d c, double r) {
  const Vec2d f = p0 - c;
  const double A = dot(d, d), B = 2 * dot(d, f), C = dot(f, f) - r * r;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return {1, 0};
  const double s = std::sqrt(disc);
  return {std::max(0.0, (-B - s) / (2 * A)), std::min(1.0, (-B + s) / (2 * A))};
}
}  // namespace

std::optional<ParamInterval> capsule_interval(Vec2d p0, Vec2d p1, Vec2d a, Vec2d b, double r) {
  if (r <= 0) return std::nullopt;
  const Vec2d d = p1 - p0;
  if (dot(d, d) < kDegenerate2) return std::nullopt;
  ParamInterval best{1, 0};
  auto take = [&best](ParamInterval iv) {
    if (iv.t0 > iv.t1) return;
    if (best.t0 > best.t1) best = iv;
    else best = {std::min(best.t0, iv.t0), std::max(best.t1, iv.t1)};
  };
  take(disk(p0, d, a, r));
  take(disk(p0, d, b, r));
  const Vec2d u = b - a;
  const double L2 = dot(u, u);
  if (L2 >= kDegenerate2) {
    const double L = std::sqrt(L2);
    // Projection onto a–b in [0, L] and distance from its line <= r: the capsule's rectangle.
    const ParamInterval along = linear_band(dot(p0 - a, u) / L, dot(d, u) / L, 0, L);
    const ParamInterval across = linear_band(cross(u, p0 - a) / L, cross(u, d) / L, -r, r);
    take({std::max(along.t0, across.t0), std::min(along.t1, across.t1)});
  }
  if (best.t0 > best.t1) return std::nullopt;
  return best;
}

std::optional<double> ray_hit(Vec2d o, Vec2d dir, Vec2d a, Vec2d b) {
  const Vec2d u = b - a;
  const double den = cross(dir, u);
  if (std::abs(den) < 1e-12) return std::nullopt;  // parallel: touching along it is no crossing
  const Vec2d w = a - o;
  const double t = cross(w, u) / den;
  const double s = cross(w, dir) / den;
  if (t < 0 || s < 0 || s > 1) return std::nullopt;
  return t;
}

double acute_angle_deg(Vec2d u, Vec2d v) {
  const double nu = norm(u), nv = norm(v);
  if (nu <= 0 || nv <= 0) return 0;
  const double c = std::min(1.0, std::abs(dot(u, v)) / (nu * nv));
  return rad_to_deg(std::acos(c));
}

SegmentGrid::SegmentGrid(const std::vector<PathSegment>& segs, std::vector<uint32_t> ids, double cell_mm)
    : segs_(segs), ids_(std::move(ids)), cell_(cell_mm) {
  if (ids_.empty()) return;
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (uint32_t id : ids_) {
    const PathSegment& s = segs_[id];
    xmin = std::min({xmin, s.a.x, s.b.x});
    xmax = std::max({xmax, s.a.x, s.b.x});
    ymin = std::min({ymin, s.a.y, s.b.y});
    ymax = std::max({ymax, s.a.y, s.b.y});
  }
  const double w = xmax - xmin + 1e-6, h = ymax - ymin + 1e-6;
  if (w * h / (cell_ * cell_) > kMaxCells) cell_ = std::sqrt(w * h / kMaxCells);
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>(std::floor(w / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(h / cell_)) + 1;
  const size_t cells = size_t(nx_) * size_t(ny_);
  start_.assign(cells + 1, 0);
  for (uint32_t id : ids_) cells_of(segs_[id], [&](size_t c) { ++start_[c + 1]; });
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (uint32_t id : ids_) cells_of(segs_[id], [&](size_t c) { items_[fill[c]++] = id; });
  seen_.assign(segs_.size(), 0);
}

template <class F>
void SegmentGrid::cells_of(const PathSegment& s, F&& f) const {
  // Each piece adds its cells; a cell touched by two consecutive pieces is listed once.
  const double len = norm(s.b - s.a);
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / cell_)));
  int px0 = -1, px1 = -2, py0 = -1, py1 = -2;  // the previous piece's cell range
  for (int k = 0; k < pieces; ++k) {
    const Vec2d p = s.a + (s.b - s.a) * (double(k) / pieces), q = s.a + (s.b - s.a) * (double(k + 1) / pieces);
    const int x0 = cx(std::min(p.x, q.x)), x1 = cx(std::max(p.x, q.x));
    const int y0 = cy(std::min(p.y, q.y)), y1 = cy(std::max(p.y, q.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (x >= px0 && x <= px1 && y >= py0 && y <= py1) continue;
        f(size_t(y) * size_t(nx_) + size_t(x));
      }
    px0 = x0;
    px1 = x1;
    py0 = y0;
    py1 = y1;
  }
}

}  // namespace curvy::detail
