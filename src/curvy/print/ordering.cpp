#include "curvy/print/ordering.hpp"

#include "curvy/print/detail/geom.hpp"

namespace curvy {

using geo::dist2;
using print_detail::nearest_vertex;

void append_loops(const geo::ExPolygons& regions, const ExtrusionPath& style, geo::Point& pos,
                  std::vector<ExtrusionPath>& out) {
  std::vector<const geo::Path*> rings;
  for (const auto& e : regions) {
    if (e.contour.size() >= 3) rings.push_back(&e.contour);
    for (const auto& h : e.holes)
      if (h.size() >= 3) rings.push_back(&h);
  }
  std::vector<char> used(rings.size(), 0);
  for (size_t n = 0; n < rings.size(); ++n) {
    size_t best = 0, best_v = 0;
    double bd = 1e300;
    for (size_t r = 0; r < rings.size(); ++r) {
      if (used[r]) continue;
      const size_t v = nearest_vertex(*rings[r], pos);
      const double d = dist2((*rings[r])[v], pos);
      if (d < bd) { bd = d; best = r; best_v = v; }
    }
    used[best] = 1;
    ExtrusionPath path = style;
    path.points = print_detail::rotated(*rings[best], best_v);
    path.closed = true;
    pos = path.points.front();
    out.push_back(std::move(path));
  }
}

double distance2_to_contour(const geo::ExPolygon& e, const geo::Point& pos) {
  if (e.contour.empty()) return 1e300;
  return dist2(e.contour[nearest_vertex(e.contour, pos)], pos);
}

}  // namespace curvy
