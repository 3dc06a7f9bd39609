#include "curvy/toolpath/connect_streamlines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "curvy/geometry/segment_grid.hpp"

namespace curvy {

bool segments_cross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const double eps = 1e-12;
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

namespace {

struct Seg {
  Vec2d a, b;
};

// Buckets of segments that grow as connectors are accepted.
class SegIndex {
 public:
  SegIndex(double x0, double y0, double x1, double y1, double cell) : x0_(x0), y0_(y0), cs_(cell) {
    nx_ = std::max(1, int((x1 - x0) / cell) + 1);
    ny_ = std::max(1, int((y1 - y0) / cell) + 1);
    b_.resize(size_t(nx_) * size_t(ny_));
  }
  void add(const Vec2d& a, const Vec2d& b) {
    const uint32_t id = uint32_t(segs_.size());
    segs_.push_back({a, b});
    for_cells(a, b, [&](size_t c) { b_[c].push_back(id); });
  }
  // Calls f(id) for the segments in the buckets within r of p.
  template <class F>
  void visit_near(const Vec2d& p, double r, F f) const {
    for (int y = by(p.y - r); y <= by(p.y + r); ++y)
      for (int x = bx(p.x - r); x <= bx(p.x + r); ++x)
        for (uint32_t s : b_[size_t(y) * size_t(nx_) + size_t(x)]) f(s);
  }
  const Seg& seg(uint32_t id) const { return segs_[id]; }
  bool crosses(const Vec2d& a, const Vec2d& b) const {
    bool hit = false;
    for_cells(a, b, [&](size_t c) {
      if (hit) return;
      for (uint32_t s : b_[c])
        if (segments_cross(a, b, segs_[s].a, segs_[s].b)) { hit = true; return; }
    });
    return hit;
  }

 private:
  template <class F>
  void for_cells(const Vec2d& a, const Vec2d& b, F f) const {
    const int x0 = bx(std::min(a.x, b.x)), x1 = bx(std::max(a.x, b.x));
    const int y0 = by(std::min(a.y, b.y)), y1 = by(std::max(a.y, b.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) f(size_t(y) * size_t(nx_) + size_t(x));
  }
  int bx(double x) const { return std::clamp(int((x - x0_) / cs_), 0, nx_ - 1); }
  int by(double y) const { return std::clamp(int((y - y0_) / cs_), 0, ny_ - 1); }
  double x0_, y0_, cs_;
  int nx_ = 1, ny_ = 1;
  std::vector<Seg> segs_;
  std::vector<std::vector<uint32_t>> b_;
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

struct Dsu {
  std::vector<size_t> p;
  explicit Dsu(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  size_t find(size_t x) { while (p[x] != x) x = p[x] = p[p[x]]; return x; }
  bool unite(size_t a, size_t b) {
    a = find(a); b = find(b);
    if (a == b) return false;
    p[a] = b;
    return true;
  }
};

std::vector<Vec2d> arc_points(const Ring& r, double s1, double s2) {
  // Forward from s1 to s2 (wrapping).
  const double L = r.cum.back();
  auto at = [&](double s) {
    s = std::fmod(s, L);
    if (s < 0) s += L;
    const size_t k = size_t(std::upper_bound(r.cum.begin(), r.cum.end(), s) - r.cum.begin()) - 1;
    const size_t k1 = (k + 1) % r.pts.size();
    const double seg = r.cum[k + 1] - r.cum[k];
    const double t = seg > 0 ? (s - r.cum[k]) / seg : 0;
    return std::pair<Vec2d, size_t>{r.pts[k] + (r.pts[k1] - r.pts[k]) * t, k};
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

ConnectResult connect_streamlines(const std::vector<std::vector<Vec2d>>& lines, const geo::ExPolygons& domain,
                                  const ConnectOptions& opt, const ConnectInput& in) {
  ConnectResult out;
  const size_t n = lines.size();
  if (n == 0) return out;
  // Extent.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& l : lines)
    for (const auto& p : l) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
  const double cell = std::max(1.0, opt.straight_max_mm);
  x0 -= cell; y0 -= cell; x1 += cell; y1 += cell;
  // The lines' segments (0.2 mm steps) for the crossing tests of straight candidates, on a
  // grid finer than the candidates' reach: a test then looks at the few segments along
  // the candidate, not at every segment in the 3 mm buckets around it.
  constexpr double kCrossCellMm = 0.5;
  std::vector<Seg> line_seg_list;
  for (const auto& l : lines)
    for (size_t k = 1; k < l.size(); ++k) line_seg_list.push_back({l[k - 1], l[k]});
  std::vector<uint32_t> line_ids(line_seg_list.size());
  std::iota(line_ids.begin(), line_ids.end(), 0u);
  const geo::SegmentGrid line_grid(line_seg_list, std::move(line_ids), kCrossCellMm);
  std::vector<Seg> ring_seg_list;
  auto crosses_a_line = [&](const Vec2d& p, const Vec2d& q) {
    bool hit = false;
    line_grid.visit(p, q, 1e-6, [&](uint32_t id) { return hit = segments_cross(p, q, line_seg_list[id].a, line_seg_list[id].b); });
    return hit;
  };
  // Domain rings, for the boundary projection and the inside test.
  std::vector<Ring> rings;
  std::vector<std::pair<size_t, size_t>> seg_ring;  // ring segment id -> (ring, edge)
  for (const auto& e : domain) {
    auto add = [&](const geo::Path& path) {
      Ring r;
      for (const auto& p : path) r.pts.push_back(geo::to_vec(p));
      if (r.pts.size() < 2) return;
      r.cum.push_back(0);
      for (size_t k = 0; k < r.pts.size(); ++k) r.cum.push_back(r.cum.back() + norm(r.pts[(k + 1) % r.pts.size()] - r.pts[k]));
      for (size_t k = 0; k < r.pts.size(); ++k) {
        ring_seg_list.push_back({r.pts[k], r.pts[(k + 1) % r.pts.size()]});
        seg_ring.push_back({rings.size(), k});
      }
      rings.push_back(std::move(r));
    };
    add(e.contour);
    for (const auto& h : e.holes) add(h);
  }
  std::vector<uint32_t> ring_ids(ring_seg_list.size());
  std::iota(ring_ids.begin(), ring_ids.end(), 0u);
  const geo::SegmentGrid ring_grid(ring_seg_list, std::move(ring_ids), kCrossCellMm);
  auto end_pt = [&](size_t e) { return e % 2 == 0 ? lines[e / 2].front() : lines[e / 2].back(); };
  // Which ends lie on the boundary: the nearest ring segment within
  // on_boundary_mm, found through the ring segments' grid.
  std::vector<EndOnRing> on(2 * n);
  for (size_t e = 0; e < 2 * n; ++e) {
    const Vec2d p = end_pt(e);
    double best = opt.on_boundary_mm;
    ring_grid.visit(p, p, opt.on_boundary_mm, [&](uint32_t sid) {
      const auto [r, k] = seg_ring[sid];
      const Ring& R = rings[r];
      const Vec2d a = R.pts[k], b = R.pts[(k + 1) % R.pts.size()];
      const Vec2d ab = b - a;
      const double l2 = dot(ab, ab);
      const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
      const double d = norm(p - (a + ab * t));
      if (d <= best) { best = d; on[e] = {int(r), R.cum[k] + t * (R.cum[k + 1] - R.cum[k])}; }
    });
  }
  // The rim of the region the domain was shrunk from, for the clearance of the arcs.
  SegIndex rim_segs(x0, y0, x1, y1, cell);
  if (in.rim)
    for (const auto& e : *in.rim) {
      auto add = [&](const geo::Path& path) {
        for (size_t k = 0; k < path.size(); ++k) rim_segs.add(geo::to_vec(path[k]), geo::to_vec(path[(k + 1) % path.size()]));
      };
      add(e.contour);
      for (const auto& h : e.holes) add(h);
    }
  auto too_near_rim = [&](const Vec2d& p) {
    bool near = false;
    rim_segs.visit_near(p, opt.rim_clearance_mm, [&](uint32_t sid) {
      if (geo::segment_distance(p, p, rim_segs.seg(sid).a, rim_segs.seg(sid).b) < opt.rim_clearance_mm) near = true;
    });
    return near;
  };
  // Whether a connector has a point within a cell of the object above (ConnectInput::under_object).
  auto under_object = [&](const Candidate& c) {
    if (!in.grid || !in.under_object) return true;
    const geo::RasterGrid& g = *in.grid;
    for (const Vec2d& p : c.pts) {
      int ix = 0, iy = 0;
      if (!g.locate(p, ix, iy)) continue;
      for (int y = std::max(0, iy - 1); y <= std::min(g.ny - 1, iy + 1); ++y)
        for (int x = std::max(0, ix - 1); x <= std::min(g.nx - 1, ix + 1); ++x)
          if ((*in.under_object)[g.index(x, y)]) return true;
    }
    return false;
  };
  std::vector<Candidate> cands;
  // Boundary-following candidates: consecutive ends along each ring.
  std::vector<std::vector<size_t>> per_ring(rings.size());
  for (size_t e = 0; e < 2 * n; ++e)
    if (on[e].ring >= 0) per_ring[size_t(on[e].ring)].push_back(e);
  for (size_t r = 0; r < rings.size(); ++r) {
    auto& v = per_ring[r];
    if (v.size() < 2) continue;
    std::sort(v.begin(), v.end(), [&](size_t a, size_t b) { return on[a].s < on[b].s; });
    const double L = rings[r].cum.back();
    const size_t m = v.size();
    for (size_t k = 0; k < (m == 2 ? 1 : m); ++k) {
      const size_t a = v[k], b = v[(k + 1) % m];
      if (a / 2 == b / 2) continue;
      double fwd = on[b].s - on[a].s;
      if (fwd < 0) fwd += L;
      const bool forward = m > 2 || fwd <= L - fwd;
      const double len = forward ? fwd : L - fwd;
      if (len > opt.boundary_max_mm) continue;
      Candidate c{len, a, b, forward ? arc_points(rings[r], on[a].s, on[b].s) : arc_points(rings[r], on[b].s, on[a].s), true};
      if (!forward) std::reverse(c.pts.begin(), c.pts.end());
      if (in.rim && std::any_of(c.pts.begin() + 1, c.pts.end() - 1, too_near_rim)) continue;
      // The arc runs from exactly one line end to the other (the projection
      // onto the ring is within on_boundary_mm of them).
      c.pts.front() = end_pt(a);
      c.pts.back() = end_pt(b);
      cands.push_back(std::move(c));
    }
  }
  // Straight candidates: close ends, at least one of them interior.
  {
    const double r = opt.straight_max_mm;
    

    const int nx = std::max(1, int((x1 - x0) / r) + 1), ny = std::max(1, int((y1 - y0) / r) + 1);
    std::vector<std::vector<size_t>> buckets(size_t(nx) * size_t(ny));
    auto bk = [&](const Vec2d& p) {
      return std::pair<int, int>{std::clamp(int((p.x - x0) / r), 0, nx - 1), std::clamp(int((p.y - y0) / r), 0, ny - 1)};
    };
    for (size_t e = 0; e < 2 * n; ++e) {
      auto [bx, by] = bk(end_pt(e));
      buckets[size_t(by) * size_t(nx) + size_t(bx)].push_back(e);
    }
    // The domain test of a candidate's midpoint (a point-in-polygon over every ring, the
    // costliest test) only decides when an end lies outside the domain (thin-support
    // lines) or the connector touches a ring vertex: otherwise a segment between two
    // points of the domain that crosses none of its edges lies in it.
    std::vector<uint8_t> end_inside(2 * n);
    for (size_t e = 0; e < 2 * n; ++e) end_inside[e] = geo::contains(domain, geo::to_point(end_pt(e)));
    auto ring_test = [&](const Vec2d& p, const Vec2d& q, bool& touches) {
      bool hit = false;
      ring_grid.visit(p, q, 1e-6, [&](uint32_t id) {
        const Seg& s = ring_seg_list[id];
        if (segments_cross(p, q, s.a, s.b)) return hit = true;
        if (geo::segment_distance(s.a, s.a, p, q) < 1e-6 || geo::segment_distance(s.b, s.b, p, q) < 1e-6) touches = true;
        return false;
      });
      return hit;
    };
    for (size_t e = 0; e < 2 * n; ++e) {
      const Vec2d p = end_pt(e);
      auto [bx, by] = bk(p);
      for (int y = std::max(0, by - 1); y <= std::min(ny - 1, by + 1); ++y)
        for (int x = std::max(0, bx - 1); x <= std::min(nx - 1, bx + 1); ++x)
          for (size_t f : buckets[size_t(y) * size_t(nx) + size_t(x)]) {
            if (f <= e || f / 2 == e / 2) continue;
            if (on[e].ring >= 0 && on[f].ring >= 0) continue;  // both on the boundary: follow it
            const Vec2d q = end_pt(f);
            const double len = norm(q - p);
            if (len > r || len < 1e-6) continue;
            if (crosses_a_line(p, q)) continue;
            bool touches = false;
            if (ring_test(p, q, touches)) continue;
            const Vec2d mid = (p + q) * 0.5;
            if ((touches || !end_inside[e] || !end_inside[f]) && !geo::contains(domain, geo::to_point(mid))) continue;
            cands.push_back({len, e, f, {p, q}, false});
          }
    }
  }
  // A connector must not run over a third line's end (it would print over it
  // and join three lines in one point): drop those passing within kEndClearMm.
  {
    constexpr double kEndClearMm = 0.05;
    const double ec = 1.0;
    const int nx = std::max(1, int((x1 - x0) / ec) + 1), ny = std::max(1, int((y1 - y0) / ec) + 1);
    std::vector<std::vector<size_t>> eb(size_t(nx) * size_t(ny));
    auto cx = [&](double x) { return std::clamp(int((x - x0) / ec), 0, nx - 1); };
    auto cy = [&](double y) { return std::clamp(int((y - y0) / ec), 0, ny - 1); };
    for (size_t e = 0; e < 2 * n; ++e) eb[size_t(cy(end_pt(e).y)) * size_t(nx) + size_t(cx(end_pt(e).x))].push_back(e);
    auto clear = [&](const Candidate& c) {
      for (size_t k = 1; k < c.pts.size(); ++k) {
        const Vec2d a = c.pts[k - 1], b = c.pts[k];
        for (int y = cy(std::min(a.y, b.y) - kEndClearMm); y <= cy(std::max(a.y, b.y) + kEndClearMm); ++y)
          for (int x = cx(std::min(a.x, b.x) - kEndClearMm); x <= cx(std::max(a.x, b.x) + kEndClearMm); ++x)
            for (size_t e : eb[size_t(y) * size_t(nx) + size_t(x)]) {
              if (e == c.e1 || e == c.e2) continue;
              const Vec2d p = end_pt(e), ab = b - a;
              const double l2 = dot(ab, ab);
              const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
              if (norm(p - (a + ab * t)) < kEndClearMm) return false;
            }
      }
      return true;
    };
    cands.erase(std::remove_if(cands.begin(), cands.end(), [&](const Candidate& c) { return !clear(c); }), cands.end());
  }
  // Connectors along the carried perimeters (ConnectInput::keep_clear).
  if (in.keep_clear && !in.keep_clear->empty()) {
    const auto& ks = in.keep_clear->segments;
    const geo::SegmentGrid& grid = in.keep_clear->grid;
    const double r = opt.keep_clear_radius_mm;
    auto runs_along = [&](const Candidate& c) {
      for (size_t k = 1; k < c.pts.size(); ++k) {
        const Vec2d a = c.pts[k - 1], b = c.pts[k];
        const double len = norm(b - a);
        if (len < 1e-9) continue;
        bool hit = false;
        grid.visit(a, b, r, [&](uint32_t id) {
          const auto& s = ks[id];
          if (geo::acute_angle_deg(b - a, s.b - s.a) >= opt.keep_clear_min_angle_deg) return false;
          const auto iv = geo::capsule_interval(a, b, s.a, s.b, r);
          return hit = iv && (iv->t1 - iv->t0) * len > opt.keep_clear_contact_mm;
        });
        if (hit) return true;
      }
      return false;
    };
    const size_t before = cands.size();
    cands.erase(std::remove_if(cands.begin(), cands.end(), runs_along), cands.end());
    out.kept_clear = before - cands.size();
  }
  if (opt.carry_only_max_ratio > 0 && in.grid && in.under_object) {
    std::vector<double> len(n);
    for (size_t i = 0; i < n; ++i) len[i] = polyline_length(lines[i]);
    cands.erase(std::remove_if(cands.begin(), cands.end(),
                               [&](const Candidate& c) {
                                 return c.length > opt.carry_only_max_ratio * std::min(len[c.e1 / 2], len[c.e2 / 2]) &&
                                        !under_object(c);
                               }),
                cands.end());
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.length < b.length; });
  // One selection run: returns the candidate taken at each end (-1: none).
  auto select = [&](JoinMethod method) {
    std::vector<long> partner(2 * n, -1);
    std::vector<uint8_t> used(2 * n, 0);
    Dsu dsu(n);
    SegIndex taken(x0, y0, x1, y1, cell);
    auto ok = [&](const Candidate& c) {
      if (used[c.e1] || used[c.e2]) return false;
      if (dsu.find(c.e1 / 2) == dsu.find(c.e2 / 2)) return false;
      for (size_t k = 1; k < c.pts.size(); ++k)
        if (taken.crosses(c.pts[k - 1], c.pts[k])) return false;
      return true;
    };
    auto take = [&](size_t ci) {
      const Candidate& c = cands[ci];
      used[c.e1] = used[c.e2] = 1;
      dsu.unite(c.e1 / 2, c.e2 / 2);
      partner[c.e1] = long(ci);
      partner[c.e2] = long(ci);
      for (size_t k = 1; k < c.pts.size(); ++k) taken.add(c.pts[k - 1], c.pts[k]);
    };
    if (method == JoinMethod::Global) {
      // Ends with the fewest options first (the classic greedy-matching order:
      // an end with one candidate loses nothing by taking it), then shortest.
      std::vector<int> deg(2 * n, 0);
      for (const auto& c : cands) { deg[c.e1]++; deg[c.e2]++; }
      std::vector<size_t> order(cands.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return std::min(deg[cands[a].e1], deg[cands[a].e2]) < std::min(deg[cands[b].e1], deg[cands[b].e2]);
      });
      for (size_t ci : order)
        if (ok(cands[ci])) take(ci);
      // Then anything still possible, shortest first.
      for (size_t ci = 0; ci < cands.size(); ++ci)
        if (ok(cands[ci])) take(ci);
    } else {
      // The paper's walk: from the shortest unvisited line, join the closest valid end, go on from the far end.
      std::vector<std::vector<size_t>> by_end(2 * n);
      for (size_t ci = 0; ci < cands.size(); ++ci) {  // sorted: closest first
        by_end[cands[ci].e1].push_back(ci);
        by_end[cands[ci].e2].push_back(ci);
      }
      std::vector<size_t> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::vector<double> len(n);
      for (size_t i = 0; i < n; ++i) len[i] = polyline_length(lines[i]);
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return len[a] < len[b]; });
      std::vector<uint8_t> visited(n, 0);
      auto extend = [&](size_t end) {
        while (true) {
          long best = -1;
          for (size_t ci : by_end[end]) {
            const Candidate& c = cands[ci];
            const size_t other = c.e1 == end ? c.e2 : c.e1;
            if (visited[other / 2] || !ok(c)) continue;
            best = long(ci);
            break;
          }
          if (best < 0) return;
          take(size_t(best));
          const Candidate& c = cands[size_t(best)];
          const size_t other = c.e1 == end ? c.e2 : c.e1;
          visited[other / 2] = 1;
          end = other ^ 1;  // continue from the opposite end of the joined line
        }
      };
      for (size_t i : order) {
        if (visited[i]) continue;
        visited[i] = 1;
        extend(2 * i + 1);
        extend(2 * i);
      }
    }
    return partner;
  };
  auto joins = [](const std::vector<long>& p) { return std::count_if(p.begin(), p.end(), [](long v) { return v >= 0; }); };
  std::vector<long> partner = select(opt.method);
  if (opt.method == JoinMethod::Global) {
    // Never worse than the paper's walk: keep whichever joins more (fewer paths).
    std::vector<long> walk = select(JoinMethod::Paper);
    if (joins(walk) > joins(partner)) partner = std::move(walk);
  }
  // Assemble the chains.
  std::vector<uint8_t> done(n, 0);
  for (size_t start = 0; start < n; ++start) {
    if (done[start]) continue;
    // Walk to one end of the chain.
    size_t line = start, from_end = 2 * start;  // we enter `line` at from_end
    {
      size_t guard = 0;
      while (partner[from_end] >= 0 && guard++ <= n) {
        const Candidate& c = cands[size_t(partner[from_end])];
        const size_t other = c.e1 == from_end ? c.e2 : c.e1;
        line = other / 2;
        from_end = other ^ 1;
      }
    }
    std::vector<Vec2d> path;
    size_t enter = from_end;
    while (true) {
      done[line] = 1;
      const auto& l = lines[line];
      if (enter % 2 == 0) path.insert(path.end(), l.begin(), l.end());
      else path.insert(path.end(), l.rbegin(), l.rend());
      const size_t exit = enter ^ 1;
      if (partner[exit] < 0) break;
      const Candidate& c = cands[size_t(partner[exit])];
      std::vector<Vec2d> con = c.pts;
      if (c.e1 != exit) std::reverse(con.begin(), con.end());
      out.connectors.push_back(con);
      (c.boundary ? out.along_boundary : out.straight)++;
      path.insert(path.end(), con.begin() + 1, con.end() - 1);
      const size_t next = c.e1 == exit ? c.e2 : c.e1;
      line = next / 2;
      enter = next;
      if (done[line]) break;
    }
    out.paths.push_back(std::move(path));
  }
  return out;
}

}  // namespace curvy
