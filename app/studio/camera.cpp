#include "camera.hpp"

#include <algorithm>
#include <cmath>

namespace curvy::studio {

Vec3d Camera::forward() const {
  return Vec3d{-std::cos(pitch) * std::cos(yaw), -std::cos(pitch) * std::sin(yaw), -std::sin(pitch)};
}
Vec3d Camera::eye() const { return target - forward() * distance; }
Vec3d Camera::right() const { return normalized(cross(forward(), Vec3d{0, 0, 1})); }
Vec3d Camera::up() const { return cross(right(), forward()); }

Mat4 Camera::view() const {
  const Vec3d f = forward(), r = right(), u = up(), e = eye();
  return Mat4{float(r.x), float(u.x), float(-f.x), 0,  float(r.y), float(u.y), float(-f.y), 0,
              float(r.z), float(u.z), float(-f.z), 0,  float(-dot(r, e)), float(-dot(u, e)), float(dot(f, e)), 1};
}

Mat4 Camera::projection(double aspect, double scene_radius) const {
  const double far_d = distance + 2 * scene_radius + 10;
  const double near_d = std::max(0.05, far_d * 2e-4);
  const double t = 1.0 / std::tan(fov_y / 2);
  Mat4 m{};
  m[0] = float(t / aspect);
  m[5] = float(t);
  m[10] = float(-(far_d + near_d) / (far_d - near_d));
  m[11] = -1;
  m[14] = float(-2 * far_d * near_d / (far_d - near_d));
  return m;
}

void Camera::orbit(double dx, double dy) {
  yaw -= dx * 0.008;
  pitch = std::clamp(pitch + dy * 0.008, -1.55, 1.55);
}

void Camera::pan(double dx, double dy, double h) {
  const double mm_per_px = 2 * distance * std::tan(fov_y / 2) / std::max(1.0, h);
  target = target - right() * (dx * mm_per_px) + up() * (dy * mm_per_px);
}

void Camera::zoom(double steps) { distance = std::clamp(distance * std::pow(0.88, steps), 1.0, 1e5); }

void Camera::fit(const BBox3d& box) {
  if (box.empty()) return;
  target = box.center();
  const double r = std::max(1.0, box.diagonal() / 2);
  distance = r / std::sin(fov_y / 2) * 0.9;  // the bounding sphere is loose; a little closer
}

void Camera::ray(double x, double y, double w, double h, Vec3d& origin, Vec3d& dir) const {
  const double ndc_x = 2 * x / w - 1, ndc_y = 1 - 2 * y / h;
  const double t = std::tan(fov_y / 2);
  origin = eye();
  dir = normalized(forward() + right() * (ndc_x * t * w / h) + up() * (ndc_y * t));
}

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a[size_t(k * 4 + rr)] * b[size_t(c * 4 + k)];
      r[size_t(c * 4 + rr)] = s;
    }
  return r;
}

}  // namespace curvy::studio
