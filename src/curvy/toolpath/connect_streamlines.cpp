#include "curvy/toolpath/connect_streamlines.hpp"

#include <algorithm>

#include "curvy/toolpath/curvy/chains.hpp"
#include "curvy/toolpath/curvy/connect_parts.hpp"

namespace curvy {

bool segments_cross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const double eps = 1e-12;
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

ConnectResult connect_streamlines(const std::vector<std::vector<Vec2d>>& lines, const geo::ExPolygons& domain,
                                  const ConnectOptions& opt, const ConnectInput& in) {
  using namespace connect_detail;
  ConnectResult out;
  const size_t n = lines.size();
  if (n == 0) return out;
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
