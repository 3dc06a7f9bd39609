#include "rotation.hpp"

#include <algorithm>
#include <cmath>

#include "curvy/core/vec.hpp"
#include "curvy/orient/orient.hpp"

namespace curvy::studio {

namespace {
using Mat3 = std::array<std::array<double, 3>, 3>;  // row-major

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

/// Right-handed rotation about a coordinate axis, as placement applies it.
Mat3 axis_rotation(int axis, double deg) {
  const double c = std::cos(deg_to_rad(deg)), s = std::sin(deg_to_rad(deg));
  Mat3 r{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  r[a][a] = c;
  r[a][b] = -s;
  r[b][a] = s;
  r[b][b] = c;
  return r;
}
}  // namespace

std::array<double, 3> compose_orientation(const std::array<double, 3>& rotate_deg, double alpha, double beta) {
  // E = Rz Ry Rx (X applied first), O from the optimiser's own rotation of the basis.
  const Mat3 e = mul(axis_rotation(2, rotate_deg[2]), mul(axis_rotation(1, rotate_deg[1]), axis_rotation(0, rotate_deg[0])));
  Mat3 o{};
  for (int j = 0; j < 3; ++j) {
    Vec3d basis{j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
    const Vec3d col = orient_rotate(alpha, beta, basis);
    o[0][j] = col.x;
    o[1][j] = col.y;
    o[2][j] = col.z;
  }
  const Mat3 r = mul(o, e);
  // R = Rz(c) Ry(b) Rx(a): R20 = -sin b, R21 = cos b sin a, R22 = cos b cos a, R10 = sin c cos b, R00 = cos c cos b.
  const double b = std::asin(std::clamp(-r[2][0], -1.0, 1.0));
  double a = 0, c = 0;
  if (std::cos(b) > 1e-9) {
    a = std::atan2(r[2][1], r[2][2]);
    c = std::atan2(r[1][0], r[0][0]);
  } else {  // gimbal lock: put the whole turn on X
    a = std::atan2(-r[1][2], r[1][1]);
  }
  auto deg = [](double rad) {
    const double d = rad_to_deg(rad);
    return std::fabs(d) < 1e-9 ? 0.0 : d;
  };
  return {deg(a), deg(b), deg(c)};
}

}  // namespace curvy::studio
