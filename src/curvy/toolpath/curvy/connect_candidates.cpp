// The candidates of connect_streamlines (connect_parts.hpp): every connector that meets
// the paper's criteria (Sec. 3.4.3: the ends are close, it crosses no streamline, it stays
// inside S^i), boundary-following between ends on the boundary, straight otherwise.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>

#include "curvy/geometry/arc_length.hpp"
#include "curvy/toolpath/curvy/connect_parts.hpp"

namespace curvy::connect_detail {

void SegIndex::add(const Vec2d& a, const Vec2d& b, size_t owner) {
  const uint32_t id = uint32_t(segs_.size());
  segs_.push_back({a, b});
  owner_.push_back(owner);
  grid_.add(id, {std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)});
}

bool SegIndex::crosses(const Vec2d& a, const Vec2d& b, size_t skip_owner) const {
  bool hit = false;
  grid_.visit({std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}, [&](uint32_t s) {
    return hit = owner_[s] != skip_owner && segments_cross(a, b, segs_[s].a, segs_[s].b);
  });
  return hit;
}

namespace {

// The segments of the lines and of the rings are indexed on a grid finer than the
// candidates' reach: a crossing test then looks at the few segments along the candidate,
// not at every segment in the 3 mm buckets around it.
constexpr double kCrossCellMm = 0.5;
// A connector must not run over a third line's end (it would print over it and join three
// lines in one point): those passing within this of one are dropped.
constexpr double kEndClearMm = 0.05;

std::vector<uint32_t> all_ids(size_t n) {
  std::vector<uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  return ids;
}

std::vector<Vec2d> arc_points(const Ring& r, double s1, double s2) {
  // Forward from s1 to s2 (wrapping).
  const double L = r.cum.back();
  auto at = [&](double s) {
    s = std::fmod(s, L);
    if (s < 0) s += L;
    const geo::ArcPoint p = geo::point_at_arc(r.pts, r.cum, s);
    return std::pair<Vec2d, size_t>{p.point, p.edge};
  };
  double e = s2;
  if (e < s1) e += L;
  std::vector<Vec2d> out;
  auto [p1, k1] = at(s1);
  out.push_back(p1);
  // Ring vertices strictly after s1 and before e.
  size_t k = k1 + 1;
  double sk = r.cum[k1 + 1];
  if (sk <= s1) sk += L;
  for (size_t guard = 0; guard <= r.pts.size() && sk < e; ++guard) {
    out.push_back(r.pts[k % r.pts.size()]);
    const size_t kn = k % r.pts.size();
    sk += r.cum[kn + 1] - r.cum[kn];
    ++k;
  }
  out.push_back(at(e).first);
  return out;
}

}  // namespace

Candidates::Candidates(const std::vector<std::vector<Vec2d>>& lines, const geo::ExPolygons& domain,
                       const ConnectOptions& opt, const ConnectInput& in)
    : lines_(lines), domain_(domain), opt_(opt), in_(in), n_(lines.size()) {
  x0 = y0 = 1e300;
  x1 = y1 = -1e300;
  for (const auto& l : lines)
    for (const auto& p : l) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
  cell = std::max(1.0, opt.straight_max_mm);
  x0 -= cell; y0 -= cell; x1 += cell; y1 += cell;
  for (const auto& l : lines)
    for (size_t k = 1; k < l.size(); ++k) line_segs_.push_back({l[k - 1], l[k]});
  line_grid_.emplace(line_segs_, all_ids(line_segs_.size()), kCrossCellMm);
  line_len.resize(n_);
  for (size_t i = 0; i < n_; ++i) line_len[i] = polyline_length(lines[i]);
  index_rings();
  find_ends_on_rings();
  rim_.emplace(x0, y0, x1, y1, cell);
  if (in.rim)
    for (const auto& e : *in.rim) {
      auto add = [&](const geo::Path& path) {
        for (size_t k = 0; k < path.size(); ++k) rim_->add(geo::to_vec(path[k]), geo::to_vec(path[(k + 1) % path.size()]));
      };
      add(e.contour);
      for (const auto& h : e.holes) add(h);
    }
  add_boundary_candidates();
  add_straight_candidates();
  add_v_candidates();
  drop_over_other_ends();
  drop_along_keep_clear();
  hold_back_costly();
}

// The domain's rings, for the boundary projection and the inside test.
void Candidates::index_rings() {
  for (const auto& e : domain_) {
    auto add = [&](const geo::Path& path) {
      Ring r;
      for (const auto& p : path) r.pts.push_back(geo::to_vec(p));
      if (r.pts.size() < 2) return;
      r.cum = geo::cumulative_lengths(r.pts, true);
      for (size_t k = 0; k < r.pts.size(); ++k) {
        ring_segs_.push_back({r.pts[k], r.pts[(k + 1) % r.pts.size()]});
        seg_ring_.push_back({rings_.size(), k});
      }
      rings_.push_back(std::move(r));
    };
    add(e.contour);
    for (const auto& h : e.holes) add(h);
  }
  ring_grid_.emplace(ring_segs_, all_ids(ring_segs_.size()), kCrossCellMm);
}

// Which ends lie on the boundary: the nearest ring segment within on_boundary_mm.
void Candidates::find_ends_on_rings() {
  on_.assign(2 * n_, {});
  for (size_t e = 0; e < 2 * n_; ++e) {
    const Vec2d p = end_pt(e);
    double best = opt_.on_boundary_mm;
    ring_grid_->visit(p, p, opt_.on_boundary_mm, [&](uint32_t sid) {
      const auto [r, k] = seg_ring_[sid];
      const Ring& R = rings_[r];
      const Vec2d a = R.pts[k], b = R.pts[(k + 1) % R.pts.size()];
      const Vec2d ab = b - a;
      const double l2 = dot(ab, ab);
      const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
      const double d = norm(p - (a + ab * t));
      if (d <= best) { best = d; on_[e] = {int(r), R.cum[k] + t * (R.cum[k + 1] - R.cum[k])}; }
    });
  }
}

bool Candidates::too_near_rim(const Vec2d& p) const {
  bool near = false;
  rim_->visit_near(p, opt_.rim_clearance_mm, [&](uint32_t sid) {
    if (geo::segment_distance(p, p, rim_->seg(sid).a, rim_->seg(sid).b) < opt_.rim_clearance_mm) near = true;
  });
  return near;
}

// Boundary-following candidates: consecutive ends along each ring, the shorter arc (the
// only arc when a ring holds more than two ends), never closer to the rim than allowed.
void Candidates::add_boundary_candidates() {
  std::vector<std::vector<size_t>> per_ring(rings_.size());
  for (size_t e = 0; e < 2 * n_; ++e)
    if (on_[e].ring >= 0) per_ring[size_t(on_[e].ring)].push_back(e);
  for (size_t r = 0; r < rings_.size(); ++r) {
    auto& v = per_ring[r];
    if (v.size() < 2) continue;
    std::sort(v.begin(), v.end(), [&](size_t a, size_t b) { return on_[a].s < on_[b].s; });
    const double L = rings_[r].cum.back();
    const size_t m = v.size();
    for (size_t k = 0; k < (m == 2 ? 1 : m); ++k) {
      const size_t a = v[k], b = v[(k + 1) % m];
      if (a / 2 == b / 2) continue;
      double fwd = on_[b].s - on_[a].s;
      if (fwd < 0) fwd += L;
      const bool forward = m > 2 || fwd <= L - fwd;
      const double len = forward ? fwd : L - fwd;
      if (len > opt_.boundary_max_mm) continue;
      Candidate c{len, a, b, forward ? arc_points(rings_[r], on_[a].s, on_[b].s) : arc_points(rings_[r], on_[b].s, on_[a].s), true};
      if (!forward) std::reverse(c.pts.begin(), c.pts.end());
      if (in_.rim && std::any_of(c.pts.begin() + 1, c.pts.end() - 1, [&](const Vec2d& p) { return too_near_rim(p); }))
        continue;
      // The arc runs from exactly one line end to the other (the projection onto the
      // ring is within on_boundary_mm of them).
      c.pts.front() = end_pt(a);
      c.pts.back() = end_pt(b);
      cands.push_back(std::move(c));
    }
  }
}

// Straight candidates: close ends, at least one of them interior, crossing no line and no
// ring. The domain test of the midpoint (a point-in-polygon over every ring, the costliest
// test) only decides when an end lies outside the domain (thin-support lines) or the
// connector touches a ring vertex: otherwise a segment between two points of the domain
// that crosses none of its edges lies in it.
void Candidates::add_straight_candidates() {
  const double r = opt_.straight_max_mm;
  geo::BucketGrid<> buckets({x0, y0}, {x1, y1}, r);
  for (size_t e = 0; e < 2 * n_; ++e) buckets.add(uint32_t(e), end_pt(e));
  std::vector<uint8_t> end_inside(2 * n_);
  for (size_t e = 0; e < 2 * n_; ++e) end_inside[e] = geo::contains(domain_, geo::to_point(end_pt(e)));
  for (size_t e = 0; e < 2 * n_; ++e) {
    const Vec2d p = end_pt(e);
    const int bx = buckets.cx(p.x), by = buckets.cy(p.y);
    buckets.visit_cells(bx - 1, bx + 1, by - 1, by + 1, [&](uint32_t id) {
      const size_t f = id;
      if (f <= e || f / 2 == e / 2) return;
      if (on_[e].ring >= 0 && on_[f].ring >= 0) return;  // both on the boundary: follow it
      const Vec2d q = end_pt(f);
      const double len = norm(q - p);
      if (len > r || len < 1e-6) return;
      if (crosses_a_line(p, q)) return;
      bool touches = false;
      if (crosses_a_ring(on_[e].ring >= 0 ? off_rim(p, q) : p, on_[f].ring >= 0 ? off_rim(q, p) : q, touches)) return;
      const Vec2d mid = (p + q) * 0.5;
      if ((touches || !end_inside[e] || !end_inside[f]) && !geo::contains(domain_, geo::to_point(mid))) return;
      cands.push_back({len, e, f, {p, q}, false});
    });
  }
}

bool Candidates::crosses_a_line(const Vec2d& p, const Vec2d& q) const {
  bool hit = false;
  line_grid_->visit(p, q, 1e-6, [&](uint32_t id) { return hit = segments_cross(p, q, line_segs_[id].a, line_segs_[id].b); });
  return hit;
}

bool Candidates::crosses_a_ring(const Vec2d& p, const Vec2d& q, bool& touches) const {
  bool hit = false;
  ring_grid_->visit(p, q, 1e-6, [&](uint32_t id) {
    const Seg& s = ring_segs_[id];
    if (segments_cross(p, q, s.a, s.b)) return hit = true;
    if (geo::segment_distance(s.a, s.a, p, q) < 1e-6 || geo::segment_distance(s.b, s.b, p, q) < 1e-6) touches = true;
    return false;
  });
  return hit;
}

// The point on p -> q a little more than on_boundary_mm from p (p itself if the segment is
// too short): where a connector from an end on the boundary is surely inside.
Vec2d Candidates::off_rim(const Vec2d& p, const Vec2d& q) const {
  const double len = norm(q - p), d = 1.5 * opt_.on_boundary_mm;
  return len > 2 * d ? p + (q - p) * (d / len) : p;
}

// The point `mm` along line e/2 from its end e (its other end if the line is shorter).
Vec2d Candidates::back_along(size_t e, double mm) const {
  const auto& l = lines_[e / 2];
  const bool front = e % 2 == 0;
  double left = mm;
  for (size_t k = 1; k < l.size(); ++k) {
    const Vec2d a = front ? l[k - 1] : l[l.size() - k], b = front ? l[k] : l[l.size() - k - 1];
    const double d = norm(b - a);
    if (d >= left && d > 0) return a + (b - a) * (left / d);
    left -= d;
  }
  return front ? l.back() : l.front();
}

// V connectors: where a boundary candidate runs along a kept-clear perimeter (the rim of S
// under an arch or a slope, on every layer down its column), the two ends are joined through
// a point between their lines kVBackMm back from the rim instead, so each half leaves the
// perimeter at a steep angle (45° for lines 2 mm apart). Without them, lines beside such a
// rim joined only in pairs at their far ends (the gazebo: 4.5x the zigzag's paths per layer).
// The V replaces nothing: it is one more candidate, tested as the straight ones are.
constexpr double kVBackMm = 1.0;
void Candidates::add_v_candidates() {
  if (!in_.keep_clear || in_.keep_clear->empty()) return;
  const size_t n = cands.size();
  for (size_t k = 0; k < n; ++k) {
    const Candidate& c = cands[k];
    if (!c.boundary || !runs_along_keep_clear(c, opt_.keep_clear_contact_mm)) continue;
    const Vec2d a = end_pt(c.e1), b = end_pt(c.e2);
    const Vec2d apex = (back_along(c.e1, kVBackMm) + back_along(c.e2, kVBackMm)) * 0.5;
    if (norm(apex - a) < 1e-6 || norm(apex - b) < 1e-6) continue;
    bool touches = false;
    // The ends lie on the boundary, within on_boundary_mm either side of it: the ring test
    // starts a little way in, or every V from an end just outside would cross it.
    if (crosses_a_line(a, apex) || crosses_a_line(apex, b) || crosses_a_ring(off_rim(a, apex), apex, touches) ||
        crosses_a_ring(apex, off_rim(b, apex), touches) || !geo::contains(domain_, geo::to_point(apex)))
      continue;
    Candidate v{norm(apex - a) + norm(b - apex), c.e1, c.e2, {a, apex, b}, false};
    // A V meets the perimeter it keeps clear of steeply or not at all: no contact at under
    // keep_clear_min_angle_deg, however short (the perimeter crossings stay steep).
    if (v.length > opt_.straight_max_mm * 2 || runs_along_keep_clear(v, 0.0)) continue;
    cands.push_back(std::move(v));
  }
}

void Candidates::drop_over_other_ends() {
  geo::BucketGrid<> eb({x0, y0}, {x1, y1}, 1.0);
  for (size_t e = 0; e < 2 * n_; ++e) eb.add(uint32_t(e), end_pt(e));
  auto clear = [&](const Candidate& c) {
    bool over = false;
    for (size_t k = 1; k < c.pts.size() && !over; ++k) {
      const Vec2d a = c.pts[k - 1], b = c.pts[k];
      const Vec2d lo{std::min(a.x, b.x) - kEndClearMm, std::min(a.y, b.y) - kEndClearMm};
      const Vec2d hi{std::max(a.x, b.x) + kEndClearMm, std::max(a.y, b.y) + kEndClearMm};
      eb.visit(lo, hi, [&](uint32_t id) {
        const size_t e = id;
        if (e == c.e1 || e == c.e2) return false;
        const Vec2d p = end_pt(e), ab = b - a;
        // A loop's other end, where the loop was opened (open_loops_near_ends).
        if ((e / 2 == c.e1 / 2 && norm(p - end_pt(c.e1)) < 1e-9) || (e / 2 == c.e2 / 2 && norm(p - end_pt(c.e2)) < 1e-9))
          return false;
        const double l2 = dot(ab, ab);
        const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
        return over = norm(p - (a + ab * t)) < kEndClearMm;
      });
    }
    return !over;
  };
  cands.erase(std::remove_if(cands.begin(), cands.end(), [&](const Candidate& c) { return !clear(c); }), cands.end());
}

// Whether a connector runs along a carried perimeter (ConnectInput::keep_clear).
bool Candidates::runs_along_keep_clear(const Candidate& c, double contact_mm) const {
  if (!in_.keep_clear || in_.keep_clear->empty()) return false;
  const auto& ks = in_.keep_clear->segments;
  const geo::SegmentGrid& grid = in_.keep_clear->grid;
  const double r = opt_.keep_clear_radius_mm;
  for (size_t k = 1; k < c.pts.size(); ++k) {
    const Vec2d a = c.pts[k - 1], b = c.pts[k];
    const double len = norm(b - a);
    if (len < 1e-9) continue;
    bool hit = false;
    grid.visit(a, b, r, [&](uint32_t id) {
      const auto& s = ks[id];
      if (geo::acute_angle_deg(b - a, s.b - s.a) >= opt_.keep_clear_min_angle_deg) return false;
      const auto iv = geo::capsule_interval(a, b, s.a, s.b, r);
      return hit = iv && (iv->t1 - iv->t0) * len > contact_mm;
    });
    if (hit) return true;
  }
  return false;
}

// Connectors along the carried perimeters (ConnectInput::keep_clear).
void Candidates::drop_along_keep_clear() {
  if (!in_.keep_clear || in_.keep_clear->empty()) return;
  const size_t before = cands.size();
  cands.erase(std::remove_if(cands.begin(), cands.end(), [&](const Candidate& c) { return runs_along_keep_clear(c, opt_.keep_clear_contact_mm); }),
              cands.end());
  kept_clear = before - cands.size();
}

// Whether a connector has a point within a cell of the object above (ConnectInput::under_object).
bool Candidates::near_object(const Candidate& c) const {
  if (!in_.grid || !in_.under_object) return true;
  const geo::RasterGrid& g = *in_.grid;
  for (const Vec2d& p : c.pts) {
    int ix = 0, iy = 0;
    if (!g.locate(p, ix, iy)) continue;
    for (int y = std::max(0, iy - 1); y <= std::min(g.ny - 1, iy + 1); ++y)
      for (int x = std::max(0, ix - 1); x <= std::min(g.nx - 1, ix + 1); ++x)
        if ((*in_.under_object)[g.index(x, y)]) return true;
  }
  return false;
}

// Connectors that carry nothing and are long for the lines they join are held back
// (ConnectOptions::carry_only_max_ratio): they are tried only after the selection, and
// only to join a path still shorter than stub_mm (a stub printed alone is a fin that sways
// and a travel of its own; joined, it leans on its neighbour).
void Candidates::hold_back_costly() {
  std::vector<Candidate> held;
  if (opt_.carry_only_max_ratio > 0 && in_.grid && in_.under_object) {
    auto costly = [&](const Candidate& c) {
      return c.length > opt_.carry_only_max_ratio * std::min(line_len[c.e1 / 2], line_len[c.e2 / 2]) && !near_object(c);
    };
    auto mid = std::stable_partition(cands.begin(), cands.end(), [&](const Candidate& c) { return !costly(c); });
    held.assign(std::make_move_iterator(mid), std::make_move_iterator(cands.end()));
    cands.erase(mid, cands.end());
  }
  n_main = cands.size();
  auto shorter = [](const Candidate& a, const Candidate& b) { return a.length < b.length; };
  std::sort(cands.begin(), cands.end(), shorter);
  std::sort(held.begin(), held.end(), shorter);
  cands.insert(cands.end(), std::make_move_iterator(held.begin()), std::make_move_iterator(held.end()));
}

}  // namespace curvy::connect_detail
