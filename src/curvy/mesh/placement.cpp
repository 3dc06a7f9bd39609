// Placement on the bed: scale, up axis, rotation (X, then Y, then Z), drop to
// z = 0, centre on the bed, then check the build volume.
#include "curvy/mesh/placement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "curvy/core/error.hpp"

namespace curvy {

namespace {

/// 3x3 rotation, row-major.
struct Mat3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3d apply(const Vec3d& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z, m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
  }
  /// other * this (this applied first).
  Mat3 then(const Mat3& o) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = o.m[i][0] * m[0][j] + o.m[i][1] * m[1][j] + o.m[i][2] * m[2][j];
    return r;
  }
};

Mat3 rotation(int axis, double deg) {
  // fmod is exact; deg_to_rad(1e308) would overflow to inf (and cos to NaN).
  deg = std::fmod(deg, 360.0);
  // Exact values for multiples of 90 degrees, so axis-aligned boxes stay axis-aligned.
  double c = std::cos(deg_to_rad(deg)), s = std::sin(deg_to_rad(deg));
  if (std::fmod(deg, 90.0) == 0.0) {
    c = std::round(c);
    s = std::round(s);
  }
  Mat3 r;
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  r.m[a][a] = c;
  r.m[a][b] = -s;
  r.m[b][a] = s;
  r.m[b][b] = c;
  return r;
}

std::string fmt(double v, const char* f = "%.1f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// A length in mm for messages: 0.1 mm steps, but 4 significant digits above 1e6 mm (not 63 digits).
std::string fmt_mm(double v) { return std::fabs(v) < 1e6 ? fmt(v) : fmt(v, "%.4g"); }

constexpr double kMinScale = 1e-6;  // the schema's minimum of model.scale

void check_fits(const Vec3d& size, const PlacementOptions& opt) {
  const double limit[3] = {opt.bed_x_mm, opt.bed_y_mm, opt.max_z_mm};
  const char* name[3] = {"X", "Y", "Z"};
  const char* what[3] = {"the bed", "the bed", "the maximum height"};
  int worst = -1;
  double ratio = 1.0;  // largest scale factor that fits all axes
  for (int i = 0; i < 3; ++i) {
    if (size[i] > limit[i] && limit[i] / size[i] < ratio) {
      ratio = limit[i] / size[i];
      worst = i;
    }
  }
  if (worst < 0) return;
  // Round the suggestion down to 3 significant digits so it really fits (and is never 0).
  const double exact = opt.scale * ratio;
  const double inv = std::pow(10.0, 2 - std::floor(std::log10(exact)));
  const double suggest = std::floor(exact * inv) / inv;
  const std::string head = "model is " + fmt_mm(size[worst]) + " mm in " + name[worst] + ", " +
                           fmt_mm(size[worst] - limit[worst]) + " mm more than " + what[worst] + " (" +
                           fmt(limit[worst], "%g") + " mm)";
  if (!(suggest >= kMinScale))
    throw Error(ErrorKind::BadInput, head + "; even model.scale=" + fmt(kMinScale, "%g") +
                                         " does not fit; check the file's units and coordinates");
  throw Error(ErrorKind::BadInput, head + "; scale it down with --set model.scale=" + fmt(suggest, "%g"));
}

}  // namespace

PlacementResult place_on_bed(TriangleMesh& mesh, const PlacementOptions& opt) {
  if (!std::isfinite(opt.scale) || opt.scale <= 0) {
    throw Error(ErrorKind::BadInput, "model.scale must be a positive number, got " + fmt(opt.scale, "%g") +
                                         "; use e.g. --set model.scale=1");
  }
  for (double d : opt.rotate_deg)
    if (!std::isfinite(d)) throw Error(ErrorKind::BadInput, "model rotation angles must be finite numbers");
  if (mesh.vertices.empty()) throw Error(ErrorKind::BadInput, "cannot place an empty mesh on the bed");
  Mat3 r;
  if (opt.up == UpAxis::Y) r = r.then(rotation(0, 90));  // (x, y, z) -> (x, -z, y)
  for (int axis = 0; axis < 3; ++axis)
    if (opt.rotate_deg[size_t(axis)] != 0) r = r.then(rotation(axis, opt.rotate_deg[size_t(axis)]));
  // Work on a copy so the mesh is unchanged when it does not fit.
  std::vector<Vec3d> placed(mesh.vertices.size());
  BBox3d box;
  for (size_t i = 0; i < placed.size(); ++i) {
    placed[i] = r.apply(mesh.vertices[i] * opt.scale);
    box.add(placed[i]);
  }
  const Vec3d size = box.size();
  if (!std::isfinite(size.x) || !std::isfinite(size.y) || !std::isfinite(size.z))
    throw Error(ErrorKind::BadInput, "model coordinates overflow after scaling (the size is not a finite number); "
                                     "check the file's units and model.scale");
  check_fits(size, opt);
  Vec3d offset{0, 0, -box.min.z};
  if (opt.center) {
    offset.x = opt.bed_x_mm / 2 - (box.min.x + box.max.x) / 2;
    offset.y = opt.bed_y_mm / 2 - (box.min.y + box.max.y) / 2;
  }
  for (Vec3d& v : placed) v += offset;
  mesh.vertices = std::move(placed);
  return {size, offset};
}

Vec3d AffineMap::apply_linear(const Vec3d& d) const {
  const auto& m = linear;
  return {m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z, m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z,
          m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z};
}

namespace {
using M3 = std::array<std::array<double, 3>, 3>;
std::optional<M3> invert3(const M3& m) {
  M3 c;  // cofactors, transposed
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      c[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
    }
  const double det = m[0][0] * c[0][0] + m[0][1] * c[1][0] + m[0][2] * c[2][0];
  double scale = 0;
  for (const auto& r : m)
    for (double x : r) scale = std::max(scale, std::fabs(x));
  if (!(std::fabs(det) > 1e-14 * scale * scale * scale)) return std::nullopt;
  for (auto& r : c)
    for (double& x : r) x /= det;
  return c;
}
}  // namespace

std::optional<AffineMap> AffineMap::inverse() const {
  const auto inv = invert3(linear);
  if (!inv) return std::nullopt;
  AffineMap r;
  r.linear = *inv;
  r.offset = r.apply_linear(offset) * -1.0;
  return r;
}

std::optional<AffineMap> fit_affine_map(std::span<const Vec3d> from, std::span<const Vec3d> to) {
  if (from.size() != to.size() || from.size() < 4) return std::nullopt;
  // Four spread points: the first, the farthest from it, the farthest from
  // their line, the farthest from their plane.
  const Vec3d p0 = from[0];
  size_t i1 = 0, i2 = 0, i3 = 0;
  double best = 0;
  for (size_t i = 0; i < from.size(); ++i)
    if (const double d = norm(from[i] - p0); d > best) best = d, i1 = i;
  const double size = best;
  if (!(size > 0)) return std::nullopt;
  const Vec3d u = normalized(from[i1] - p0);
  best = 0;
  for (size_t i = 0; i < from.size(); ++i)
    if (const double d = norm(cross(from[i] - p0, u)); d > best) best = d, i2 = i;
  if (!(best > 1e-6 * size)) return std::nullopt;
  const Vec3d n = normalized(cross(from[i1] - p0, from[i2] - p0));
  best = 0;
  for (size_t i = 0; i < from.size(); ++i)
    if (const double d = std::fabs(dot(from[i] - p0, n)); d > best) best = d, i3 = i;
  if (!(best > 1e-6 * size)) return std::nullopt;
  // A F = T with F, T the columns of differences from point 0.
  const size_t idx[3] = {i1, i2, i3};
  M3 F{}, T{};
  for (int c = 0; c < 3; ++c) {
    const Vec3d f = from[idx[c]] - p0, t = to[idx[c]] - to[0];
    for (int r = 0; r < 3; ++r) F[r][c] = f[r], T[r][c] = t[r];
  }
  const auto Fi = invert3(F);
  if (!Fi) return std::nullopt;
  AffineMap a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.linear[r][c] = T[r][0] * (*Fi)[0][c] + T[r][1] * (*Fi)[1][c] + T[r][2] * (*Fi)[2][c];
  a.offset = to[0] - a.apply_linear(p0);
  BBox3d box;
  for (const Vec3d& t : to) box.add(t);
  const double tol = 1e-7 * std::max({box.diagonal(), std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.min.z),
                                      std::fabs(box.max.x), std::fabs(box.max.y), std::fabs(box.max.z)});
  for (size_t i = 0; i < from.size(); ++i)
    if (norm(a.apply(from[i]) - to[i]) > tol) return std::nullopt;
  return a;
}

}  // namespace curvy
