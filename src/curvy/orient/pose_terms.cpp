// The print objective's terms for one pose. The quality term is the paper's
// eq. 1-2 (Sec. 3.3); support volume and the supports' landing area come from
// a height field: columns on a grid in the build frame, each listing where it
// crosses overhang faces and up-facing faces; under every overhang crossing
// the support reaches down to the nearest up-facing crossing or the bed.
#include <algorithm>
#include <cmath>
#include <limits>

#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/orient/stable_poses.hpp"

namespace curvy {

namespace {

/// Height-field columns across the bounding-box diagonal: 0.3 mm cells on a
/// 60 mm part, enough for volumes within a few percent, and a few ms a pose.
constexpr double kCellsPerDiagonal = 200;
/// Slack on sin(phi_t) in the overhang test (about 0.001 degrees).
constexpr double kThresholdSlack = 1e-5;
/// Grid offset in cells (irrational-looking: no CAD dimension is a multiple).
constexpr Vec2d kGridPhase{0.3183, 0.2718};
/// Q above this counts as "high quality" in the reported contact.
constexpr double kHighQ = 0.5;

struct Crossing {
  float z;
  uint32_t face;  ///< high bit: overhang (else up-facing)
};
constexpr uint32_t kOverBit = 0x80000000u;

void tangent_frame(const Vec3d& d, Vec3d& e1, Vec3d& e2) {
  const Vec3d h = std::abs(d.z) < 0.9 ? Vec3d{0, 0, 1} : Vec3d{1, 0, 0};
  e1 = normalized(cross(h, d));
  e2 = cross(d, e1);
}

/// Projected (xy) area of the part of triangle (a, b, c) below z = h.
double area_below(const Vec3d& a, const Vec3d& b, const Vec3d& c, double h) {
  const Vec3d v[3] = {a, b, c};
  Vec2d poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3d& p = v[i];
    const Vec3d& q = v[(i + 1) % 3];
    if (p.z <= h) poly[n++] = {p.x, p.y};
    if ((p.z <= h) != (q.z <= h)) {
      const double t = (h - p.z) / (q.z - p.z);
      poly[n++] = {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
    }
  }
  double s = 0;
  for (int i = 0; i < n; ++i) s += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * std::abs(s);
}

/// Calls fn(cell, z) for the grid cell centres inside the projected triangle.
template <class Fn>
void rasterize(const Vec3d& a, Vec3d b, Vec3d c, double inv_cell, int nx, int ny, Fn&& fn) {
  double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area2) < 1e-300) return;
  if (area2 < 0) std::swap(b, c), area2 = -area2;
  const double ux[3] = {a.x * inv_cell, b.x * inv_cell, c.x * inv_cell};
  const double uy[3] = {a.y * inv_cell, b.y * inv_cell, c.y * inv_cell};
  const double s2 = area2 * inv_cell * inv_cell;
  const int i0 = std::max(0, int(std::ceil(std::min({ux[0], ux[1], ux[2]}) - 0.5)));
  const int i1 = std::min(nx - 1, int(std::floor(std::max({ux[0], ux[1], ux[2]}) - 0.5)));
  const int j0 = std::max(0, int(std::ceil(std::min({uy[0], uy[1], uy[2]}) - 0.5)));
  const int j1 = std::min(ny - 1, int(std::floor(std::max({uy[0], uy[1], uy[2]}) - 0.5)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const double px = i + 0.5, py = j + 0.5;
      // Barycentric weights from the edge functions (counter-clockwise).
      const double w0 = (ux[1] - px) * (uy[2] - py) - (uy[1] - py) * (ux[2] - px);
      const double w1 = (ux[2] - px) * (uy[0] - py) - (uy[2] - py) * (ux[0] - px);
      const double w2 = s2 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      fn(size_t(j) * size_t(nx) + size_t(i), (w0 * a.z + w1 * b.z + w2 * c.z) / s2);
    }
}

}  // namespace

PoseEvaluator::PoseEvaluator(const TriangleMesh& mesh, const std::vector<float>& quality, double omega, double p,
                             double overhang_angle_deg, double first_layer_mm)
    : mesh_(&mesh), sin_phi_(std::sin(deg_to_rad(overhang_angle_deg))), first_layer_(first_layer_mm) {
  eq1_ = std::make_shared<OrientObjective>(mesh, quality, omega, p, overhang_angle_deg);
  const size_t nf = mesh.faces.size();
  qface_.assign(nf, 0.0f);
  unit_n_.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    if (!quality.empty()) qface_[f] = (quality[t[0]] + quality[t[1]] + quality[t[2]]) / 3.0f;
    unit_n_[f] = normalized(mesh.face_normal(f));
    surface_ += mesh.face_area(f);
  }
  volume_ = std::abs(solid_mass_properties(mesh).volume);
  diagonal_ = std::max(mesh.bbox().diagonal(), 1e-9);
  cell_ = diagonal_ / kCellsPerDiagonal;
}

PoseTerms PoseEvaluator::operator()(const Vec3d& up) const {
  const TriangleMesh& m = *mesh_;
  PoseTerms t;
  const Vec3d d = normalized(up);
  Vec3d e1, e2;
  tangent_frame(d, e1, e2);
  std::vector<Vec3d> r(m.vertices.size());
  BBox3d box;
  for (size_t v = 0; v < r.size(); ++v) box.add(r[v] = {dot(e1, m.vertices[v]), dot(e2, m.vertices[v]), dot(d, m.vertices[v])});
  // Bed at z = 0; the grid starts a non-round fraction of a cell before the
  // part, so that CAD edges at round distances from its extremes do not fall
  // on rows of cell centres (where rounding would flip whole rows in or out).
  const Vec3d shift{box.min.x - kGridPhase.x * cell_, box.min.y - kGridPhase.y * cell_, box.min.z};
  for (Vec3d& p : r) p = p - shift;
  t.height_mm = box.size().z;
  t.tilt_deg = rad_to_deg(std::acos(std::clamp(d.z, -1.0, 1.0)));
  t.quality = eq1_->at_up(d);
  const double inv_cell = 1.0 / cell_;
  const int nx = int(box.size().x * inv_cell) + 2, ny = int(box.size().y * inv_cell) + 2;
  std::vector<uint32_t> cell_of;
  std::vector<Crossing> cross_of;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Face& F = m.faces[f];
    const Vec3d &a = r[F[0]], &b = r[F[1]], &c = r[F[2]];
    const double nz = dot(unit_n_[f], d);
    const bool on_bed = std::max({a.z, b.z, c.z}) <= kOnBedTolMm;  // the shared rule (mesh/overhang.hpp)
    if (nz < 0 && std::min({a.z, b.z, c.z}) < first_layer_) t.bed_contact_mm2 += area_below(a, b, c, first_layer_);
    // The shared rule, with a hair of slack: CAD chamfers at exactly phi_t
    // would otherwise flip with the rounding of each pose's rotation.
    const bool over = !on_bed && -nz > sin_phi_ + kThresholdSlack;
    if (over) {
      const double area = m.face_area(f);
      t.overhang_area_mm2 += area;
      if (qface_[f] > kHighQ) t.contact_high_q_mm2 += area;
    } else if (!(nz > 0)) {
      continue;  // only overhangs (support tops) and up-facing faces (where support lands) matter
    }
    const uint32_t tag = uint32_t(f) | (over ? kOverBit : 0u);
    rasterize(a, b, c, inv_cell, nx, ny, [&](size_t cell, double z) {
      cell_of.push_back(uint32_t(cell));
      cross_of.push_back({float(z), tag});
    });
  }
  // Counting sort of the crossings by column, then each column by height.
  std::vector<uint32_t> start(size_t(nx) * size_t(ny) + 1, 0);
  for (uint32_t c : cell_of) ++start[c + 1];
  for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<Crossing> col(cross_of.size());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t k = 0; k < cross_of.size(); ++k) col[fill[cell_of[k]]++] = cross_of[k];
  }
  const double cell_area = cell_ * cell_;
  const float same = float(1e-6 * cell_);
  for (size_t c = 0; c + 1 < start.size(); ++c) {
    if (start[c] == start[c + 1]) continue;
    Crossing* b = col.data() + start[c];
    Crossing* e = col.data() + start[c + 1];
    std::sort(b, e, [](const Crossing& x, const Crossing& y) { return x.z < y.z; });
    float floor_z = 0;
    uint32_t floor_face = kOverBit;  // kOverBit alone: the bed
    float last_over = -std::numeric_limits<float>::infinity();
    for (Crossing* k = b; k != e; ++k) {
      if (!(k->face & kOverBit)) {
        floor_z = k->z, floor_face = k->face;
        continue;
      }
      if (k->z - last_over < same) continue;  // a cell centre on an edge shared by two overhangs
      last_over = k->z;
      t.support_volume_mm3 += std::max(0.0, double(k->z - floor_z)) * cell_area;
      if (floor_face != kOverBit) {
        t.landing_area_mm2 += cell_area;
        if (qface_[floor_face] > kHighQ) t.contact_high_q_mm2 += cell_area;
      }
    }
  }
  return t;
}

double PoseEvaluator::score(const PoseTerms& t, const PrintWeights& w, double largest_facet_area) const {
  const double bed = largest_facet_area > 0 ? std::min(1.0, t.bed_contact_mm2 / largest_facet_area) : 0.0;
  return w.quality * t.quality + w.support_volume * t.support_volume_mm3 / std::max(volume_, 1e-300) +
         w.support_contact * t.support_contact_mm2() / std::max(surface_, 1e-300) + w.bed_contact * (1 - bed) +
         w.height * t.height_mm / diagonal_ + w.upright * (1 - std::cos(deg_to_rad(t.tilt_deg))) / 2;
}

}  // namespace curvy
