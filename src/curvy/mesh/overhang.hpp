#pragma once
// The overhang rule shared by orientation (Sec. 3.3, eq. 1) and support
// generation: with its unit normal n in build coordinates, a face needs
// support when -n_z > sin(phi_t), phi_t measured from the build direction
// (Cura's support angle; PrusaSlicer's threshold is measured from horizontal,
// 90 - phi_t). A face whose vertices all lie within kOnBedTolMm of the lowest
// point rests on the bed and needs none.
#include <vector>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// Faces closer than this to the lowest point rest on the bed (mm, after model.scale).
inline constexpr double kOnBedTolMm = 0.01;

/// True when a face with unit normal n needs support for threshold phi_t (radians).
inline bool normal_needs_support(const Vec3d& unit_normal, double phi_t_rad) {
  return -unit_normal.z > std::sin(phi_t_rad);
}

/// Per-face flag: needs support in the mesh's current orientation (build coordinates).
std::vector<char> faces_needing_support(const TriangleMesh& mesh, double phi_t_deg);

/// Total area (mm^2) of the faces that need support.
double overhang_area_mm2(const TriangleMesh& mesh, double phi_t_deg);

}  // namespace curvy
