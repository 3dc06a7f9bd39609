#pragma once
// A uniform grid over a set of 2D segments (mm, double), and the small exact
// segment/capsule/ray tests used with it (the support analysis is built from them).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <type_traits>
#include <vector>

#include "curvy/core/assert.hpp"
#include "curvy/core/vec.hpp"

namespace curvy::geo {

/// Parameter interval [t0, t1] ⊆ [0, 1] along a segment.
struct ParamInterval {
  double t0 = 0, t1 = 0;
};

/// Where the segment p0→p1 lies within distance r of the segment a–b (the capsule of
/// radius r around it): an interval, since the capsule is convex; nullopt if nowhere.
std::optional<ParamInterval> capsule_interval(Vec2d p0, Vec2d p1, Vec2d a, Vec2d b, double r);

/// Smallest distance between the segments p0–p1 and a–b (0 when they cross).
double segment_distance(Vec2d p0, Vec2d p1, Vec2d a, Vec2d b);

/// Distance t >= 0 along the ray o + t·dir (dir a unit vector) to the segment a–b, if hit.
/// The segment counts as `end_tol_mm` longer at both ends, so a ray through an end is a
/// hit whatever the round-off.
std::optional<double> ray_hit(Vec2d o, Vec2d dir, Vec2d a, Vec2d b, double end_tol_mm = 0);

/// Acute angle between two directions, degrees in [0, 90].
double acute_angle_deg(Vec2d u, Vec2d v);
/// A support line crossing an object's perimeter at this acute angle or more crosses it
/// steeply (the paper's aim, Sec. 3.4.1): what `curvy analyze` counts, what the grazing cut,
/// the connectors' keep-clear and the gap teeth keep to by default.
inline constexpr double kSteepCrossingDeg = 30.0;

/// The scratch a query uses to visit each candidate once: per segment id, the stamp of the
/// last query that visited it. One per thread (query_scratch), shared by every grid that
/// thread queries: stamps only grow, so a mark left by another grid's query never matches.
struct GridQueryScratch {
  std::vector<uint32_t> seen;
  uint32_t stamp = 0;
  bool busy = false;  ///< a query runs (its callback must not start another on this thread)
  /// A fresh stamp for a query over ids below `n`.
  uint32_t begin(size_t n) {
    CURVY_ASSERT(!busy, "a SegmentGrid query's callback started another query on the same thread");
    busy = true;
    if (seen.size() < n) seen.resize(n, 0);
    if (++stamp == 0) {  // wrapped: forget every mark
      std::fill(seen.begin(), seen.end(), 0);
      stamp = 1;
    }
    return stamp;
  }
};
/// This thread's scratch.
GridQueryScratch& query_scratch();

/// One query's use of this thread's scratch, for ids below n: first(id) is true the first
/// time the query meets id. The query ends however its scope is left (a return, an exception).
class GridQuery {
 public:
  explicit GridQuery(size_t n) : s_(query_scratch()), stamp_(s_.begin(n)), seen_(s_.seen.data()) {}
  ~GridQuery() { s_.busy = false; }
  GridQuery(const GridQuery&) = delete;
  GridQuery& operator=(const GridQuery&) = delete;
  bool first(uint32_t id) {
    if (seen_[id] == stamp_) return false;
    seen_[id] = stamp_;
    return true;
  }

 private:
  GridQueryScratch& s_;
  uint32_t stamp_;
  uint32_t* seen_;
};

/// Uniform grid over a subset of a list of segments. A segment is listed in every cell
/// that a piece of it (pieces no longer than a cell) touches, so long diagonal infill lines
/// do not fill their whole bounding box. Queries visit each candidate once. The grid is
/// immutable once built: threads may query one grid at the same time.
class SegmentGrid {
 public:
  /// `ids` index into `segs`, whose elements have their ends as Vec2d members a and b;
  /// the grid does not keep `segs`.
  template <class Segment>
  SegmentGrid(const std::vector<Segment>& segs, std::vector<uint32_t> ids, double cell_mm);
  bool empty() const { return ids_.empty(); }
  /// The cell size in use: at least the one asked for, larger when the extent is huge.
  double cell_mm() const { return cell_; }
  /// Calls f(id) once for every listed segment that may lie within r of segment p–q.
  /// When f returns bool, true stops the visit (a test that has its answer).
  template <class F>
  void visit(Vec2d p, Vec2d q, double r, F&& f) const {
    if (ids_.empty()) return;
    // Only the part of p-q within r (and a cell) of the grid can come near a listed
    // segment: a segment longer than kClipMm (1 m, longer than any real move) is clipped to that box
    // first, so one 1e75 mm long costs a few pieces, not 2^17 pieces clamped onto the
    // grid's rim (a hostile file's huge arc would take seconds). Shorter ones are left exactly as they are.
    if (norm(q - p) > kClipMm && !clip_to_grid(p, q, r + cell_)) return;
    GridQuery query(segment_count_);
    const double len = norm(q - p);
    const int pieces = pieces_of(len);
    for (int k = 0; k < pieces; ++k) {
      const Vec2d s = p + (q - p) * (double(k) / pieces), e = p + (q - p) * (double(k + 1) / pieces);
      const int x0 = cx(std::min(s.x, e.x) - r), x1 = cx(std::max(s.x, e.x) + r);
      const int y0 = cy(std::min(s.y, e.y) - r), y1 = cy(std::max(s.y, e.y) + r);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const size_t c = size_t(y) * size_t(nx_) + size_t(x);
          for (uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
            const uint32_t id = items_[i];
            if (!query.first(id)) continue;
            if constexpr (std::is_same_v<std::invoke_result_t<F&, uint32_t>, bool>) {
              if (f(id)) return;
            } else {
              f(id);
            }
          }
        }
    }
  }

 private:
  // Clamped as doubles, then cast: coordinates far outside the grid (or 1e300 ones) stay defined.
  static int clamp_index(double c, int n) { return c > 0 ? (c < n - 1 ? static_cast<int>(c) : n - 1) : 0; }
  int cx(double x) const { return clamp_index(std::floor((x - x0_) / cell_), nx_); }
  int cy(double y) const { return clamp_index(std::floor((y - y0_) / cell_), ny_); }
  /// Queries longer than this (mm) are clipped to the grid before they are cut in pieces.
  static constexpr double kClipMm = 1e3;
  /// Clips p-q to the grid's box grown by `margin` (Liang-Barsky, from the end nearer the
  /// grid, so the clipped points keep its precision); false when it misses the box.
  bool clip_to_grid(Vec2d& p, Vec2d& q, double margin) const {
    const Vec2d mid{x0_ + nx_ * cell_ / 2, y0_ + ny_ * cell_ / 2};
    if (norm(q - mid) < norm(p - mid)) return clip_to_grid(q, p, margin);  // parametrise from the near end
    return clip_from(p, q, margin);
  }
  bool clip_from(Vec2d& p, Vec2d& q, double margin) const {
    const double bx0 = x0_ - margin, by0 = y0_ - margin;
    const double bx1 = x0_ + nx_ * cell_ + margin, by1 = y0_ + ny_ * cell_ + margin;
    if (p.x >= bx0 && p.x <= bx1 && p.y >= by0 && p.y <= by1 && q.x >= bx0 && q.x <= bx1 && q.y >= by0 &&
        q.y <= by1)
      return true;  // inside: unchanged
    double t0 = 0, t1 = 1;
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double pe[4] = {-dx, dx, -dy, dy}, qe[4] = {p.x - bx0, bx1 - p.x, p.y - by0, by1 - p.y};
    for (int k = 0; k < 4; ++k) {
      if (pe[k] == 0) {
        if (qe[k] < 0) return false;
        continue;
      }
      const double t = qe[k] / pe[k];
      if (pe[k] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
    if (!(t0 <= t1)) return false;  // NaN coordinates
    const Vec2d a = p + (q - p) * t0, b = p + (q - p) * t1;
    p = a;
    q = b;
    return true;
  }
  /// Pieces no longer than a cell, at most twice the cells along an axis.
  int pieces_of(double len) const {
    const double n = std::ceil(len / cell_);
    return n > 1 ? (n < 2 * kMaxAxisCells ? static_cast<int>(n) : static_cast<int>(2 * kMaxAxisCells)) : 1;
  }
  template <class F>
  void cells_of(Vec2d a, Vec2d b, F&& f) const;

  /// The grid never has more cells than this; the cell grows instead.
  static constexpr double kMaxCells = 4e6;
  /// Nor more than this many per segment listed, when that is more than kMinCapCells
  /// (a 64 x 64 mm layer at 1 mm cells always gets its cells; a layer of one line, 4096
  /// cells, not the 65536 that made 1001 layers of one hostile line each clear 0.5 GB).
  static constexpr double kCellsPerSegment = 16, kMinCapCells = 1 << 12;
  /// Nor more than this along one axis (a segment 1e49 mm long and 1 um wide).
  static constexpr double kMaxAxisCells = 1 << 16;

  std::vector<uint32_t> ids_;
  double cell_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<uint32_t> start_, items_;  ///< CSR: cell c lists items_[start_[c] .. start_[c+1])
  size_t segment_count_ = 0;             ///< ids are below this (the query scratch's size)
};

template <class Segment>
SegmentGrid::SegmentGrid(const std::vector<Segment>& segs, std::vector<uint32_t> ids, double cell_mm)
    : ids_(std::move(ids)), cell_(cell_mm) {
  if (ids_.empty()) return;
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (uint32_t id : ids_) {
    const Segment& s = segs[id];
    xmin = std::min({xmin, s.a.x, s.b.x});
    xmax = std::max({xmax, s.a.x, s.b.x});
    ymin = std::min({ymin, s.a.y, s.b.y});
    ymax = std::max({ymax, s.a.y, s.b.y});
  }
  const double w = xmax - xmin + 1e-6, h = ymax - ymin + 1e-6;
  // Cells beyond a few per segment only cost memory to clear: a layer of three 26 m lines
  // (hostile G-code) gets 2^16 cells, not 4 million.
  const double max_cells = std::min(kMaxCells, std::max(kMinCapCells, kCellsPerSegment * double(ids_.size())));
  // Nor more along one axis than in all (a line 1e35 mm long and 6 mm wide: 4096 cells, not 65536).
  const double axis_cells = std::min(kMaxAxisCells, max_cells);
  cell_ = std::max({cell_, std::sqrt(w) * std::sqrt(h / max_cells), w / axis_cells, h / axis_cells});
  if (!std::isfinite(cell_)) cell_ = std::numeric_limits<double>::max();  // extents of 1e308 mm
  x0_ = xmin;
  y0_ = ymin;
  nx_ = clamp_index(std::floor(w / cell_), int(kMaxAxisCells)) + 1;
  ny_ = clamp_index(std::floor(h / cell_), int(kMaxAxisCells)) + 1;
  const size_t cells = size_t(nx_) * size_t(ny_);
  start_.assign(cells + 1, 0);
  for (uint32_t id : ids_) cells_of(segs[id].a, segs[id].b, [&](size_t c) { ++start_[c + 1]; });
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (uint32_t id : ids_) cells_of(segs[id].a, segs[id].b, [&](size_t c) { items_[fill[c]++] = id; });
  segment_count_ = segs.size();
}

template <class F>
void SegmentGrid::cells_of(Vec2d a, Vec2d b, F&& f) const {
  // Each piece adds its cells; a cell touched by two consecutive pieces is listed once.
  const double len = norm(b - a);
  const int pieces = pieces_of(len);
  int px0 = -1, px1 = -2, py0 = -1, py1 = -2;  // the previous piece's cell range
  for (int k = 0; k < pieces; ++k) {
    const Vec2d p = a + (b - a) * (double(k) / pieces), q = a + (b - a) * (double(k + 1) / pieces);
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

}  // namespace curvy::geo
