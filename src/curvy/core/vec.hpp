#pragma once
// Small value types for 3D/2D floating-point geometry (millimetres unless named otherwise).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace curvy {

struct Vec3d {
  double x = 0, y = 0, z = 0;
  constexpr Vec3d operator+(const Vec3d& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3d operator-(const Vec3d& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr Vec3d operator/(double s) const { return {x / s, y / s, z / s}; }
  constexpr Vec3d& operator+=(const Vec3d& o) { x += o.x; y += o.y; z += o.z; return *this; }
  constexpr bool operator==(const Vec3d&) const = default;
  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

inline constexpr double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline constexpr Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
inline Vec3d normalized(const Vec3d& a) {
  const double n = norm(a);
  return n > 0 ? a / n : Vec3d{};
}
inline bool is_finite(const Vec3d& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

struct Vec2d {
  double x = 0, y = 0;
  constexpr Vec2d operator+(const Vec2d& o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2d operator-(const Vec2d& o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2d operator*(double s) const { return {x * s, y * s}; }
  constexpr bool operator==(const Vec2d&) const = default;
};
inline constexpr double dot(const Vec2d& a, const Vec2d& b) { return a.x * b.x + a.y * b.y; }
inline constexpr double cross(const Vec2d& a, const Vec2d& b) { return a.x * b.y - a.y * b.x; }
inline double norm(const Vec2d& a) { return std::sqrt(dot(a, a)); }
/// Length of an open polyline (sum of its segments).
template <class Points>
double polyline_length(const Points& p) {
  double l = 0;
  for (size_t k = 1; k < p.size(); ++k) l += norm(p[k] - p[k - 1]);
  return l;
}

/// Axis-aligned box; empty until something is added.
struct BBox3d {
  Vec3d min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  Vec3d max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity()};
  void add(const Vec3d& p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
  }
  bool empty() const { return min.x > max.x; }
  Vec3d size() const { return empty() ? Vec3d{} : max - min; }
  Vec3d center() const { return (min + max) * 0.5; }
  double diagonal() const { return norm(size()); }
};

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace curvy
