// The build-orientation objective of the paper's eq. 1-2 (Sec. 3.3), made
// fast: only the up direction d changes between evaluations, so a rotated z
// is one dot product; normals and face weights are precomputed.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/orient.hpp"

namespace curvy {

namespace {
/// Faces (or vertices) per position block: small enough that a block near the
/// bed is cheap to scan, large enough that the block loop is short.
constexpr uint32_t kBlock = 32;
/// Blocks per super-block (a second level of bounding spheres).
constexpr uint32_t kBlocksPerSuper = 16;
/// Safety margins of the group bounds (double rounding is ~1e-13 here); a
/// group within the margin of a decision is simply tested face by face.
constexpr double kCosMargin = 1e-9, kAngleMargin = 1e-7, kRadiusMargin = 1e-9;

/// 30-bit Morton code of a point quantised to 1024 steps per axis of `box`.
uint32_t morton(const Vec3d& p, const BBox3d& box) {
  const Vec3d s = box.max - box.min;
  auto q = [](double t, double lo, double ext) {
    const double u = ext > 0 ? (t - lo) / ext : 0.0;
    return uint32_t(std::clamp(u * 1023.0, 0.0, 1023.0));
  };
  auto spread = [](uint32_t x) {
    x = (x | (x << 16)) & 0x030000FF;
    x = (x | (x << 8)) & 0x0300F00F;
    x = (x | (x << 4)) & 0x030C30C3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
  };
  return spread(q(p.x, box.min.x, s.x)) | (spread(q(p.y, box.min.y, s.y)) << 1) |
         (spread(q(p.z, box.min.z, s.z)) << 2);
}

/// w when `keep`, else +0, without a branch (in a straddling cone the test is
/// a coin flip for the branch predictor, and compilers turn ?: into a branch).
inline double masked(double w, bool keep) {
  return std::bit_cast<double>(std::bit_cast<uint64_t>(w) & (uint64_t(0) - uint64_t(keep)));
}

/// Indices 0..n-1 ordered by key (ties by index: deterministic).
std::vector<uint32_t> order_by(const std::vector<uint32_t>& key) {
  std::vector<uint32_t> idx(key.size());
  for (uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  return idx;
}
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
    : mesh_(&mesh), topo_(mesh), sin_phi_(std::sin(deg_to_rad(overhang_angle_deg))) {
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
  nx_.resize(nf), ny_.resize(nf), nz_.resize(nf);
  w_.resize(nf), area_.resize(nf);
  double total = 0;
  for (size_t f = 0; f < nf; ++f) total += (area_[f] = mesh.face_area(f));
  const double inv_total = total > 0 ? 1.0 / total : 0.0;
  for (size_t f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    const Vec3d n = normalized(mesh.face_normal(f));  // same rule as faces_needing_support
    nx_[f] = n.x, ny_[f] = n.y, nz_[f] = n.z;
    // q_j = mean of the face's vertex Q (Sec. 3.3); A_j normalised by the total area.
    const double q = quality.empty() ? 0.0
                                     : std::clamp((double(quality[t[0]]) + quality[t[1]] + quality[t[2]]) / 3.0, 0.0, 1.0);
    const double a = area_[f] * inv_total;
    w_[f] = (1 - omega) * a + omega * a * std::pow(q, 1.0 / p);
  }
  build_normal_cones(overhang_angle_deg);
  build_position_blocks();
}

void OrientObjective::build_normal_cones(double overhang_angle_deg) {
  // Cube-map bins of the unit normal, k x k per cube face; zero normals get a
  // bin of their own that is always tested face by face. k balances the cone
  // loop (6 k^2) against the faces of straddling cones (~ n / k).
  const size_t nf = w_.size();
  const uint32_t k = uint32_t(std::clamp(std::lround(std::cbrt(0.06 * double(nf))), 1L, 48L));
  const uint32_t zero_bin = 6 * k * k;
  std::vector<uint32_t> bin(nf);
  for (size_t f = 0; f < nf; ++f) {
    const double n[3] = {nx_[f], ny_[f], nz_[f]};
    int m = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(n[i]) > std::abs(n[m])) m = i;
    if (n[m] == 0) { bin[f] = zero_bin; continue; }
    const double u = n[(m + 1) % 3] / std::abs(n[m]), v = n[(m + 2) % 3] / std::abs(n[m]);
    auto cell = [k](double t) { return std::min(k - 1, uint32_t(std::max(0.0, (t + 1) * 0.5 * k))); };
    bin[f] = (uint32_t(2 * m) + (n[m] < 0 ? 1u : 0u)) * k * k + cell(u) * k + cell(v);
  }
  const std::vector<uint32_t> order = order_by(bin);
  snx_.resize(nf), sny_.resize(nf), snz_.resize(nf), sw_.resize(nf), cone_pos_.resize(nf);
  for (uint32_t i = 0; i < nf; ++i) {
    const uint32_t f = order[i];
    snx_[i] = nx_[f], sny_[i] = ny_[f], snz_[i] = nz_[f], sw_[i] = w_[f], cone_pos_[f] = i;
  }
  // Overhang iff the angle between n and -d is below psi = 90 deg - phi_t.
  const double psi = kPi / 2 - deg_to_rad(overhang_angle_deg);
  for (uint32_t b = 0; b < nf;) {
    uint32_t e = b;
    while (e < nf && bin[order[e]] == bin[order[b]]) ++e;
    Group g;
    g.begin = b, g.end = e;
    Vec3d axis{};
    for (uint32_t i = b; i < e; ++i) axis += Vec3d{snx_[i], sny_[i], snz_[i]}, g.sum += sw_[i];
    g.a = 2, g.b = -2;  // never all in, never all out: test each face
    if (bin[order[b]] != zero_bin && norm(axis) > 0) {
      axis = normalized(axis);
      double min_cos = 1;
      for (uint32_t i = b; i < e; ++i) min_cos = std::min(min_cos, dot(axis, Vec3d{snx_[i], sny_[i], snz_[i]}));
      const double theta = std::acos(std::clamp(min_cos, -1.0, 1.0)) + kAngleMargin;
      if (psi - theta > 0) g.a = std::cos(psi - theta) + kCosMargin;
      if (psi + theta < kPi) g.b = std::cos(psi + theta) - kCosMargin;
    }
    g.x = axis.x, g.y = axis.y, g.z = axis.z;
    cones_.push_back(g);
    b = e;
  }
}

void OrientObjective::build_position_blocks() {
  const size_t nv = vx_.size();
  BBox3d box;
  for (size_t v = 0; v < nv; ++v) box.add(Vec3d{vx_[v], vy_[v], vz_[v]});
  auto sphere = [&](Group& g, auto&& each_vertex) {
    BBox3d bb;
    each_vertex([&](uint32_t v) { bb.add(Vec3d{vx_[v], vy_[v], vz_[v]}); });
    const Vec3d c = bb.center();
    double r2 = 0;
    each_vertex([&](uint32_t v) { r2 = std::max(r2, dot(Vec3d{vx_[v], vy_[v], vz_[v]} - c, Vec3d{vx_[v], vy_[v], vz_[v]} - c)); });
    g.x = c.x, g.y = c.y, g.z = c.z, g.a = std::sqrt(r2) * (1 + 1e-12) + kRadiusMargin;
  };
  std::vector<uint32_t> key(nv);
  for (uint32_t v = 0; v < nv; ++v) key[v] = morton({vx_[v], vy_[v], vz_[v]}, box);
  const std::vector<uint32_t> vorder = order_by(key);
  svx_.resize(nv), svy_.resize(nv), svz_.resize(nv);
  for (uint32_t i = 0; i < nv; ++i) svx_[i] = vx_[vorder[i]], svy_[i] = vy_[vorder[i]], svz_[i] = vz_[vorder[i]];
  svid_ = vorder;
  for (uint32_t b = 0; b < nv; b += kBlock) {
    Group g;
    g.begin = b, g.end = uint32_t(std::min<size_t>(nv, b + kBlock));
    sphere(g, [&](auto&& fn) { for (uint32_t i = g.begin; i < g.end; ++i) fn(vorder[i]); });
    vblocks_.push_back(g);
  }
  for (uint32_t b = 0; b < vblocks_.size(); b += kBlocksPerSuper) {
    Group g;
    g.begin = b, g.end = uint32_t(std::min<size_t>(vblocks_.size(), b + kBlocksPerSuper));
    sphere(g, [&](auto&& fn) {
      for (uint32_t i = vblocks_[g.begin].begin; i < vblocks_[g.end - 1].end; ++i) fn(vorder[i]);
    });
    vsupers_.push_back(g);
  }
}

double OrientObjective::lowest(const Vec3d& d) const {
  // Scan the block with the lowest bound first, then only the blocks (of
  // super-blocks) that could hold something lower. Same dot product per
  // vertex as everywhere else.
  auto bound = [&](const Group& g) { return d.x * g.x + d.y * g.y + d.z * g.z - g.a; };
  auto scan = [&](const Group& g, double z) {
    for (uint32_t i = g.begin; i < g.end; ++i) z = std::min(z, d.x * svx_[i] + d.y * svy_[i] + d.z * svz_[i]);
    return z;
  };
  if (vsupers_.empty()) return 0;
  auto lowest_bound = [&](const std::vector<Group>& gs, size_t b, size_t e) {
    size_t first = b;
    for (size_t i = b + 1; i < e; ++i)
      if (bound(gs[i]) < bound(gs[first])) first = i;
    return first;
  };
  const Group& s0 = vsupers_[lowest_bound(vsupers_, 0, vsupers_.size())];
  const size_t first = lowest_bound(vblocks_, s0.begin, s0.end);
  double z = scan(vblocks_[first], std::numeric_limits<double>::infinity());
  for (const Group& sg : vsupers_) {
    if (!(bound(sg) < z)) continue;
    for (size_t b = sg.begin; b < sg.end; ++b)
      if (b != first && bound(vblocks_[b]) < z) z = scan(vblocks_[b], z);
  }
  return z;
}

void OrientObjective::faces_on_bed(const Vec3d& d, double zmin, std::vector<uint32_t>& pos) const {
  // A face rests on the bed when its highest vertex is within kOnBedTolMm of
  // the lowest point, so all its vertices are that low: look only around the
  // low vertices, found in the blocks whose sphere reaches that low.
  const double reach = zmin + kOnBedTolMm;
  auto far = [&](const Group& g) { return d.x * g.x + d.y * g.y + d.z * g.z - g.a > reach; };
  for (const Group& sg : vsupers_) {
    if (far(sg)) continue;
    for (uint32_t b = sg.begin; b < sg.end; ++b) {
      if (far(vblocks_[b])) continue;
      faces_at_low_vertices(d, zmin, vblocks_[b], pos);
    }
  }
  std::sort(pos.begin(), pos.end());
}

void OrientObjective::faces_at_low_vertices(const Vec3d& d, double zmin, const Group& g,
                                            std::vector<uint32_t>& pos) const {
  const auto& F = mesh_->faces;
  for (uint32_t i = g.begin; i < g.end; ++i) {
    if (d.x * svx_[i] + d.y * svy_[i] + d.z * svz_[i] - zmin > kOnBedTolMm) continue;
    const uint32_t v = svid_[i];
    for (const uint32_t corner : topo_.vertex_corners(v)) {
      const uint32_t f = corner / 3;
      if (v != std::min({F[f][0], F[f][1], F[f][2]})) continue;  // each face once, from its first vertex
      double top = -std::numeric_limits<double>::infinity();
      for (uint32_t u : F[f]) top = std::max(top, d.x * vx_[u] + d.y * vy_[u] + d.z * vz_[u]);
      if (!(top - zmin > kOnBedTolMm)) pos.push_back(cone_pos_[f]);
    }
  }
}

double OrientObjective::at_up(const Vec3d& d) const {
  if (w_.empty()) return 0;
  std::vector<uint32_t> bed;  // cone-order positions of faces resting on the bed (few)
  faces_on_bed(d, lowest(d), bed);
  const double *nx = snx_.data(), *ny = sny_.data(), *nz = snz_.data(), *w = sw_.data();
  const double sin_phi = sin_phi_;
  double sum = 0;
  size_t k = 0;
  for (const Group& c : cones_) {
    const double cg = -(d.x * c.x + d.y * c.y + d.z * c.z);  // cos of the angle between the axis and -d
    if (cg < c.b) continue;                                   // no face of the cone overhangs
    while (k < bed.size() && bed[k] < c.begin) ++k;
    const bool has_bed = k < bed.size() && bed[k] < c.end;
    if (cg > c.a && !has_bed) {  // every face overhangs
      sum += c.sum;
      continue;
    }
    // Face by face, in runs between the resting faces (which are skipped).
    for (uint32_t i = c.begin; i < c.end;) {
      const uint32_t stop = k < bed.size() && bed[k] < c.end ? bed[k] : c.end;
      double run0 = 0, run1 = 0;  // two chains: the adds need not wait on each other
      for (; i + 1 < stop; i += 2) {
        // rotated normal's z; normal_needs_support on the rotated normal
        const double nz0 = d.x * nx[i] + d.y * ny[i] + d.z * nz[i];
        const double nz1 = d.x * nx[i + 1] + d.y * ny[i + 1] + d.z * nz[i + 1];
        run0 += masked(w[i], -nz0 > sin_phi);
        run1 += masked(w[i + 1], -nz1 > sin_phi);
      }
      for (; i < stop; ++i) run0 += masked(w[i], -(d.x * nx[i] + d.y * ny[i] + d.z * nz[i]) > sin_phi);
      const double run = run0 + run1;
      sum += run;
      if (stop < c.end) ++i, ++k;  // a face resting on the bed costs nothing
    }
  }
  return sum;
}

double OrientObjective::operator()(double alpha, double beta) const {
  return at_up(orient_up_direction(alpha, beta));
}

}  // namespace curvy
