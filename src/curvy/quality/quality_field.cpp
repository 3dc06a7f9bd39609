// Editing the quality field (paper Sec. 3.2): brush, fill by angle, planar
// face, invert, reset, clear; every edit stored as a diff of changed vertices.
#include "curvy/quality/quality_field.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "curvy/core/error.hpp"
#include "curvy/mesh/refine.hpp"
#include "curvy/quality/detail/planar_region.hpp"

namespace curvy {

namespace {

float clamp01(double v) { return float(std::clamp(v, 0.0, 1.0)); }

double falloff_weight(BrushFalloff f, double t) {
  switch (f) {
    case BrushFalloff::Constant: return 1.0;
    case BrushFalloff::Linear: return 1.0 - t;
    case BrushFalloff::Smooth: return 1.0 - t * t * (3.0 - 2.0 * t);
  }
  return 1.0;
}

void check_size(const std::vector<float>& v, size_t n, const char* what) {
  if (!v.empty() && v.size() != n)
    throw Error(ErrorKind::BadInput, std::string(what) + " has " + std::to_string(v.size()) +
                                         " values but the mesh has " + std::to_string(n) +
                                         " vertices; use the quality file written for this model");
}

}  // namespace

QualityField::QualityField(TriangleMesh mesh, std::vector<float> values, std::vector<float> baseline)
    : mesh_(std::move(mesh)), q_(std::move(values)), baseline_(std::move(baseline)), topo_(mesh_) {
  const size_t n = mesh_.vertices.size();
  check_size(q_, n, "the quality field");
  check_size(baseline_, n, "the baseline quality");
  if (q_.empty()) q_.assign(n, 0.0f);
  for (float& x : q_) x = clamp01(std::isfinite(x) ? x : 0.0);
  if (baseline_.empty()) baseline_ = q_;
  mesh_.quality.clear();
  unit_normal_.resize(mesh_.faces.size());
  for (size_t f = 0; f < unit_normal_.size(); ++f) unit_normal_[f] = normalized(mesh_.face_normal(f));
  opposite_ = opposite_sides(topo_);
  faces_at_start_ = mesh_.faces.size();
}

void QualityField::mesh_changed(bool refined) {
  if (refined) {
    // The refinement updated unit_normal_ for the faces it touched and kept opposite_;
    // the topology follows when read, and the BVH stays valid (same surface).
    topo_stale_ = true;
  } else {
    unit_normal_.resize(mesh_.faces.size());
    for (size_t f = 0; f < unit_normal_.size(); ++f) unit_normal_[f] = normalized(mesh_.face_normal(f));
    bvh_.reset();
    topo_ = MeshTopology(mesh_);
    topo_stale_ = false;
    opposite_ = opposite_sides(topo_);
  }
  ++mesh_version_;
}

void QualityField::sync_topology() {
  if (!topo_stale_) return;
  topo_ = MeshTopology(mesh_);
  topo_stale_ = false;
}

size_t QualityField::MeshChange::bytes() const {
  return face_index.size() * (sizeof(uint32_t) + 2 * sizeof(Face)) + new_vertices.size() * sizeof(Vec3d) +
         (new_q.size() + new_baseline.size()) * sizeof(float) + new_faces.size() * sizeof(Face);
}

std::vector<float> QualityField::face_values() const {
  std::vector<float> out(mesh_.faces.size());
  for (size_t f = 0; f < out.size(); ++f) {
    const Face& t = mesh_.faces[f];
    out[f] = (q_[t[0]] + q_[t[1]] + q_[t[2]]) / 3.0f;
  }
  return out;
}

TriangleMesh QualityField::mesh_with_quality() const {
  TriangleMesh m = mesh_;
  m.quality = q_;
  return m;
}

void QualityField::check_face(size_t f) const {
  if (f >= mesh_.faces.size())
    throw Error(ErrorKind::BadInput, "face " + std::to_string(f) + " does not exist (the mesh has " +
                                         std::to_string(mesh_.faces.size()) + " faces)");
}

size_t QualityField::commit(const std::string& name, const std::vector<uint32_t>& idx, const std::vector<float>& vals) {
  Edit e;
  e.name = name;
  for (size_t i = 0; i < idx.size(); ++i) {
    const uint32_t v = idx[i];
    if (q_[v] == vals[i]) continue;
    e.index.push_back(v);
    e.before.push_back(q_[v]);
    e.after.push_back(vals[i]);
    q_[v] = vals[i];
  }
  const size_t changed = e.index.size();
  if (!grouping_) {
    e.mesh = take_mesh_change();  // a refining dab outside a group
    sync_topology();
  }
  if (changed > 0 || e.mesh) push(std::move(e));
  return changed;
}

void QualityField::push(Edit e) {
  redo_.clear();
  if (grouping_) {
    for (size_t i = 0; i < e.index.size(); ++i) {
      const auto [it, fresh] = group_slot_.try_emplace(e.index[i], group_.index.size());
      if (fresh) {
        group_.index.push_back(e.index[i]);
        group_.before.push_back(e.before[i]);
        group_.after.push_back(e.after[i]);
      } else {
        group_.after[it->second] = e.after[i];
      }
    }
    return;
  }
  undo_.push_back(std::move(e));
  size_t total = history_bytes();
  while (undo_.size() > 1 && total > history_limit_) {
    total -= undo_.front().bytes();
    undo_.erase(undo_.begin());
    ++dropped_;
  }
}

void QualityField::begin_group(const std::string& name) {
  if (grouping_) end_group();
  grouping_ = true;
  group_ = Edit{};
  group_.name = name;
  group_slot_.clear();
  stroke_faces_added_ = 0;
}

void QualityField::end_group() {
  if (!grouping_) return;
  grouping_ = false;
  Edit e = std::move(group_);
  group_slot_.clear();
  // Drop vertices that ended where they started.
  Edit kept;
  kept.name = e.name;
  for (size_t i = 0; i < e.index.size(); ++i)
    if (e.before[i] != e.after[i]) {
      kept.index.push_back(e.index[i]);
      kept.before.push_back(e.before[i]);
      kept.after.push_back(e.after[i]);
    }
  kept.mesh = take_mesh_change();
  sync_topology();
  if (!kept.index.empty() || kept.mesh) push(std::move(kept));
}

bool QualityField::undo() {
  end_group();
  if (undo_.empty()) return false;
  Edit e = std::move(undo_.back());
  undo_.pop_back();
  for (size_t i = 0; i < e.index.size(); ++i) q_[e.index[i]] = e.before[i];
  if (e.mesh) {  // then the refinement goes, with the new vertices' values
    const MeshChange& c = *e.mesh;
    for (size_t i = 0; i < c.face_index.size(); ++i) mesh_.faces[c.face_index[i]] = c.face_before[i];
    mesh_.faces.resize(c.faces_before);
    mesh_.vertices.resize(c.vertices_before);
    q_.resize(c.vertices_before);
    baseline_.resize(c.vertices_before);
    opposite_.clear();
    mesh_changed();
  }
  redo_.push_back(std::move(e));
  return true;
}

bool QualityField::redo() {
  end_group();
  if (redo_.empty()) return false;
  Edit e = std::move(redo_.back());
  redo_.pop_back();
  if (e.mesh) {  // the refinement first, so the values have their vertices
    const MeshChange& c = *e.mesh;
    for (size_t i = 0; i < c.face_index.size(); ++i) mesh_.faces[c.face_index[i]] = c.face_after[i];
    mesh_.faces.insert(mesh_.faces.end(), c.new_faces.begin(), c.new_faces.end());
    mesh_.vertices.insert(mesh_.vertices.end(), c.new_vertices.begin(), c.new_vertices.end());
    q_.insert(q_.end(), c.new_q.begin(), c.new_q.end());
    baseline_.insert(baseline_.end(), c.new_baseline.begin(), c.new_baseline.end());
    opposite_.clear();
    mesh_changed();
  }
  for (size_t i = 0; i < e.index.size(); ++i) q_[e.index[i]] = e.after[i];
  undo_.push_back(std::move(e));
  return true;
}

size_t QualityField::history_bytes() const {
  size_t b = 0;
  for (const auto& e : undo_) b += e.bytes();
  for (const auto& e : redo_) b += e.bytes();
  return b;
}

namespace {
/// The brush's reach (BrushStroke): squared distance to the centre (sphere) or
/// to the view ray through it (circle), and which faces it may paint.
struct BrushRegion {
  const BrushStroke& s;
  bool circle;
  Vec3d view;
  double r2;
  explicit BrushRegion(const BrushStroke& st)
      : s(st), circle(st.shape == BrushShape::Circle && norm(st.view_dir) > 0), view(normalized(st.view_dir)),
        r2(st.radius * st.radius) {}
  double dist2(const Vec3d& p) const {
    const Vec3d d = p - s.center;
    double d2 = dot(d, d);
    if (circle) d2 = std::max(0.0, d2 - dot(d, view) * dot(d, view));
    return d2;
  }
  bool inside(const Vec3d& p) const { return dist2(p) <= r2; }
  /// Faces turned away (circle) and, on overhangs only, faces needing no support are left alone.
  bool face_allowed(const TriangleMesh& m, const Face& t, const Vec3d& unit_normal) const {
    if (circle && !(dot(unit_normal, view) < 0)) return false;
    if (const auto& o = s.overhangs_only) {
      if (!(-dot(unit_normal, o->up) > std::sin(o->phi_t_rad))) return false;
      bool on_bed = true;
      for (const uint32_t v : t) on_bed = on_bed && dot(m.vertices[v], o->up) - o->bed_level <= o->bed_tol;
      if (on_bed) return false;
    }
    return true;
  }
  bool filters() const { return circle || s.overhangs_only.has_value(); }
  /// The face meets the region (sphere, or the cylinder around the view ray).
  bool touches(const Vec3d& a, const Vec3d& b, const Vec3d& c) const {
    auto flat = [&](const Vec3d& p) { return circle ? p - view * dot(p - s.center, view) : p; };
    const Vec3d q = closest_point_on_triangle(s.center, flat(a), flat(b), flat(c));
    return dot(q - s.center, q - s.center) <= r2;
  }
};
}  // namespace

void QualityField::refine_under(const BrushStroke& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const BrushRegion region(s);
  const size_t used = grouping_ ? stroke_faces_added_ : 0;
  const size_t stroke_left = limits_.max_new_faces_per_stroke > used ? limits_.max_new_faces_per_stroke - used : 0;
  const size_t total_left = limits_.max_faces > mesh_.faces.size() ? limits_.max_faces - mesh_.faces.size() : 0;
  RefineOptions opt;
  opt.max_edge = s.refine_edge;
  opt.max_new_faces = std::min(stroke_left, total_left);
  const std::vector<uint32_t> near = faces_near(s);
  opt.candidates = &near;
  // The faces the brush's rim crosses: inside the region with at least one vertex outside.
  auto select = [&](uint32_t f) {
    const Face& t = mesh_.faces[f];
    const Vec3d &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]], &c = mesh_.vertices[t[2]];
    if (region.inside(a) && region.inside(b) && region.inside(c)) return false;
    if (!region.touches(a, b, c)) return false;
    return region.face_allowed(mesh_, t, normalized(cross(b - a, c - a)));
  };
  const uint32_t v0 = uint32_t(mesh_.vertices.size()), f0 = uint32_t(mesh_.faces.size());
  RefineResult r = refine_faces(mesh_, opposite_, select, opt);
  if (r.faces_added > 0) {
    if (!mesh_acc_.open) {
      mesh_acc_ = MeshAccum{};
      mesh_acc_.open = true;
      mesh_acc_.vertices_before = v0;
      mesh_acc_.faces_before = f0;
    }
    for (size_t i = 0; i < r.changed_faces.size(); ++i) {
      const uint32_t f = r.changed_faces[i];
      if (f >= mesh_acc_.faces_before || mesh_acc_.slot.count(f)) continue;  // new in this step, or recorded
      mesh_acc_.slot.emplace(f, mesh_acc_.face_index.size());
      mesh_acc_.face_index.push_back(f);
      mesh_acc_.face_before.push_back(r.changed_faces_before[i]);
    }
    // Q and the baseline at a midpoint: the mean of the edge's ends, so the
    // piecewise-linear field on the surface is what it was.
    for (const auto& [a, b] : r.parents) {
      q_.push_back(0.5f * (q_[a] + q_[b]));
      baseline_.push_back(0.5f * (baseline_[a] + baseline_[b]));
      mesh_acc_.new_q.push_back(q_.back());
      mesh_acc_.new_baseline.push_back(baseline_.back());
    }
    unit_normal_.resize(mesh_.faces.size());
    for (const uint32_t f : r.changed_faces) unit_normal_[f] = normalized(mesh_.face_normal(f));
    for (size_t f = f0; f < mesh_.faces.size(); ++f) unit_normal_[f] = normalized(mesh_.face_normal(f));
    mesh_changed(true);
  }
  if (grouping_) stroke_faces_added_ += r.faces_added;
  refine_report_.faces_added = r.faces_added;
  refine_report_.vertices_added = r.parents.size();
  refine_report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.capped)
    refine_report_.limit_message =
        total_left <= stroke_left
            ? "the mesh reached " + std::to_string(mesh_.faces.size()) + " faces (limit " +
                  std::to_string(limits_.max_faces) + "): the brush paints the rest without refining; " +
                  "undo some strokes or paint with a larger brush"
            : "this stroke refined " + std::to_string(used + r.faces_added) + " faces (limit " +
                  std::to_string(limits_.max_new_faces_per_stroke) +
                  " per stroke): the rest is painted without refining; paint in shorter strokes or with a larger brush";
}

std::shared_ptr<const QualityField::MeshChange> QualityField::take_mesh_change() {
  if (!mesh_acc_.open) return nullptr;
  auto c = std::make_shared<MeshChange>();
  c->vertices_before = mesh_acc_.vertices_before;
  c->faces_before = mesh_acc_.faces_before;
  c->face_index = std::move(mesh_acc_.face_index);
  c->face_before = std::move(mesh_acc_.face_before);
  for (const uint32_t f : c->face_index) c->face_after.push_back(mesh_.faces[f]);
  c->new_vertices.assign(mesh_.vertices.begin() + c->vertices_before, mesh_.vertices.end());
  c->new_faces.assign(mesh_.faces.begin() + c->faces_before, mesh_.faces.end());
  c->new_q = std::move(mesh_acc_.new_q);
  c->new_baseline = std::move(mesh_acc_.new_baseline);
  mesh_acc_ = MeshAccum{};
  return c;
}

void QualityField::ensure_bvh() {
  const size_t n = mesh_.faces.size();
  // Rebuilt when faces appended since (checked one by one) outgrow an eighth of it.
  if (bvh_ && n - bvh_->faces <= std::max<size_t>(2048, bvh_->faces / 8)) return;
  auto b = std::make_shared<Bvh>();
  b->mesh.vertices = mesh_.vertices;
  b->mesh.faces = mesh_.faces;
  b->caster = std::make_unique<RayCaster>(b->mesh);
  b->faces = uint32_t(n);
  const BBox3d box = b->mesh.bbox();
  b->eps = 1e-6 * (box.empty() ? 1.0 : std::max(box.diagonal(), 1e-9));
  bvh_ = std::move(b);
}

std::vector<uint32_t> QualityField::faces_near(const BrushStroke& s) {
  ensure_bvh();
  const BrushRegion region(s);
  const double r = s.radius;
  std::vector<uint32_t> out;
  auto half_diag = [](const Vec3d& lo, const Vec3d& hi) { return 0.5 * norm(hi - lo); };
  if (region.circle) {  // the cylinder around the view ray: the box's centre within r + its half diagonal
    bvh_->caster->faces_in(
        [&](const Vec3d& lo, const Vec3d& hi) {
          const double reach = r + half_diag(lo, hi);
          return region.dist2((lo + hi) * 0.5) <= reach * reach;
        },
        out);
  } else {  // the sphere: the box's nearest point within r
    bvh_->caster->faces_in(
        [&](const Vec3d& lo, const Vec3d& hi) {
          double d2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double e = std::max({lo[a] - s.center[a], 0.0, s.center[a] - hi[a]});
            d2 += e * e;
          }
          return d2 <= r * r;
        },
        out);
  }
  // Faces the refinement appended since the BVH was built.
  for (size_t f = bvh_->faces; f < mesh_.faces.size(); ++f) out.push_back(uint32_t(f));
  std::sort(out.begin(), out.end());
  return out;
}

bool QualityField::face_visible(uint32_t f, const Vec3d& view) {
  // Four points of the face (its centroid and three points a tenth of the way from the
  // corners to it, clear of the edges): visible when one ray towards the camera from
  // just above the face meets nothing. The BVH holds the same surface (see Bvh).
  const Face& t = mesh_.faces[f];
  const Vec3d &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]], &c = mesh_.vertices[t[2]];
  const Vec3d g = (a + b + c) / 3.0;
  const Vec3d up = view * -1.0;
  const double eps = bvh_->eps;
  for (const Vec3d& p : {g, a * 0.9 + g * 0.1, b * 0.9 + g * 0.1, c * 0.9 + g * 0.1})
    if (!bvh_->caster->cast(p + up * eps, up, 1e300, eps)) return true;
  return false;
}

size_t QualityField::brush(const BrushStroke& s) {
  refine_report_ = RefineReport{};
  if (!(s.radius > 0) || !is_finite(s.center)) return 0;
  if (s.refine_edge > 0) refine_under(s);
  if (s.mode == BrushMode::Smooth) sync_topology();
  const BrushRegion region(s);
  const double strength = std::clamp(s.strength, 0.0, 1.0);
  // Only the faces near the dab (BVH), and their vertices: a dab costs what it touches.
  const std::vector<uint32_t> near = faces_near(s);
  const bool occlusion = region.circle && s.visible_only;
  // With a shape or filter that excludes faces, a vertex is painted when one of its faces may be.
  std::vector<uint32_t> verts;
  verts.reserve(3 * near.size());
  for (const uint32_t f : near) {
    const Face& t = mesh_.faces[f];
    if (region.filters()) {
      if (!region.inside(mesh_.vertices[t[0]]) && !region.inside(mesh_.vertices[t[1]]) &&
          !region.inside(mesh_.vertices[t[2]]))
        continue;
      if (!region.face_allowed(mesh_, t, unit_normal_[f])) continue;
      if (occlusion && !face_visible(f, region.view)) continue;
    }
    verts.insert(verts.end(), t.begin(), t.end());
  }
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  std::vector<uint32_t> idx;
  std::vector<float> vals;
  for (const uint32_t v : verts) {
    const double d2 = region.dist2(mesh_.vertices[v]);
    if (d2 > region.r2) continue;
    const double w = strength * falloff_weight(s.falloff, std::sqrt(d2) / s.radius);
    double target = s.mode == BrushMode::Paint ? double(s.value) : 0.0;
    if (s.mode == BrushMode::Smooth) {
      // The 1-ring mean, each neighbour once per shared face (topology.hpp).
      const size_t ring = 2 * topo_.vertex_corners(v).size();
      if (ring == 0) continue;
      double sum = 0;
      topo_.for_each_ring_vertex(v, [&](uint32_t u) { sum += q_[u]; });
      target = sum / double(ring);
    }
    idx.push_back(v);
    vals.push_back(clamp01(q_[v] + w * (target - q_[v])));
  }
  // Values are computed from the old field first (Jacobi), then written.
  return commit("brush", idx, vals);
}

std::vector<uint32_t> QualityField::flood(size_t seed, double max_angle_deg) const {
  check_face(seed);
  const Vec3d n0 = unit_normal_[seed];
  const double cos_max = std::cos(deg_to_rad(std::clamp(max_angle_deg, 0.0, 180.0)));
  std::vector<char> seen(mesh_.faces.size(), 0);
  std::vector<uint32_t> out{uint32_t(seed)}, stack{uint32_t(seed)};
  seen[seed] = 1;
  while (!stack.empty()) {
    const uint32_t f = stack.back();
    stack.pop_back();
    topo_.for_each_adjacent_face(f, [&](uint32_t g) {
      if (seen[g]) return;
      seen[g] = 1;
      // "Differs by less than the threshold", compared with the seed (not the
      // neighbour), so a slowly curving surface does not leak everywhere.
      if (dot(unit_normal_[g], n0) < cos_max) return;
      out.push_back(g);
      stack.push_back(g);
    });
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> QualityField::faces_by_angle(size_t seed, double max_angle_deg) const {
  return flood(seed, max_angle_deg);
}

std::vector<uint32_t> QualityField::planar_face(size_t seed) const {
  check_face(seed);
  return detail::planar_region(mesh_, topo_, uint32_t(seed));
}

namespace {
std::vector<uint32_t> vertices_of(const TriangleMesh& m, const std::vector<uint32_t>& faces) {
  std::vector<uint32_t> v;
  v.reserve(faces.size() * 3);
  for (uint32_t f : faces)
    for (uint32_t x : m.faces[f]) v.push_back(x);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}
}  // namespace

size_t QualityField::fill_by_angle(size_t seed, double max_angle_deg, float value) {
  sync_topology();
  const auto idx = vertices_of(mesh_, faces_by_angle(seed, max_angle_deg));
  return commit("fill", idx, std::vector<float>(idx.size(), clamp01(value)));
}

size_t QualityField::fill_planar_face(size_t seed, float value) {
  sync_topology();
  const auto idx = vertices_of(mesh_, planar_face(seed));
  return commit("planar face", idx, std::vector<float>(idx.size(), clamp01(value)));
}

size_t QualityField::invert() {
  std::vector<uint32_t> idx(q_.size());
  std::vector<float> vals(q_.size());
  for (size_t v = 0; v < q_.size(); ++v) idx[v] = uint32_t(v), vals[v] = 1.0f - q_[v];
  return commit("invert", idx, vals);
}

size_t QualityField::reset_to_baseline() { return set_values(baseline_, "reset"); }

size_t QualityField::clear(float value) { return set_values(std::vector<float>(q_.size(), clamp01(value)), "clear"); }

size_t QualityField::set_values(const std::vector<float>& values, const std::string& name) {
  if (values.size() != q_.size())
    throw Error(ErrorKind::BadInput, "the new quality field has " + std::to_string(values.size()) +
                                         " values but the mesh has " + std::to_string(q_.size()) + " vertices");
  std::vector<uint32_t> idx(q_.size());
  std::vector<float> vals(q_.size());
  for (size_t v = 0; v < q_.size(); ++v) idx[v] = uint32_t(v), vals[v] = clamp01(std::isfinite(values[v]) ? values[v] : 0.0);
  return commit(name, idx, vals);
}

}  // namespace curvy
