#include "curvy/mesh/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace curvy {

namespace {

constexpr uint32_t kLeafSize = 4;

Vec3d vmin(const Vec3d& a, const Vec3d& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3d vmax(const Vec3d& a, const Vec3d& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

// Slab test: whether the ray enters the box before t_best (and after t_min).
bool hits_box(const Vec3d& lo, const Vec3d& hi, const Vec3d& o, const Vec3d& inv, double t_min, double t_best) {
  double t0 = t_min, t1 = t_best;
  for (int a = 0; a < 3; ++a) {
    double ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

RayCaster::RayCaster(const TriangleMesh& mesh) : mesh_(mesh) {
  const size_t n = mesh.faces.size();
  order_.resize(n);
  centroid_.resize(n);
  for (uint32_t f = 0; f < n; ++f) {
    order_[f] = f;
    const auto& fc = mesh.faces[f];
    centroid_[f] = (mesh.vertices[fc[0]] + mesh.vertices[fc[1]] + mesh.vertices[fc[2]]) / 3.0;
  }
  nodes_.reserve(2 * n / kLeafSize + 1);
  if (n) build(0, uint32_t(n));
}

uint32_t RayCaster::build(uint32_t first, uint32_t count) {
  const uint32_t id = uint32_t(nodes_.size());
  nodes_.push_back({});
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300}, clo = lo, chi = hi;
  for (uint32_t k = first; k < first + count; ++k) {
    const auto& fc = mesh_.faces[order_[k]];
    for (int c = 0; c < 3; ++c) {
      lo = vmin(lo, mesh_.vertices[fc[c]]);
      hi = vmax(hi, mesh_.vertices[fc[c]]);
    }
    clo = vmin(clo, centroid_[order_[k]]);
    chi = vmax(chi, centroid_[order_[k]]);
  }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  if (count <= kLeafSize) {
    nodes_[id].first = first;
    nodes_[id].count = count;
    return id;
  }
  const Vec3d ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](uint32_t a, uint32_t b) { return centroid_[a][axis] < centroid_[b][axis]; });
  build(first, mid - first);
  const uint32_t right = build(mid, first + count - mid);
  nodes_[id].right = right;
  return id;
}

std::optional<RayHit> RayCaster::cast(const Vec3d& o, const Vec3d& dir, double t_max, double t_min) const {
  if (nodes_.empty()) return std::nullopt;
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3d inv{dir.x != 0 ? 1 / dir.x : inf, dir.y != 0 ? 1 / dir.y : inf, dir.z != 0 ? 1 / dir.z : inf};
  std::optional<RayHit> best;
  double t_best = t_max;
  uint32_t stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& nd = nodes_[stack[--sp]];
    if (!hits_box(nd.lo, nd.hi, o, inv, t_min, t_best)) continue;
    if (nd.count > 0) {
      for (uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
        const uint32_t f = order_[k];
        const auto& fc = mesh_.faces[f];
        const Vec3d& a = mesh_.vertices[fc[0]];
        const Vec3d e1 = mesh_.vertices[fc[1]] - a, e2 = mesh_.vertices[fc[2]] - a;
        const Vec3d p = cross(dir, e2);
        const double det = dot(e1, p);
        if (std::abs(det) < 1e-300) continue;  // parallel (or degenerate)
        const double id = 1 / det;
        const Vec3d s = o - a;
        const double u = dot(s, p) * id;
        if (u < 0 || u > 1) continue;
        const Vec3d q = cross(s, e1);
        const double v = dot(dir, q) * id;
        if (v < 0 || u + v > 1) continue;
        const double t = dot(e2, q) * id;
        if (t <= t_min || t > t_best) continue;
        t_best = t;
        best = RayHit{f, t, u, v, o + dir * t};
      }
    } else if (sp + 2 <= 128) {
      stack[sp++] = nd.right;
      stack[sp++] = uint32_t(&nd - nodes_.data()) + 1;
    }
  }
  return best;
}

void RayCaster::faces_in(const std::function<bool(const Vec3d&, const Vec3d&)>& box_test,
                         std::vector<uint32_t>& out) const {
  if (nodes_.empty()) return;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    const uint32_t id = stack.back();
    stack.pop_back();
    const Node& nd = nodes_[id];
    if (!box_test(nd.lo, nd.hi)) continue;
    if (nd.count > 0) {
      out.insert(out.end(), order_.begin() + nd.first, order_.begin() + nd.first + nd.count);
    } else {
      stack.push_back(nd.right);
      stack.push_back(id + 1);
    }
  }
}

}  // namespace curvy
