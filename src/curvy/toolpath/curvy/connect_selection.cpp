// The selection of connect_streamlines (connect_parts.hpp): which candidates join.
#include <algorithm>
#include <numeric>

#include "curvy/toolpath/curvy/connect_parts.hpp"

namespace curvy::connect_detail {

namespace {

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

// One selection run: each end joins at most once, no cycle closes, and no connector
// crosses one already taken.
class Selection {
 public:
  Selection(const Candidates& c, size_t n)
      : c_(c), partner(2 * n, -1), used_(2 * n, 0), dsu_(n), comp_len_(c.line_len),
        taken_(c.x0, c.y0, c.x1, c.y1, c.cell) {}

  bool ok(const Candidate& c) {
    if (used_[c.e1] || used_[c.e2]) return false;
    if (dsu_.find(c.e1 / 2) == dsu_.find(c.e2 / 2)) return false;
    for (size_t k = 1; k < c.pts.size(); ++k)
      if (taken_.crosses(c.pts[k - 1], c.pts[k])) return false;
    return true;
  }

  void take(size_t ci) {
    const Candidate& c = c_.cands[ci];
    used_[c.e1] = used_[c.e2] = 1;
    const double joined = comp_len_[dsu_.find(c.e1 / 2)] + comp_len_[dsu_.find(c.e2 / 2)] + c.length;
    dsu_.unite(c.e1 / 2, c.e2 / 2);
    comp_len_[dsu_.find(c.e1 / 2)] = joined;
    partner[c.e1] = long(ci);
    partner[c.e2] = long(ci);
    for (size_t k = 1; k < c.pts.size(); ++k) taken_.add(c.pts[k - 1], c.pts[k], ci);
  }

  // The length of the path the line of end e is part of so far.
  double path_length(size_t e) { return comp_len_[dsu_.find(e / 2)]; }

  // Ends with the fewest options first (the classic greedy-matching order: an end with one
  // candidate loses nothing by taking it), then shortest; then anything still possible.
  void global() {
    const size_t m = c_.n_main;
    std::vector<int> deg(used_.size(), 0);
    for (size_t ci = 0; ci < m; ++ci) { deg[c_.cands[ci].e1]++; deg[c_.cands[ci].e2]++; }
    std::vector<size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    auto fewest = [&](size_t ci) { return std::min(deg[c_.cands[ci].e1], deg[c_.cands[ci].e2]); };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return fewest(a) < fewest(b); });
    for (size_t ci : order)
      if (ok(c_.cands[ci])) take(ci);
    for (size_t ci = 0; ci < m; ++ci)
      if (ok(c_.cands[ci])) take(ci);
  }

  // The paper's walk: from the shortest unvisited line, join the closest valid end, go on
  // from the far end of the line joined.
  void walk() {
    const size_t n = c_.line_len.size();
    std::vector<std::vector<size_t>> by_end(2 * n);
    for (size_t ci = 0; ci < c_.n_main; ++ci) {  // sorted: closest first
      by_end[c_.cands[ci].e1].push_back(ci);
      by_end[c_.cands[ci].e2].push_back(ci);
    }
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return c_.line_len[a] < c_.line_len[b]; });
    std::vector<uint8_t> visited(n, 0);
    auto extend = [&](size_t end) {
      while (true) {
        long best = -1;
        for (size_t ci : by_end[end]) {
          const Candidate& c = c_.cands[ci];
          const size_t other = c.e1 == end ? c.e2 : c.e1;
          if (visited[other / 2] || !ok(c)) continue;
          best = long(ci);
          break;
        }
        if (best < 0) return;
        take(size_t(best));
        const Candidate& c = c_.cands[size_t(best)];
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

  // Swaps that join one more pair of ends (one path fewer), after the greedy selection: the
  // alternating paths of matching theory, under the rule that no cycle closes. From a free
  // end u, along a candidate c1 to an end w:
  // - w joined, by a connector m to x: m gives way to c1, and x takes a candidate c2 to a
  //   free end y (where a fork or a hairpin leaves an odd number of ends between two free
  //   ones along the rim, this shifts the zigzag's parity by one);
  // - w free but on u's own path (c1 would close it into a loop): a connector m of that
  //   path gives way, and one of its ends takes a candidate c2 to a free end y of another
  //   path (two paths whose ends lie side by side become one).
  // Each swap keeps every rule of ok(): one connector per end, no cycle, no crossing.
  void augment() {
    const size_t n_ends = used_.size();
    std::vector<std::vector<size_t>> by_end(n_ends);
    for (size_t ci = 0; ci < c_.n_main; ++ci) {
      by_end[c_.cands[ci].e1].push_back(ci);
      by_end[c_.cands[ci].e2].push_back(ci);
    }
    auto other = [&](size_t ci, size_t e) { return c_.cands[ci].e1 == e ? c_.cands[ci].e2 : c_.cands[ci].e1; };
    // A candidate from x (an end m frees) to a free end y other than u and w, that makes the
    // swap valid.
    auto try_from = [&](size_t u, size_t w, size_t c1, size_t m, size_t x) {
      for (size_t c2 : by_end[x]) {
        const size_t y = other(c2, x);
        if (c2 == m || c2 == c1 || partner[y] >= 0 || y == u || y == w) continue;
        if (!swap_ok(m, c1, c2)) continue;
        swap(m, c1, c2);
        return true;
      }
      return false;
    };
    for (int round = 0; round < kAugmentRounds; ++round) {
      bool swapped = false;
      for (size_t u = 0; u < n_ends; ++u) {
        if (partner[u] >= 0) continue;
        for (size_t c1 : by_end[u]) {
          const size_t w = other(c1, u);
          bool done = false;
          if (partner[w] >= 0) {
            const size_t m = size_t(partner[w]);
            done = try_from(u, w, c1, m, other(m, w));
          } else if (dsu_.find(u / 2) == dsu_.find(w / 2)) {
            // The connectors of u's path, walked from u.
            for (size_t e = u ^ 1; partner[e] >= 0 && !done;) {
              const size_t m = size_t(partner[e]);
              const size_t f = other(m, e);
              done = try_from(u, w, c1, m, e) || try_from(u, w, c1, m, f);
              e = f ^ 1;
            }
          }
          if (done) { swapped = true; break; }
        }
      }
      if (!swapped) break;
    }
  }

  // The held-back connectors, shortest first, for paths still shorter than a stub.
  void stubs(const ConnectOptions& opt) {
    for (size_t ci = c_.n_main; ci < c_.cands.size(); ++ci) {
      const Candidate& c = c_.cands[ci];
      if (c.length > opt.stub_connector_max_mm) break;
      if (std::min(path_length(c.e1), path_length(c.e2)) < opt.stub_mm && ok(c)) take(ci);
    }
  }

  const Candidates& c_;
  std::vector<long> partner;

 private:
  static constexpr int kAugmentRounds = 3;

  // The taken connectors, as candidate indices (partner holds each twice).
  std::vector<size_t> taken_list() const {
    std::vector<size_t> t;
    for (size_t e = 0; e < partner.size(); ++e)
      if (partner[e] >= 0 && c_.cands[size_t(partner[e])].e1 == e) t.push_back(size_t(partner[e]));
    return t;
  }

  static bool boxes_apart(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
    auto lo_hi = [](const std::vector<Vec2d>& v) {
      Vec2d lo = v.front(), hi = v.front();
      for (const Vec2d& p : v) { lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}; hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)}; }
      return std::pair<Vec2d, Vec2d>{lo, hi};
    };
    const auto [alo, ahi] = lo_hi(a);
    const auto [blo, bhi] = lo_hi(b);
    return ahi.x < blo.x || bhi.x < alo.x || ahi.y < blo.y || bhi.y < alo.y;
  }

  static bool polylines_cross(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
    if (boxes_apart(a, b)) return false;
    for (size_t i = 1; i < a.size(); ++i)
      for (size_t j = 1; j < b.size(); ++j)
        if (segments_cross(a[i - 1], a[i], b[j - 1], b[j])) return true;
    return false;
  }

  // Whether taking c1 and c2 in place of m closes no cycle and crosses nothing.
  bool swap_ok(size_t m, size_t c1, size_t c2) const {
    const Candidate& k1 = c_.cands[c1];
    const Candidate& k2 = c_.cands[c2];
    const std::vector<size_t> taken = taken_list();
    Dsu d(c_.line_len.size());
    for (size_t t : taken)
      if (t != m) d.unite(c_.cands[t].e1 / 2, c_.cands[t].e2 / 2);
    if (!d.unite(k1.e1 / 2, k1.e2 / 2) || !d.unite(k2.e1 / 2, k2.e2 / 2)) return false;
    if (polylines_cross(k1.pts, k2.pts)) return false;
    for (const Candidate* k : {&k1, &k2})
      for (size_t q = 1; q < k->pts.size(); ++q)
        if (taken_.crosses(k->pts[q - 1], k->pts[q], m)) return false;
    return true;
  }

  // m gives way to c1 and c2: the selection's state is made again from the connectors
  // then taken, as take() made it.
  void swap(size_t m, size_t c1, size_t c2) {
    std::vector<size_t> now = taken_list();
    std::erase(now, m);
    now.push_back(c1);
    now.push_back(c2);
    std::fill(partner.begin(), partner.end(), -1);
    std::fill(used_.begin(), used_.end(), uint8_t(0));
    dsu_ = Dsu(c_.line_len.size());
    comp_len_ = c_.line_len;
    taken_ = SegIndex(c_.x0, c_.y0, c_.x1, c_.y1, c_.cell);
    for (size_t t : now) take(t);
  }

  std::vector<uint8_t> used_;
  Dsu dsu_;
  std::vector<double> comp_len_;  // per DSU root: the length of its path so far
  SegIndex taken_;
};

std::vector<long> select_once(const Candidates& c, size_t n, JoinMethod method, const ConnectOptions& opt) {
  Selection s(c, n);
  if (method == JoinMethod::Global)
    s.global();
  else
    s.walk();
  s.augment();
  s.stubs(opt);
  return std::move(s.partner);
}

}  // namespace

std::vector<long> select_joins(const Candidates& c, size_t n_lines, JoinMethod method, const ConnectOptions& opt) {
  auto joins = [](const std::vector<long>& p) { return std::count_if(p.begin(), p.end(), [](long v) { return v >= 0; }); };
  std::vector<long> partner = select_once(c, n_lines, method, opt);
  if (method == JoinMethod::Global) {
    // Never worse than the paper's walk: keep whichever joins more (fewer paths).
    std::vector<long> walk = select_once(c, n_lines, JoinMethod::Paper, opt);
    if (joins(walk) > joins(partner)) partner = std::move(walk);
  }
  return partner;
}

}  // namespace curvy::connect_detail
