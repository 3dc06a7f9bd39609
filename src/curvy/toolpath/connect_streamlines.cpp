#include "curvy/toolpath/connect_streamlines.hpp"

#include <algorithm>
#include <optional>

#include "curvy/geometry/bucket_grid.hpp"
#include "curvy/toolpath/curvy/chains.hpp"
#include "curvy/toolpath/curvy/connect_parts.hpp"

namespace curvy {

bool segments_cross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const double eps = 1e-12;
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

namespace {

// A closed line (a loop of the level set, around a pair of the phase's zeros or an island)
// has its two ends at one point that no connector may reach from elsewhere: it would print
// as a path of its own. Each loop is opened instead where it passes nearest to an end of
// an open line within `reach`, so that end can join it with a straight connector; the loop
// is then printed whole from there, and the path goes on.
constexpr double kOnLoopMm = 0.05;
// The lines with their loops opened; none when no loop is opened (the lines as they are).
std::optional<std::vector<std::vector<Vec2d>>> open_loops_near_ends(const std::vector<std::vector<Vec2d>>& lines,
                                                                     double reach) {
  auto closed = [](const std::vector<Vec2d>& l) { return l.size() >= 4 && norm(l.front() - l.back()) < 1e-9; };
  if (std::none_of(lines.begin(), lines.end(), closed)) return std::nullopt;
  // The ends of the open lines, bucketed at `reach`.
  std::vector<Vec2d> ends;
  for (const auto& l : lines)
    if (!closed(l) && l.size() >= 2) { ends.push_back(l.front()); ends.push_back(l.back()); }
  if (ends.empty()) return std::nullopt;
  std::vector<std::vector<Vec2d>> out = lines;
  Vec2d lo = ends.front(), hi = ends.front();
  for (const Vec2d& e : ends) { lo = {std::min(lo.x, e.x), std::min(lo.y, e.y)}; hi = {std::max(hi.x, e.x), std::max(hi.y, e.y)}; }
  geo::BucketGrid<> bucket(lo, hi, reach);
  for (size_t k = 0; k < ends.size(); ++k) bucket.add(uint32_t(k), ends[k]);
  for (auto& l : out) {
    if (!closed(l)) continue;
    double best = reach;
    size_t seg = 0;
    Vec2d at{};
    for (size_t k = 1; k < l.size(); ++k) {
      const Vec2d a = l[k - 1], b = l[k];
      if (std::max(a.x, b.x) < lo.x - reach || std::min(a.x, b.x) > hi.x + reach || std::max(a.y, b.y) < lo.y - reach ||
          std::min(a.y, b.y) > hi.y + reach)
        continue;
      bucket.visit({std::min(a.x, b.x) - reach, std::min(a.y, b.y) - reach},
                   {std::max(a.x, b.x) + reach, std::max(a.y, b.y) + reach}, [&](uint32_t id) {
                     const Vec2d p = ends[id], ab = b - a;
                     const double l2 = dot(ab, ab);
                     const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
                     const Vec2d q = a + ab * t;
                     const double d = norm(p - q);
                     if (d < best) { best = d; seg = k; at = q; }
                   });
    }
    // An end (almost) on the loop is left as it is: opened there, every connector from it
    // would pass over the loop's two ends (Candidates::drop_over_other_ends).
    if (seg == 0 || best < kOnLoopMm) continue;
    // Rotate: start at `at` (on segment seg-1 -> seg), round the loop, back to `at`.
    std::vector<Vec2d> r{at};
    for (size_t k = seg; k < l.size(); ++k) r.push_back(l[k]);
    for (size_t k = 1; k < seg; ++k) r.push_back(l[k]);
    r.push_back(at);
    r.erase(std::unique(r.begin(), r.end(), [](const Vec2d& u, const Vec2d& v) { return norm(u - v) < 1e-9; }), r.end());
    if (r.size() >= 4) l = std::move(r);
  }
  return out;
}

}  // namespace

ConnectResult connect_streamlines(const std::vector<std::vector<Vec2d>>& lines_in, const geo::ExPolygons& domain,
                                  const ConnectOptions& opt, const ConnectInput& in) {
  using namespace connect_detail;
  ConnectResult out;
  const size_t n = lines_in.size();
  if (n == 0) return out;
  const auto opened = open_loops_near_ends(lines_in, opt.straight_max_mm);
  const std::vector<std::vector<Vec2d>>& lines = opened ? *opened : lines_in;
  const Candidates c(lines, domain, opt, in);
  out.kept_clear = c.kept_clear;
  const std::vector<long> partner = select_joins(c, n, opt.method, opt);
  // Assembly: each chain's lines, in the order and direction they are entered, with the
  // connectors between them.
  std::vector<long> next_end(2 * n, -1);
  for (size_t e = 0; e < 2 * n; ++e)
    if (partner[e] >= 0) {
      const Candidate& k = c.cands[size_t(partner[e])];
      next_end[e] = long(k.e1 == e ? k.e2 : k.e1);
    }
  for (const std::vector<size_t>& chain : detail::chains_of(n, next_end)) {
    std::vector<Vec2d> path;
    for (size_t j = 0; j < chain.size(); ++j) {
      const size_t enter = chain[j];
      const auto& l = lines[enter / 2];
      if (enter % 2 == 0) path.insert(path.end(), l.begin(), l.end());
      else path.insert(path.end(), l.rbegin(), l.rend());
      const size_t exit = enter ^ 1;
      if (partner[exit] < 0) break;
      const Candidate& k = c.cands[size_t(partner[exit])];
      std::vector<Vec2d> con = k.pts;
      if (k.e1 != exit) std::reverse(con.begin(), con.end());
      out.connectors.push_back(con);
      (k.boundary ? out.along_boundary : out.straight)++;
      path.insert(path.end(), con.begin() + 1, con.end() - 1);
    }
    out.paths.push_back(std::move(path));
  }
  return out;
}

}  // namespace curvy
