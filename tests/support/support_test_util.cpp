#include "support_test_util.hpp"

#include "curvy/mesh/overhang.hpp"

namespace curvy::support_test {
geo::ExPolygons flagged_face_projection(const TriangleMesh& m, double phi_t_deg) {
  const auto flags = faces_needing_support(m, phi_t_deg);
  geo::Paths tris;
  for (size_t f = 0; f < flags.size(); ++f) {
    if (!flags[f]) continue;
    geo::Path t;
    for (const auto v : m.faces[f]) t.push_back(geo::to_point({m.vertices[v].x, m.vertices[v].y}));
    if (ClipperLib::Orientation(t) == false) std::reverse(t.begin(), t.end());
    tris.push_back(std::move(t));
  }
  return geo::union_ex(tris);
}

GapViolations gap_violations(const SupportResult& r, const std::vector<SliceLayer>& L, const SupportOptions& o) {
  constexpr double kTol = 0.01;  // mm: offsets and simplification
  // Round joins: the true distance (a miter reaches up to 3x farther at sharp corners).
  const auto grow = [](const geo::ExPolygons& es, double d) { return geo::offset_ex(es, d, ClipperLib::jtRound); };
  GapViolations v;
  const size_t g = size_t(r.top_gap_layers);
  // The object as printed: islands too thin for a perimeter are not there (printed_islands).
  std::vector<geo::ExPolygons> O(L.size());
  for (size_t i = 0; i < L.size(); ++i) O[i] = printed_islands(L[i].regions, o.min_printed_width_mm);
  for (size_t i = 0; i < L.size(); ++i) {
    const auto& S = r.layers[i].S;
    if (S.empty()) continue;
    const auto worst = [&](double& w, const geo::ExPolygons& zone) {
      w = std::max(w, geo::area_mm2(geo::intersection_ex(S, zone)));
    };
    worst(v.near_overhang, grow(O[i], std::min(o.xy_gap_overhang_mm, o.xy_gap_mm) - kTol));
    geo::ExPolygons above, gap_slices;
    for (size_t m = i + 1; m < L.size() && m <= i + 1 + g; ++m) {
      above = geo::union_ex(above, O[m]);
      if (m <= i + g) gap_slices = geo::union_ex(gap_slices, O[m]);
    }
    const auto overhang = geo::difference_ex(above, O[i]);
    geo::ExPolygons near_wall = grow(O[i], o.xy_gap_mm - kTol);
    if (!overhang.empty()) near_wall = geo::difference_ex(near_wall, grow(overhang, 2 * o.xy_gap_mm + kTol));
    worst(v.away, near_wall);
    worst(v.top_gap, gap_slices);
  }
  return v;
}

}  // namespace curvy::support_test
