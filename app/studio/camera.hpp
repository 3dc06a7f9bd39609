#pragma once
// The 3D view's orbit camera (Z up, as the build volume): yaw and pitch about a
// target, a distance, a vertical field of view. Matrices are column-major
// float[16] for OpenGL.
#include <array>

#include "curvy/core/vec.hpp"

namespace curvy::studio {

using Mat4 = std::array<float, 16>;

struct Camera {
  Vec3d target{110, 110, 20};
  double yaw = -1.2, pitch = 0.45;  ///< radians; pitch > 0 looks down on the bed
  double distance = 300;            ///< mm from the target
  double fov_y = 0.7;               ///< radians

  Vec3d eye() const;
  Vec3d forward() const;  ///< unit, from the eye to the target
  Vec3d right() const;
  Vec3d up() const;
  Mat4 view() const;
  Mat4 projection(double aspect, double scene_radius) const;

  void orbit(double dx_px, double dy_px);
  void pan(double dx_px, double dy_px, double viewport_h_px);
  void zoom(double wheel_steps);
  /// Frames the box (the model, or the bed when empty).
  void fit(const BBox3d& box);
  /// The ray through a pixel (x right, y down from the top-left) of a w x h viewport.
  void ray(double x, double y, double w, double h, Vec3d& origin, Vec3d& dir) const;
};

Mat4 multiply(const Mat4& a, const Mat4& b);

}  // namespace curvy::studio
