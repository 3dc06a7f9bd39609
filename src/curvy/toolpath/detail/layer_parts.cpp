#include "curvy/toolpath/detail/layer_parts.hpp"

#include <algorithm>
#include <cmath>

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

// Gaps under the object, measured on the layer's paths as printed (join_layer: after the
// joining and the grazing cut), over the cells given (E^i_free).
void measure_gaps(const geo::RasterGrid& grid, const std::vector<uint8_t>& cells, const Lines& lines,
                  double d_max, double cell_mm, CurvyLayerReport& rep) {
  // Resampled at half a cell: stamp() marks the distance from points (every other one),
  // and the printed paths are simplified, with segments many cells long.
  const double step = 0.5 * grid.cell;
  std::vector<Streamline> as_printed(lines.size());
  for (size_t k = 0; k < lines.size(); ++k) {
    const auto& l = lines[k];
    auto& out = as_printed[k].pts;
    for (size_t j = 0; j < l.size(); ++j) {
      out.push_back(l[j]);
      if (j + 1 == l.size()) break;
      const int n = int(std::ceil(norm(l[j + 1] - l[j]) / step));
      for (int m = 1; m < n; ++m) out.push_back(l[j] + (l[j + 1] - l[j]) * (double(m) / n));
    }
  }
  // Distances out to d_max/2 first (a quarter of the work of the full radius); then,
  // only around the cells under the object left farther than that, out to the full
  // radius, from the points that can reach them.
  const double near_r = 0.5 * d_max + 2 * cell_mm, full_r = d_max + 2 * cell_mm;
  auto dist = distance_to_lines(grid, as_printed, near_r);
  Window window;
  for (size_t c = 0; c < dist.size(); ++c)
    if (cells[c] && double(dist[c]) >= near_r) window.add(grid.center(c), full_r);
  if (!window.empty()) {
    std::vector<Streamline> reach(1);
    // Every segment whose box meets the window, whole.
    for (const auto& sl : as_printed) {
      const auto& l = sl.pts;
      if (l.size() == 1 && window.meets(l[0], l[0])) reach.back().pts.push_back(l[0]);
      for (size_t k = 0; k + 1 < l.size(); ++k) {
        if (!window.meets(l[k], l[k + 1])) {
          if (!reach.back().pts.empty()) reach.emplace_back();
          continue;
        }
        if (reach.back().pts.empty()) reach.back().pts.push_back(l[k]);
        reach.back().pts.push_back(l[k + 1]);
      }
      if (!reach.back().pts.empty()) reach.emplace_back();
    }
    const auto far = distance_to_lines(grid, reach, full_r);
    for (size_t c = 0; c < dist.size(); ++c)
      if (double(dist[c]) >= near_r) dist[c] = far[c];
  }
  const double cell2 = grid.cell * grid.cell;
  for (size_t c = 0; c < dist.size(); ++c) {
    if (!cells[c]) continue;
    const double d = std::min(double(dist[c]), d_max + 2 * cell_mm);
    rep.max_gap_mm = std::max(rep.max_gap_mm, 2 * d);
    if (d > 0.5 * d_max + kGapSlackCells * grid.cell) rep.uncovered_mm2 += cell2;
  }
}

}  // namespace curvy::detail
