// The build-orientation objective of the paper's eq. 1-2 (Sec. 3.3), made
// fast: only the up direction d changes between evaluations, so a rotated z
// is one dot product; normals and face weights are precomputed.
#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/orient.hpp"

namespace curvy {

namespace {
/// Below this many faces the objective runs on one thread (TBB overhead dominates).
constexpr size_t kParallelFaces = 20000;
/// Work per parallel chunk; a fixed split keeps the floating-point sum identical run to run.
constexpr size_t kChunk = 8192;
}  // namespace

Vec3d orient_up_direction(double alpha, double beta) {
  // z' of R_x(beta) R_z(alpha) v = sin b (sin a x + cos a y) + cos b z.
  return {std::sin(beta) * std::sin(alpha), std::sin(beta) * std::cos(alpha), std::cos(beta)};
}

void orient_angles_from_up(const Vec3d& up, double& alpha, double& beta) {
  const Vec3d d = normalized(up);
  beta = std::acos(std::clamp(d.z, -1.0, 1.0));
  alpha = (d.x == 0 && d.y == 0) ? 0.0 : std::atan2(d.x, d.y);
}

Vec3d orient_rotate(double alpha, double beta, const Vec3d& p) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const Vec3d w{ca * p.x - sa * p.y, sa * p.x + ca * p.y, p.z};  // R_z(alpha)
  return {w.x, cb * w.y - sb * w.z, sb * w.y + cb * w.z};          // R_x(beta)
}

void orient_rotate_mesh(TriangleMesh& mesh, double alpha, double beta) {
  for (Vec3d& v : mesh.vertices) v = orient_rotate(alpha, beta, v);
}

OrientObjective::OrientObjective(const TriangleMesh& mesh, const std::vector<float>& quality, double omega,
                                 double p, double overhang_angle_deg)
    : mesh_(&mesh), sin_phi_(std::sin(deg_to_rad(overhang_angle_deg))) {
  if (!quality.empty() && quality.size() != mesh.vertices.size())
    throw Error(ErrorKind::BadInput, "orientation: " + std::to_string(quality.size()) +
                                         " quality values for a mesh of " + std::to_string(mesh.vertices.size()) +
                                         " vertices");
  if (!(p > 0)) throw Error(ErrorKind::BadSettings, "orient.p must be positive");
  const size_t nv = mesh.vertices.size(), nf = mesh.faces.size();
  const Vec3d o = mesh.bbox().empty() ? Vec3d{} : mesh.bbox().center();
  vx_.resize(nv), vy_.resize(nv), vz_.resize(nv);
  for (size_t v = 0; v < nv; ++v)
    vx_[v] = mesh.vertices[v].x - o.x, vy_[v] = mesh.vertices[v].y - o.y, vz_[v] = mesh.vertices[v].z - o.z;
  nx_.resize(nf), ny_.resize(nf), nz_.resize(nf), cx_.resize(nf), cy_.resize(nf), cz_.resize(nf);
  w_.resize(nf), area_.resize(nf);
  double total = 0;
  for (size_t f = 0; f < nf; ++f) total += (area_[f] = mesh.face_area(f));
  const double inv_total = total > 0 ? 1.0 / total : 0.0;
  for (size_t f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    const Vec3d n = normalized(mesh.face_normal(f));  // same rule as faces_needing_support
    nx_[f] = n.x, ny_[f] = n.y, nz_[f] = n.z;
    const Vec3d c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0 - o;
    cx_[f] = c.x, cy_[f] = c.y, cz_[f] = c.z;
    // q_j = mean of the face's vertex Q (Sec. 3.3); A_j normalised by the total area.
    const double q = quality.empty() ? 0.0
                                     : std::clamp((double(quality[t[0]]) + quality[t[1]] + quality[t[2]]) / 3.0, 0.0, 1.0);
    const double a = area_[f] * inv_total;
    w_[f] = (1 - omega) * a + omega * a * std::pow(q, 1.0 / p);
  }
  auto to_float = [](const std::vector<double>& d) { return std::vector<float>(d.begin(), d.end()); };
  fnx_ = to_float(nx_), fny_ = to_float(ny_), fnz_ = to_float(nz_);
  fcx_ = to_float(cx_), fcy_ = to_float(cy_), fcz_ = to_float(cz_);
}

double OrientObjective::eval_chunk(size_t b, size_t e, const Vec3d& d, double zmin) const {
  // Fast pass in float, branch-free for the common case (face normals come in
  // random order, so a branch per face mispredicts half the time): sum the
  // weights of faces that surely overhang and whose centroid is surely above
  // the bed (the centroid is a lower bound for the highest vertex). Faces
  // within the float error of the threshold, or with a low centroid, get the
  // exact double test of the shared rule (mesh/overhang.hpp) afterwards.
  constexpr double kNormalSlack = 1e-5;  // >> float error of a unit dot product
  constexpr double kHeightSlack = 1e-3;  // mm, >> float error of a centred coordinate
  const double bed = zmin + kOnBedTolMm;
  const float dx = float(d.x), dy = float(d.y), dz = float(d.z);
  const float sure = float(sin_phi_ + kNormalSlack), maybe = float(sin_phi_ - kNormalSlack);
  const float high = float(bed + kHeightSlack);
  double acc[4] = {0, 0, 0, 0};
  std::vector<uint32_t> recheck;
  for (size_t f = b; f < e; ++f) {
    const float nz = dx * fnx_[f] + dy * fny_[f] + dz * fnz_[f];
    const float cz = dx * fcx_[f] + dy * fcy_[f] + dz * fcz_[f];
    const bool clear = -nz > sure && cz > high;
    acc[f & 3] += clear ? w_[f] : 0.0;
    if (-nz > maybe && !clear) recheck.push_back(uint32_t(f));  // rare
  }
  double sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
  const auto& F = mesh_->faces;
  for (uint32_t f : recheck) {
    const double nz = d.x * nx_[f] + d.y * ny_[f] + d.z * nz_[f];
    if (!(-nz > sin_phi_)) continue;  // normal_needs_support on the rotated normal
    // On the bed when every vertex is within kOnBedTolMm of the lowest point.
    double top = -std::numeric_limits<double>::infinity();
    for (uint32_t v : F[f]) top = std::max(top, d.x * vx_[v] + d.y * vy_[v] + d.z * vz_[v]);
    if (top - zmin > kOnBedTolMm) sum += w_[f];
  }
  return sum;
}

double OrientObjective::at_up(const Vec3d& d) const {
  const size_t nv = vx_.size(), nf = w_.size();
  if (nf == 0) return 0;
  if (nf < kParallelFaces) {
    double zmin = std::numeric_limits<double>::infinity();
    for (size_t v = 0; v < nv; ++v) zmin = std::min(zmin, d.x * vx_[v] + d.y * vy_[v] + d.z * vz_[v]);
    return eval_chunk(0, nf, d, zmin);
  }
  const size_t vchunks = (nv + kChunk - 1) / kChunk, fchunks = (nf + kChunk - 1) / kChunk;
  std::vector<double> part(std::max(vchunks, fchunks));
  tbb::parallel_for(size_t(0), vchunks, [&](size_t c) {
    double m = std::numeric_limits<double>::infinity();
    for (size_t v = c * kChunk, e = std::min(nv, v + kChunk); v < e; ++v)
      m = std::min(m, d.x * vx_[v] + d.y * vy_[v] + d.z * vz_[v]);
    part[c] = m;
  });
  const double zmin = *std::min_element(part.begin(), part.begin() + long(vchunks));
  tbb::parallel_for(size_t(0), fchunks,
                    [&](size_t c) { part[c] = eval_chunk(c * kChunk, std::min(nf, (c + 1) * kChunk), d, zmin); });
  double sum = 0;
  for (size_t c = 0; c < fchunks; ++c) sum += part[c];  // fixed order: reproducible
  return sum;
}

double OrientObjective::operator()(double alpha, double beta) const {
  return at_up(orient_up_direction(alpha, beta));
}

}  // namespace curvy
