#pragma once
// The phases of connect_streamlines (connect_streamlines.hpp), on one layer's lines:
//   candidates (connect_candidates.cpp): the ends on the domain's boundary, the
//     boundary-following and straight candidates, and the filters (over other ends,
//     along a kept-clear perimeter, held back as costly);
//   selection (connect_selection.cpp): which candidates join (Global or the paper's
//     walk; then the held-back ones for stubs);
//   assembly (connect_streamlines.cpp): the joined lines as paths (chains.hpp).
// Internal to toolpath/.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "curvy/geometry/bucket_grid.hpp"
#include "curvy/geometry/segment_grid.hpp"
#include "curvy/toolpath/connect_streamlines.hpp"

namespace curvy::connect_detail {

struct Seg {
  Vec2d a, b;
};

// Segments that grow as connectors are accepted (a geo::BucketGrid of their boxes).
class SegIndex {
 public:
  SegIndex(double x0, double y0, double x1, double y1, double cell) : grid_({x0, y0}, {x1, y1}, cell) {}
  static constexpr size_t kNoOwner = ~size_t(0);
  /// `owner`: what the segment is part of (a candidate's index), for crosses' skip_owner.
  void add(const Vec2d& a, const Vec2d& b, size_t owner = kNoOwner);
  // Calls f(id) for the segments in the buckets within r of p.
  template <class F>
  void visit_near(const Vec2d& p, double r, F f) const {
    grid_.visit({p.x - r, p.y - r}, {p.x + r, p.y + r}, f);
  }
  const Seg& seg(uint32_t id) const { return segs_[id]; }
  /// Whether a-b crosses a listed segment, those of `skip_owner` left out.
  bool crosses(const Vec2d& a, const Vec2d& b, size_t skip_owner = kNoOwner) const;

 private:
  geo::BucketGrid<> grid_;
  std::vector<Seg> segs_;
  std::vector<size_t> owner_;
};

struct Ring {
  std::vector<Vec2d> pts;
  std::vector<double> cum;  // cum[k] = arc length at pts[k]; cum.back() = perimeter
};

struct EndOnRing {
  int ring = -1;
  double s = 0;
};

struct Candidate {
  double length;
  size_t e1, e2;               // end indices: 2·line (front) or 2·line + 1 (back)
  std::vector<Vec2d> pts;      // from end e1 to end e2
  bool boundary;
};

/// One layer's lines and domain, indexed for the candidate tests, and the candidates.
class Candidates {
 public:
  Candidates(const std::vector<std::vector<Vec2d>>& lines, const geo::ExPolygons& domain, const ConnectOptions& opt,
             const ConnectInput& in);

  /// All candidates: cands[0, n_main) sorted by length, then those held back (sorted).
  std::vector<Candidate> cands;
  size_t n_main = 0;
  size_t kept_clear = 0;          ///< candidates refused along a keep_clear path
  std::vector<double> line_len;   ///< per line, mm
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0, cell = 1;  ///< extent (with a margin) and bucket size

 private:
  Vec2d end_pt(size_t e) const { return e % 2 == 0 ? lines_[e / 2].front() : lines_[e / 2].back(); }
  void index_rings();
  void find_ends_on_rings();
  void add_boundary_candidates();
  void add_straight_candidates();
  void add_v_candidates();
  void drop_over_other_ends();
  void drop_along_keep_clear();
  bool runs_along_keep_clear(const Candidate& c, double contact_mm) const;
  bool crosses_a_line(const Vec2d& p, const Vec2d& q) const;
  bool crosses_a_ring(const Vec2d& p, const Vec2d& q, bool& touches) const;
  Vec2d back_along(size_t e, double mm) const;
  Vec2d off_rim(const Vec2d& p, const Vec2d& q) const;
  void hold_back_costly();
  bool too_near_rim(const Vec2d& p) const;
  bool near_object(const Candidate& c) const;

  const std::vector<std::vector<Vec2d>>& lines_;
  const geo::ExPolygons& domain_;
  const ConnectOptions& opt_;
  const ConnectInput& in_;
  size_t n_ = 0;
  std::vector<Seg> line_segs_, ring_segs_;
  std::vector<Ring> rings_;
  std::vector<std::pair<size_t, size_t>> seg_ring_;  // ring segment id -> (ring, edge)
  std::optional<geo::SegmentGrid> line_grid_, ring_grid_;
  std::optional<SegIndex> rim_;
  std::vector<EndOnRing> on_;
};

/// The candidate taken at each end (-1: none), by `method` (see connect_streamlines.hpp).
std::vector<long> select_joins(const Candidates& c, size_t n_lines, JoinMethod method, const ConnectOptions& opt);

}  // namespace curvy::connect_detail
