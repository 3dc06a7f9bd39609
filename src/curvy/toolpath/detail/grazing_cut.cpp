#include "curvy/toolpath/detail/grazing_cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>

#include "curvy/geometry/arc_length.hpp"
#include "curvy/geometry/crossing.hpp"

namespace curvy::detail {

size_t cut_grazing(const geo::PolylineSegments& perims, const std::vector<std::vector<Vec2d>>* above,
                   const GrazingCutOptions& opt, std::vector<std::vector<Vec2d>>& lines) {
  if (perims.empty()) return 0;
  const double r = opt.contact_radius_mm, min_angle_deg = opt.min_angle_deg, min_piece_mm = opt.min_piece_mm,
               above_r = opt.above_radius_mm;
  const auto& ks = perims.segments;
  struct Touch {
    uint32_t perim;
    geo::CrossingTouch t;  ///< s: arc length on the line; p: mm along the perimeter segment
  };
  std::vector<geo::CrossingTouch> of_perim;
  std::vector<geo::Crossing> crossings;
  size_t cuts = 0;
  std::vector<std::vector<Vec2d>> out;
  out.reserve(lines.size());
  std::vector<Touch> ts;
  std::vector<std::pair<double, double>> cut;
  // The support of the layer above, which what is cut must not leave hanging: a piece
  // within above_r of one of its lines stays (indexed when the first cut needs it).
  std::unique_ptr<geo::PolylineSegments> above_index;
  auto under_above = [&](Vec2d q) {
    if (!above || above->empty()) return false;
    if (!above_index) above_index = std::make_unique<geo::PolylineSegments>(*above);
    bool hit = false;
    above_index->grid.visit(q, q, above_r, [&](uint32_t id) {
      return hit = geo::segment_distance(q, q, above_index->segments[id].a, above_index->segments[id].b) <= above_r;
    });
    return hit;
  };
  // Adds to `cut` the parts of [s0, s1] on line l (arc lengths cum) not under the layer
  // above, sampled every kStepMm.
  constexpr double kStepMm = 0.05;
  auto cut_piece = [&](const std::vector<Vec2d>& l, const std::vector<double>& cum, double s0, double s1,
                       std::vector<std::pair<double, double>>& into) {
    auto at = [&](double s) { return geo::point_at_arc(l, cum, s).point; };
    if (!above || above->empty()) {
      into.push_back({s0, s1});
      return;
    }
    const int n = std::max(1, int(std::ceil((s1 - s0) / kStepMm)));
    double run = -1;  // start of the current run of free samples
    for (int k = 0; k <= n; ++k) {
      const double s = s0 + (s1 - s0) * double(k) / n;
      const bool free = !under_above(at(s));
      if (free && run < 0) run = s;
      if ((!free || k == n) && run >= 0) {
        const double end = free ? s : s - (s1 - s0) / n;
        if (end > run) into.push_back({run, end});
        run = -1;
      }
    }
  };
  for (auto& l : lines) {
    ts.clear();
    cut.clear();
    const std::vector<double> cum = geo::cumulative_lengths(l);
    for (size_t k = 1; k < l.size(); ++k) {
      const Vec2d a = l[k - 1], b = l[k];
      const double len = cum[k] - cum[k - 1];
      if (len < 1e-9) continue;
      perims.grid.visit(a, b, r, [&](uint32_t id) {
        const auto iv = geo::capsule_interval(a, b, ks[id].a, ks[id].b, r);
        if (!iv) return;
        // How long the perimeter segment touches the line's: along the perimeter.
        const auto on_perim = geo::capsule_interval(ks[id].a, ks[id].b, a, b, r);
        if (!on_perim) return;
        const double slen = norm(ks[id].b - ks[id].a);
        ts.push_back({ks[id].polyline,
                      {cum[k - 1] + iv->t0 * len, cum[k - 1] + iv->t1 * len, on_perim->t0 * slen,
                       on_perim->t1 * slen, geo::acute_angle_deg(b - a, ks[id].b - ks[id].a)}});
      });
    }
    if (ts.empty()) { out.push_back(std::move(l)); continue; }
    // Per perimeter, as the analyzer judges each object path's crossings on its own (a
    // line can cross one carried layer's perimeter and graze the next one's).
    std::sort(ts.begin(), ts.end(), [](const Touch& x, const Touch& y) {
      return x.perim != y.perim ? x.perim < y.perim : x.t.s0 < y.t.s0;
    });
    auto at = [&](double s) { return geo::point_at_arc(l, cum, s).point; };
    for (size_t a = 0; a < ts.size();) {
      size_t b = a;
      of_perim.clear();
      for (; b < ts.size() && ts[b].perim == ts[a].perim; ++b) of_perim.push_back(ts[b].t);
      crossings.clear();
      geo::group_crossings(of_perim, crossings);
      for (const geo::Crossing& c : crossings)
        if (c.angle_deg < min_angle_deg) cut_piece(l, cum, c.s0, c.s1, cut);
      a = b;
    }
    if (cut.empty()) { out.push_back(std::move(l)); continue; }
    cuts += cut.size();
    std::sort(cut.begin(), cut.end());  // pieces of different perimeters' contacts may overlap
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

bool grazes_perimeter(const geo::PolylineSegments& perims, Vec2d a, Vec2d b, double contact_mm) {
  if (perims.empty() || norm(b - a) < 1e-9) return false;
  bool hit = false;
  perims.grid.visit(a, b, contact_mm, [&](uint32_t id) {
    const auto& s = perims.segments[id];
    if (geo::segment_distance(a, b, s.a, s.b) > contact_mm) return false;
    hit = geo::acute_angle_deg(b - a, s.b - s.a) < geo::kSteepCrossingDeg;  // the analyser's angle
    return hit;
  });
  return hit;
}

}  // namespace curvy::detail
