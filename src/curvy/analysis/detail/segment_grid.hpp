#pragma once
// A uniform grid over the segments of one layer, and the small exact
// segment/capsule/ray tests the analysis is built from.
#include <cstdint>
#include <optional>
#include <vector>

#include "curvy/analysis/layer_paths.hpp"

namespace curvy::detail {

/// Parameter interval [t0, t1] ⊆ [0, 1] along a segment.
struct ParamInterval {
  double t0 = 0, t1 = 0;
};

/// Where the segment p0→p1 lies within distance r of the segment a–b (the capsule of
/// radius r around it): an interval, since the capsule is convex; nullopt if nowhere.
std::optional<ParamInterval> capsule_interval(Vec2d p0, Vec2d p1, Vec2d a, Vec2d b, double r);

/// Distance t >= 0 along the ray o + t·dir (dir a unit vector) to the segment a–b, if hit.
std::optional<double> ray_hit(Vec2d o, Vec2d dir, Vec2d a, Vec2d b);

/// Acute angle between two directions, degrees in [0, 90].
double acute_angle_deg(Vec2d u, Vec2d v);

/// Uniform grid over a subset of a layer's segments. A segment is listed in every cell
/// that a piece of it (pieces no longer than a cell) touches, so long diagonal infill lines
/// do not fill their whole bounding box. Queries visit each candidate once.
class SegmentGrid {
 public:
  /// `ids` index into `segs`; the grid keeps a reference to `segs`.
  SegmentGrid(const std::vector<PathSegment>& segs, std::vector<uint32_t> ids, double cell_mm);
  bool empty() const { return ids_.empty(); }
  /// Calls f(id) once for every listed segment that may lie within r of segment p–q.
  template <class F>
  void visit(Vec2d p, Vec2d q, double r, F&& f) const {
    if (ids_.empty()) return;
    ++stamp_;
    const double len = norm(q - p);
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / cell_)));
    for (int k = 0; k < pieces; ++k) {
      const Vec2d s = p + (q - p) * (double(k) / pieces), e = p + (q - p) * (double(k + 1) / pieces);
      const int x0 = cx(std::min(s.x, e.x) - r), x1 = cx(std::max(s.x, e.x) + r);
      const int y0 = cy(std::min(s.y, e.y) - r), y1 = cy(std::max(s.y, e.y) + r);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const size_t c = size_t(y) * size_t(nx_) + size_t(x);
          for (uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
            const uint32_t id = items_[i];
            if (seen_[id] == stamp_) continue;
            seen_[id] = stamp_;
            f(id);
          }
        }
    }
  }

 private:
  int cx(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0_) / cell_)), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0_) / cell_)), 0, ny_ - 1); }
  template <class F>
  void cells_of(const PathSegment& s, F&& f) const;

  const std::vector<PathSegment>& segs_;
  std::vector<uint32_t> ids_;
  double cell_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<uint32_t> start_, items_;  ///< CSR: cell c lists items_[start_[c] .. start_[c+1])
  mutable std::vector<uint32_t> seen_;   ///< per segment: stamp of the last query that visited it
  mutable uint32_t stamp_ = 0;
};

}  // namespace curvy::detail
