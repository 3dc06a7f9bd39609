#include "curvy/geometry/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace curvy::geo {

GridQueryScratch& query_scratch() {
  thread_local GridQueryScratch scratch;
  return scratch;
}

namespace {
/// Squared lengths below this (mm²) are degenerate segments.
constexpr double kDegenerate2 = 1e-18;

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
  // Boxes farther apart than r (with a relative margin far above round-off): no point
  // of one segment comes within r of the other. Most candidates of a grid query are these.
  const double m = r * (1 + 1e-9) + 1e-12;
  if (std::min(p0.x, p1.x) - std::max(a.x, b.x) > m || std::min(a.x, b.x) - std::max(p0.x, p1.x) > m ||
      std::min(p0.y, p1.y) - std::max(a.y, b.y) > m || std::min(a.y, b.y) - std::max(p0.y, p1.y) > m)
    return std::nullopt;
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

namespace {
double point_segment_distance(Vec2d p, Vec2d a, Vec2d b) {
  const Vec2d u = b - a;
  const double L2 = dot(u, u);
  const double t = L2 < kDegenerate2 ? 0.0 : std::clamp(dot(p - a, u) / L2, 0.0, 1.0);
  return norm(p - (a + u * t));
}
}  // namespace

double segment_distance(Vec2d p0, Vec2d p1, Vec2d a, Vec2d b) {
  // Proper crossing: the ends of each lie strictly on both sides of the other.
  const double d1 = cross(p1 - p0, a - p0), d2 = cross(p1 - p0, b - p0);
  const double d3 = cross(b - a, p0 - a), d4 = cross(b - a, p1 - a);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0;
  return std::min({point_segment_distance(p0, a, b), point_segment_distance(p1, a, b),
                   point_segment_distance(a, p0, p1), point_segment_distance(b, p0, p1)});
}

std::optional<double> ray_hit(Vec2d o, Vec2d dir, Vec2d a, Vec2d b, double end_tol_mm) {
  const Vec2d u = b - a;
  const double den = cross(dir, u);
  if (std::abs(den) < 1e-12) return std::nullopt;  // parallel: touching along it is no crossing
  const Vec2d w = a - o;
  const double t = cross(w, u) / den;
  const double s = cross(w, dir) / den;
  const double ds = end_tol_mm / norm(u);
  if (t < 0 || s < -ds || s > 1 + ds) return std::nullopt;
  return t;
}

double acute_angle_deg(Vec2d u, Vec2d v) {
  const double nu = norm(u), nv = norm(v);
  if (nu <= 0 || nv <= 0) return 0;
  const double c = std::min(1.0, std::abs(dot(u, v)) / (nu * nv));
  return rad_to_deg(std::acos(c));
}

}  // namespace curvy::geo
