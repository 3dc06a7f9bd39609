#include "curvy/mesh/overhang.hpp"

#include <algorithm>

namespace curvy {

std::vector<char> faces_needing_support(const TriangleMesh& mesh, double phi_t_deg) {
  const double phi = deg_to_rad(phi_t_deg);
  double min_z = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices) min_z = std::min(min_z, v.z);
  std::vector<char> out(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const double top = std::max({mesh.vertices[t[0]].z, mesh.vertices[t[1]].z, mesh.vertices[t[2]].z});
    if (top - min_z <= kOnBedTolMm) continue;  // rests on the bed
    out[f] = normal_needs_support(normalized(mesh.face_normal(f)), phi) ? 1 : 0;
  }
  return out;
}

double overhang_area_mm2(const TriangleMesh& mesh, double phi_t_deg) {
  const auto flags = faces_needing_support(mesh, phi_t_deg);
  double a = 0;
  for (size_t f = 0; f < flags.size(); ++f)
    if (flags[f]) a += mesh.face_area(f);
  return a;
}

}  // namespace curvy
