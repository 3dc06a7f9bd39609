#pragma once
// Placing a model on the bed: scale, up axis, rotation, drop to z = 0 and
// centre on the bed. The result is in build coordinates (mm, +Z up).
#include <array>
#include <optional>
#include <span>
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
  bool operator==(const PlacementOptions&) const = default;
};

/// What placement did, for reports.
struct PlacementResult {
  Vec3d size_mm;      ///< bounding box size after placement
  Vec3d offset_mm;    ///< translation applied after scaling and rotation
};

/// Transforms `mesh` in place. Throws Error(BadInput) when the placed model
/// does not fit the build volume, saying by how much on which axis.
PlacementResult place_on_bed(TriangleMesh& mesh, const PlacementOptions& opt);

/// x -> linear · x + offset (row-major 3x3).
struct AffineMap {
  std::array<std::array<double, 3>, 3> linear{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3d offset;
  Vec3d apply(const Vec3d& p) const { return apply_linear(p) + offset; }
  Vec3d apply_linear(const Vec3d& d) const;
  /// The inverse map; nullopt when the linear part is singular.
  std::optional<AffineMap> inverse() const;
};

/// The affine map taking from[i] to to[i] for every i (sizes must agree): how a
/// placed mesh came from its file mesh, so a point, a direction or a refined
/// mesh of the file can follow it. Fitted on four spread points and checked on
/// all within 1e-7 of the target's size; nullopt when the points are flat, or
/// no one affine map fits them.
std::optional<AffineMap> fit_affine_map(std::span<const Vec3d> from, std::span<const Vec3d> to);

}  // namespace curvy
