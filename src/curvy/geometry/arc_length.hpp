#pragma once
// Arc length along a polyline or a closed ring: the vertices' cumulative lengths, and the
// point at a given length. One sampler for the grazing cut (along a support line) and the
// connectors that follow the domain's boundary (along a ring).
#include <algorithm>
#include <cstddef>
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy::geo {

/// cum[k] = arc length at pts[k]; for a closed ring one more entry, the perimeter (the
/// closing edge back to pts[0]).
inline std::vector<double> cumulative_lengths(const std::vector<Vec2d>& pts, bool closed = false) {
  std::vector<double> cum;
  cum.reserve(pts.size() + 1);
  if (pts.empty()) return cum;
  cum.push_back(0);
  for (size_t k = 1; k < pts.size(); ++k) cum.push_back(cum.back() + norm(pts[k] - pts[k - 1]));
  if (closed) cum.push_back(cum.back() + norm(pts.front() - pts.back()));
  return cum;
}

/// Where arc length s lies: on edge `edge` (pts[edge] to the next vertex, the first one
/// after the last on a ring) at `point`.
struct ArcPoint {
  Vec2d point;
  size_t edge = 0;
};

/// The point at arc length s (clamped to the ends) of pts with lengths cum from
/// cumulative_lengths (open or closed: cum has one entry more on a ring). A single point is
/// its own every point (edge 0); pts must not be empty.
inline ArcPoint point_at_arc(const std::vector<Vec2d>& pts, const std::vector<double>& cum, double s) {
  if (pts.size() < 2) return {pts.front(), 0};
  const size_t k = size_t(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());  // first vertex beyond s
  if (k == 0) return {pts.front(), 0};
  if (k >= cum.size()) return {cum.size() > pts.size() ? pts.front() : pts.back(), cum.size() - 2};
  const Vec2d a = pts[k - 1], b = pts[k % pts.size()];
  const double len = cum[k] - cum[k - 1];
  return {len > 0 ? a + (b - a) * ((s - cum[k - 1]) / len) : b, k - 1};
}

}  // namespace curvy::geo
