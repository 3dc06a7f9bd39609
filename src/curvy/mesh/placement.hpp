#pragma once
// Placing a model on the bed: scale, up axis, rotation, drop to z = 0 and
// centre on the bed. The result is in build coordinates (mm, +Z up).
#include <array>
#include <string>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

enum class UpAxis { Z, Y };

struct PlacementOptions {
  double scale = 1.0;                       ///< uniform factor applied first (file units -> mm)
  UpAxis up = UpAxis::Z;                    ///< Y: rotate +Y to +Z (graphics models)
  std::array<double, 3> rotate_deg{0, 0, 0};  ///< extra rotation about X, then Y, then Z (degrees)
  double bed_x_mm = 220, bed_y_mm = 220, max_z_mm = 250;
  bool center = true;                       ///< centre the XY bounding box on the bed
};

/// What placement did, for reports.
struct PlacementResult {
  Vec3d size_mm;      ///< bounding box size after placement
  Vec3d offset_mm;    ///< translation applied after scaling and rotation
};

/// Transforms `mesh` in place. Throws Error(BadInput) when the placed model
/// does not fit the build volume, saying by how much on which axis.
PlacementResult place_on_bed(TriangleMesh& mesh, const PlacementOptions& opt);

}  // namespace curvy
