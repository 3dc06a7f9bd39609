// Longest-edge bisection with Rivara's LEPP (see refine.hpp).
#include "curvy/mesh/refine.hpp"

#include <algorithm>
#include <tuple>

namespace curvy {

std::vector<uint32_t> opposite_sides(const MeshTopology& topo) {
  std::vector<uint32_t> opp(3 * topo.face_count(), kBoundarySide);
  for (uint32_t e = 0; e < topo.edge_count(); ++e) {
    const auto sides = topo.edge_sides(e);
    if (sides.size() == 2) {
      opp[sides[0]] = sides[1];
      opp[sides[1]] = sides[0];
    } else if (sides.size() > 2) {
      for (const uint32_t s : sides) opp[s] = kNonManifoldSide;
    }
  }
  return opp;
}

Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  // Voronoi regions of the vertices, edges and interior, by barycentric signs.
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3d cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double den = va + vb + vc;
  if (!(den > 0)) return a;  // degenerate triangle
  return a + ab * (vb / den) + ac * (vc / den);
}

namespace {

class Refiner {
 public:
  Refiner(TriangleMesh& m, std::vector<uint32_t>& opp, const RefineOptions& opt)
      : m_(m), opp_(opp), opt_(opt), faces_before_(m.faces.size()), changed_(m.faces.size(), 0) {}

  /// Edge order: squared length, then the (lo, hi) vertex pair (refine.hpp's degeneracy rules).
  std::tuple<double, uint32_t, uint32_t> edge_key(uint32_t a, uint32_t b) const {
    const Vec3d d = m_.vertices[a] - m_.vertices[b];
    return {dot(d, d), std::min(a, b), std::max(a, b)};
  }
  uint32_t longest_side(uint32_t f) const {
    const Face& t = m_.faces[f];
    uint32_t best = 0;
    auto key = edge_key(t[0], t[1]);
    for (uint32_t k = 1; k < 3; ++k) {
      const auto kk = edge_key(t[k], t[(k + 1) % 3]);
      if (kk > key) key = kk, best = k;
    }
    return best;
  }
  double longest_length2(uint32_t f) const {
    const Face& t = m_.faces[f];
    const uint32_t k = longest_side(f);
    return std::get<0>(edge_key(t[k], t[(k + 1) % 3]));
  }

  bool real(uint32_t s) const { return s != kBoundarySide && s != kNonManifoldSide; }

  /// Whether side s can be split (refine.hpp's degeneracy rules).
  bool splittable(uint32_t s) const {
    const uint32_t f = s / 3, o = opp_[s];
    if (o == kNonManifoldSide) return false;
    const Face& t = m_.faces[f];
    const uint32_t k = s % 3;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    auto foreign = [&](uint32_t side, uint32_t g) { return !real(side) || (side / 3 != f && side / 3 != g); };
    if (o == kBoundarySide) return foreign(opp_[3 * f + (k + 1) % 3], f) && foreign(opp_[3 * f + (k + 2) % 3], f);
    const uint32_t g = o / 3;
    if (g == f) return false;
    const Face& u = m_.faces[g];
    const uint32_t j = o % 3;
    // Consistently oriented pair: the face across runs the edge the other way.
    if (u[j] != t[(k + 1) % 3] || u[(j + 1) % 3] != t[k]) return false;
    if (u[(j + 2) % 3] == t[(k + 2) % 3]) return false;  // two faces on the same three vertices
    return foreign(opp_[3 * f + (k + 1) % 3], g) && foreign(opp_[3 * f + (k + 2) % 3], g) &&
           foreign(opp_[3 * g + (j + 1) % 3], f) && foreign(opp_[3 * g + (j + 2) % 3], f);
  }

  void set(uint32_t s, uint32_t o) {
    opp_[s] = o;
    if (real(o)) opp_[o] = s;
  }
  void link(uint32_t a, uint32_t b) {
    opp_[a] = b;
    opp_[b] = a;
  }
  void touch(uint32_t f) {
    if (f < faces_before_ && !changed_[f]) {
      changed_[f] = 1;
      result_.changed_faces.push_back(f);
      result_.changed_faces_before.push_back(m_.faces[f]);
    }
  }
  uint32_t new_face() {
    m_.faces.push_back({});
    opp_.resize(opp_.size() + 3, kBoundarySide);
    ++result_.faces_added;
    return uint32_t(m_.faces.size() - 1);
  }

  /// Splits side s = 3 f + k (a -> b, apex c) at its midpoint m, with the face across:
  /// f = (a, m, c), g = (m, b, c); across (b, a, d): (b, m, d), (m, a, d).
  void split(uint32_t s) {
    const uint32_t f = s / 3, k = s % 3, o = opp_[s];
    const Face t = m_.faces[f];
    const uint32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
    const uint32_t o_bc = opp_[3 * f + (k + 1) % 3], o_ca = opp_[3 * f + (k + 2) % 3];
    const uint32_t m = uint32_t(m_.vertices.size());
    m_.vertices.push_back((m_.vertices[a] + m_.vertices[b]) * 0.5);
    result_.parents.push_back({a, b});
    touch(f);
    const uint32_t g = new_face();
    m_.faces[f] = {a, m, c};
    m_.faces[g] = {m, b, c};
    set(3 * f + 2, o_ca);
    set(3 * g + 1, o_bc);
    link(3 * f + 1, 3 * g + 2);
    if (!real(o)) {
      opp_[3 * f] = opp_[3 * g] = kBoundarySide;
      pending_.insert(pending_.end(), {f, g});
      return;
    }
    const uint32_t f2 = o / 3, j = o % 3;
    const uint32_t d = m_.faces[f2][(j + 2) % 3];
    const uint32_t o_ad = opp_[3 * f2 + (j + 1) % 3], o_db = opp_[3 * f2 + (j + 2) % 3];
    touch(f2);
    const uint32_t g2 = new_face();
    m_.faces[f2] = {b, m, d};
    m_.faces[g2] = {m, a, d};
    set(3 * f2 + 2, o_db);
    set(3 * g2 + 1, o_ad);
    link(3 * f2 + 1, 3 * g2 + 2);
    link(3 * f, 3 * g2);
    link(3 * g, 3 * f2);
    pending_.insert(pending_.end(), {f, g, f2, g2});
  }

  /// Bisects f by its longest edge, splitting first along its LEPP as needed.
  /// False when a non-splittable edge is on the path or the budget is spent.
  bool bisect(uint32_t f) {
    std::vector<uint32_t> path{f};
    while (!path.empty()) {
      if (result_.faces_added + 2 > opt_.max_new_faces) {
        result_.capped = true;
        return false;
      }
      const uint32_t s = path.back();
      const uint32_t side = 3 * s + longest_side(s);
      if (!splittable(side) || path.size() > 64 * 1024) return false;
      const uint32_t o = opp_[side];
      if (!real(o) || 3 * (o / 3) + longest_side(o / 3) == o) {
        split(side);  // a terminal edge: the longest of both its faces
        path.pop_back();
      } else {
        path.push_back(o / 3);
      }
    }
    return true;
  }

  RefineResult run(const std::function<bool(uint32_t)>& select) {
    const double limit2 = opt_.max_edge * opt_.max_edge;
    std::vector<char> blocked;
    auto wanted = [&](uint32_t f) {
      return (f >= blocked.size() || !blocked[f]) && longest_length2(f) > limit2 && select(f);
    };
    std::vector<uint32_t> work;
    if (opt_.candidates) {
      for (const uint32_t f : *opt_.candidates)
        if (f < m_.faces.size() && wanted(f)) work.push_back(f);
    } else {
      for (uint32_t f = 0; f < m_.faces.size(); ++f)
        if (wanted(f)) work.push_back(f);
    }
    while (!work.empty() && !result_.capped) {
      const uint32_t f = work.back();
      work.pop_back();
      if (!wanted(f)) continue;
      pending_.clear();
      if (!bisect(f)) {
        if (result_.capped) break;
        blocked.resize(m_.faces.size(), 0);
        blocked[f] = 1;
      }
      work.push_back(f);  // asked again: it may still be too long
      for (const uint32_t g : pending_)
        if (g != f) work.push_back(g);
    }
    // Ascending, each with what it was.
    std::vector<size_t> order(result_.changed_faces.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return result_.changed_faces[a] < result_.changed_faces[b]; });
    std::vector<uint32_t> idx;
    std::vector<Face> before;
    for (const size_t k : order) {
      idx.push_back(result_.changed_faces[k]);
      before.push_back(result_.changed_faces_before[k]);
    }
    result_.changed_faces = std::move(idx);
    result_.changed_faces_before = std::move(before);
    return std::move(result_);
  }

 private:
  TriangleMesh& m_;
  std::vector<uint32_t>& opp_;
  const RefineOptions& opt_;
  size_t faces_before_;
  std::vector<char> changed_;
  std::vector<uint32_t> pending_;  ///< faces the last bisect made or rewrote
  RefineResult result_;
};

}  // namespace

RefineResult refine_faces(TriangleMesh& mesh, std::vector<uint32_t>& opposite,
                          const std::function<bool(uint32_t face)>& select, const RefineOptions& opt) {
  if (opposite.size() != 3 * mesh.faces.size()) opposite = opposite_sides(MeshTopology(mesh));
  if (!(opt.max_edge > 0)) return {};
  return Refiner(mesh, opposite, opt).run(select);
}

}  // namespace curvy
