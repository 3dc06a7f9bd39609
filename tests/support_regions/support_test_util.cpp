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

}  // namespace curvy::support_test
