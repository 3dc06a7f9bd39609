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
    for (size_t k = 1; k < c.pts.size(); ++k) taken_.add(c.pts[k - 1], c.pts[k]);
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
