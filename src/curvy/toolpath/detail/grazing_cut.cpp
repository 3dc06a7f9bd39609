#include "curvy/toolpath/detail/grazing_cut.hpp"

#include <algorithm>
#include <utility>

#include "curvy/geometry/segment_grid.hpp"

namespace curvy::detail {

size_t cut_grazing(const std::vector<std::vector<Vec2d>>& perims, double r, double min_angle_deg,
                   double min_piece_mm, std::vector<std::vector<Vec2d>>& lines) {
  struct KSeg { Vec2d a, b; };
  std::vector<KSeg> ks;
  for (const auto& pl : perims)
    for (size_t k = 1; k < pl.size(); ++k)
      if (norm(pl[k] - pl[k - 1]) > 1e-9) ks.push_back({pl[k - 1], pl[k]});
  if (ks.empty()) return 0;
  std::vector<uint32_t> ids(ks.size());
  for (uint32_t k = 0; k < ids.size(); ++k) ids[k] = k;
  const geo::SegmentGrid grid(ks, std::move(ids), 1.0);
  struct Touch { double s0, s1, touching, angle; };  // arc lengths on the line; mm along the perimeter
  size_t cuts = 0;
  std::vector<std::vector<Vec2d>> out;
  out.reserve(lines.size());
  std::vector<Touch> ts;
  std::vector<std::pair<double, double>> cut;
  for (auto& l : lines) {
    ts.clear();
    cut.clear();
    std::vector<double> cum(l.size(), 0);
    for (size_t k = 1; k < l.size(); ++k) cum[k] = cum[k - 1] + norm(l[k] - l[k - 1]);
    for (size_t k = 1; k < l.size(); ++k) {
      const Vec2d a = l[k - 1], b = l[k];
      const double len = cum[k] - cum[k - 1];
      if (len < 1e-9) continue;
      grid.visit(a, b, r, [&](uint32_t id) {
        const auto iv = geo::capsule_interval(a, b, ks[id].a, ks[id].b, r);
        if (!iv) return;
        // How long the perimeter segment touches the line's: along the perimeter.
        const auto on_perim = geo::capsule_interval(ks[id].a, ks[id].b, a, b, r);
        const double touching = on_perim ? (on_perim->t1 - on_perim->t0) * norm(ks[id].b - ks[id].a) : 0.0;
        ts.push_back({cum[k - 1] + iv->t0 * len, cum[k - 1] + iv->t1 * len, touching,
                      geo::acute_angle_deg(b - a, ks[id].b - ks[id].a)});
      });
    }
    if (ts.empty()) { out.push_back(std::move(l)); continue; }
    std::sort(ts.begin(), ts.end(), [](const Touch& x, const Touch& y) { return x.s0 < y.s0; });
    auto at = [&](double s) {  // the point at arc length s
      const size_t k = size_t(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());
      if (k == 0) return l.front();
      if (k >= l.size()) return l.back();
      const double seg = cum[k] - cum[k - 1];
      return seg > 0 ? l[k - 1] + (l[k] - l[k - 1]) * ((s - cum[k - 1]) / seg) : l[k];
    };
    for (size_t a = 0; a < ts.size();) {
      double e = ts[a].s1, best = -1, angle = 90;
      size_t b = a;
      for (; b < ts.size() && ts[b].s0 <= e + 1e-6; ++b) {
        e = std::max(e, ts[b].s1);
        if (ts[b].touching > best) { best = ts[b].touching; angle = ts[b].angle; }
      }
      if (angle < min_angle_deg) cut.push_back({ts[a].s0, e});
      a = b;
    }
    if (cut.empty()) { out.push_back(std::move(l)); continue; }
    cuts += cut.size();
    // The kept pieces: between the cuts.
    double from = 0;
    cut.push_back({cum.back(), cum.back()});
    for (const auto& [c0, c1] : cut) {
      if (c0 - from >= min_piece_mm) {
        std::vector<Vec2d> piece{at(from)};
        for (size_t k = 0; k < l.size(); ++k)
          if (cum[k] > from && cum[k] < c0) piece.push_back(l[k]);
        piece.push_back(at(c0));
        out.push_back(std::move(piece));
      }
      from = std::max(from, c1);
    }
  }
  lines = std::move(out);
  return cuts;
}

}  // namespace curvy::detail
