#include "curvy/toolpath/detail/layer_parts.hpp"

#include <algorithm>

#include "curvy/toolpath/streamlines.hpp"

namespace curvy::detail {

using Lines = std::vector<std::vector<Vec2d>>;

// Points along the rings of E at `pitch` (the paper's first seed is "an
// arbitrary point on the boundary of E^i"; we offer the whole boundary, in order).
std::vector<Vec2d> boundary_seeds(const geo::ExPolygons& E, double pitch) {
  std::vector<Vec2d> out;
  auto ring = [&](const geo::Path& r) {
    double carry = 0;
    for (size_t k = 0; k < r.size(); ++k) {
      const Vec2d a = geo::to_vec(r[k]), b = geo::to_vec(r[(k + 1) % r.size()]);
      const double len = norm(b - a);
      double s = carry;
      for (; s < len; s += pitch) out.push_back(a + (b - a) * (s / len));
      carry = s - len;
    }
  };
  for (const auto& e : E) {
    ring(e.contour);
    for (const auto& h : e.holes) ring(h);
  }
  return out;
}

// Each island's part of `inner` (S shrunk by w/2): shrinking the islands one by one
// gives the same polygons, as shrunk islands never meet.
std::vector<geo::ExPolygons> split_by_island(const geo::ExPolygons& S, const geo::ExPolygons& inner) {
  std::vector<geo::ExPolygons> out(S.size());
  std::vector<geo::BBox2> boxes;
  for (const auto& island : S) boxes.push_back(geo::bbox(island));
  for (const auto& e : inner) {
    if (e.contour.empty()) continue;
    const geo::Point& a = e.contour.front();
    for (size_t k = 0; k < S.size(); ++k)
      if (a.X >= boxes[k].min_x && a.X <= boxes[k].max_x && a.Y >= boxes[k].min_y && a.Y <= boxes[k].max_y &&
          geo::contains(S[k], a)) {
        out[k].push_back(e);
        break;
      }
  }
  return out;
}

// Gaps under the object, measured on the layer's lines as placed and trimmed: before
// joining, so without the connectors and without what the grazing cut after joining
// takes out (a few pieces along perimeters; the figures lean optimistic by that much).
void measure_gaps(const geo::RasterGrid& grid, const std::vector<uint8_t>& in_e, double e_area, const Lines& trimmed,
                  double d_max, double cell_mm, CurvyLayerReport& rep) {
  std::vector<Streamline> as_printed(trimmed.size());
  for (size_t k = 0; k < trimmed.size(); ++k) as_printed[k].pts = trimmed[k];
  // Distances out to d_max/2 first (a quarter of the work of the full radius); then,
  // only around the cells under the object left farther than that, out to the full
  // radius, from the points that can reach them.
  const double near_r = 0.5 * d_max + 2 * cell_mm, full_r = d_max + 2 * cell_mm;
  auto dist = distance_to_lines(grid, as_printed, near_r);
  double fx0 = 1e300, fy0 = 1e300, fx1 = -1e300, fy1 = -1e300;
  for (size_t c = 0; c < dist.size(); ++c) {
    if (!in_e[c] || double(dist[c]) < near_r) continue;
    const Vec2d q = grid.center(c);
    fx0 = std::min(fx0, q.x); fy0 = std::min(fy0, q.y); fx1 = std::max(fx1, q.x); fy1 = std::max(fy1, q.y);
  }
  if (fx0 <= fx1) {
    fx0 -= full_r; fy0 -= full_r; fx1 += full_r; fy1 += full_r;
    std::vector<Streamline> reach(1);
    for (const auto& l : trimmed) {
      for (const Vec2d& q : l)
        if (q.x >= fx0 && q.x <= fx1 && q.y >= fy0 && q.y <= fy1) reach.back().pts.push_back(q);
      reach.emplace_back();
    }
    const auto far = distance_to_lines(grid, reach, full_r);
    for (size_t c = 0; c < dist.size(); ++c)
      if (double(dist[c]) >= near_r) dist[c] = far[c];
  }
  const double cell2 = grid.cell * grid.cell;
  rep.e_area_mm2 = e_area;
  for (size_t c = 0; c < dist.size(); ++c) {
    if (!in_e[c]) continue;
    const double d = std::min(double(dist[c]), d_max + 2 * cell_mm);
    rep.max_gap_mm = std::max(rep.max_gap_mm, 2 * d);
    if (d > 0.5 * d_max) rep.uncovered_mm2 += cell2;
  }
}

}  // namespace curvy::detail
