// Quickhull (Barber, Dobkin & Huhdanpaa 1996): start from a tetrahedron, give
// every outside point to one face it sees, repeatedly add the farthest point of
// a face, replacing the faces it sees by a fan to their horizon. The facets the
// stable-pose search rests the part on are then merged from its triangles.
#include "curvy/orient/convex_hull.hpp"

#include <algorithm>
#include <limits>

namespace curvy {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

struct HFace {
  std::array<uint32_t, 3> v{};
  std::array<uint32_t, 3> nb{kNone, kNone, kNone};
  Vec3d n;
  double off = 0;
  std::vector<uint32_t> outside;
  bool alive = true;
  uint32_t visit = 0;
};

class Quickhull {
 public:
  Quickhull(const std::vector<Vec3d>& p, double eps) : P_(p), eps_(eps), start_of_(p.size(), kNone) {}

  ConvexHull run() {
    if (!initial_simplex()) return {};
    std::vector<uint32_t> stack;
    for (uint32_t f = 0; f < F_.size(); ++f)
      if (!F_[f].outside.empty()) stack.push_back(f);
    while (!stack.empty()) {
      const uint32_t f = stack.back();
      stack.pop_back();
      if (!F_[f].alive || F_[f].outside.empty()) continue;
      add_point(f, stack);
    }
    return collect();
  }

 private:
  double dist(const HFace& f, uint32_t p) const { return dot(f.n, P_[p]) - f.off; }

  uint32_t add_face(uint32_t a, uint32_t b, uint32_t c) {
    HFace f;
    f.v = {a, b, c};
    f.n = normalized(cross(P_[b] - P_[a], P_[c] - P_[a]));
    f.off = dot(f.n, P_[a]);
    F_.push_back(std::move(f));
    return uint32_t(F_.size() - 1);
  }

  bool initial_simplex();
  void add_point(uint32_t f, std::vector<uint32_t>& stack);
  ConvexHull collect() const;

  const std::vector<Vec3d>& P_;
  double eps_;
  std::vector<HFace> F_;
  std::vector<uint32_t> start_of_;  // per point: the new face whose horizon edge starts there
  uint32_t stamp_ = 0;
};

bool Quickhull::initial_simplex() {
  const size_t n = P_.size();
  if (n < 4) return false;
  std::array<uint32_t, 6> ext{};
  for (uint32_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      if (P_[i][k] < P_[ext[size_t(2 * k)]][k]) ext[size_t(2 * k)] = i;
      if (P_[i][k] > P_[ext[size_t(2 * k + 1)]][k]) ext[size_t(2 * k + 1)] = i;
    }
  uint32_t i0 = ext[0], i1 = ext[1];
  double best = -1;
  for (uint32_t a : ext)
    for (uint32_t b : ext)
      if (const double d = norm(P_[a] - P_[b]); d > best) best = d, i0 = a, i1 = b;
  if (best <= eps_) return false;
  const Vec3d axis = normalized(P_[i1] - P_[i0]);
  uint32_t i2 = i0;
  best = -1;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3d r = P_[i] - P_[i0];
    if (const double d = norm(r - axis * dot(r, axis)); d > best) best = d, i2 = i;
  }
  if (best <= eps_) return false;
  const Vec3d pn = normalized(cross(P_[i1] - P_[i0], P_[i2] - P_[i0]));
  uint32_t i3 = i0;
  best = -1;
  for (uint32_t i = 0; i < n; ++i)
    if (const double d = std::abs(dot(pn, P_[i] - P_[i0])); d > best) best = d, i3 = i;
  if (best <= eps_) return false;
  const Vec3d c = (P_[i0] + P_[i1] + P_[i2] + P_[i3]) * 0.25;
  const std::array<std::array<uint32_t, 3>, 4> tri{{{i0, i1, i2}, {i0, i1, i3}, {i0, i2, i3}, {i1, i2, i3}}};
  for (auto t : tri) {
    const uint32_t f = add_face(t[0], t[1], t[2]);
    if (dot(F_[f].n, c) - F_[f].off > 0) {  // the centre in front: flip
      F_.pop_back();
      add_face(t[0], t[2], t[1]);
    }
  }
  // Neighbours: the face holding the reversed edge.
  for (uint32_t f = 0; f < 4; ++f)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = F_[f].v[size_t(i)], b = F_[f].v[size_t((i + 1) % 3)];
      for (uint32_t g = 0; g < 4; ++g)
        for (int j = 0; j < 3; ++j)
          if (F_[g].v[size_t(j)] == b && F_[g].v[size_t((j + 1) % 3)] == a) F_[f].nb[size_t(i)] = g;
    }
  for (uint32_t i = 0; i < n; ++i) {
    if (i == i0 || i == i1 || i == i2 || i == i3) continue;
    for (HFace& f : F_)
      if (dist(f, i) > eps_) {
        f.outside.push_back(i);
        break;
      }
  }
  return true;
}

void Quickhull::add_point(uint32_t f0, std::vector<uint32_t>& stack) {
  HFace& seed = F_[f0];
  uint32_t eye = seed.outside[0];
  for (uint32_t p : seed.outside)
    if (dist(seed, p) > dist(seed, eye)) eye = p;
  // The faces the eye sees, connected to the seed.
  ++stamp_;
  std::vector<uint32_t> visible{f0};
  F_[f0].visit = stamp_;
  for (size_t k = 0; k < visible.size(); ++k)
    for (uint32_t h : F_[visible[k]].nb)
      if (F_[h].visit != stamp_ && dist(F_[h], eye) > eps_) F_[h].visit = stamp_, visible.push_back(h);
  struct Edge { uint32_t a, b, inner, outer; };
  std::vector<Edge> horizon;
  for (uint32_t g : visible)
    for (size_t i = 0; i < 3; ++i)
      if (const uint32_t h = F_[g].nb[i]; F_[h].visit != stamp_)
        horizon.push_back({F_[g].v[i], F_[g].v[(i + 1) % 3], g, h});
  // A horizon through one vertex twice (near-coplanar rounding) cannot be
  // fanned: drop the eye, which lies within rounding of the hull anyway.
  bool simple = true;
  for (const Edge& e : horizon) {
    if (start_of_[e.a] != kNone) simple = false;
    start_of_[e.a] = 0;
  }
  for (const Edge& e : horizon) start_of_[e.a] = kNone;
  if (!simple) {
    auto& out = F_[f0].outside;
    out.erase(std::find(out.begin(), out.end(), eye));
    if (!out.empty()) stack.push_back(f0);
    return;
  }
  std::vector<uint32_t> fresh;
  for (const Edge& e : horizon) {
    const uint32_t nf = add_face(e.a, e.b, eye);
    F_[nf].nb[0] = e.outer;
    for (uint32_t& x : F_[e.outer].nb)
      if (x == e.inner) x = nf;
    start_of_[e.a] = nf;
    fresh.push_back(nf);
  }
  for (uint32_t nf : fresh) {
    const uint32_t next = start_of_[F_[nf].v[1]];
    F_[nf].nb[1] = next;
    F_[next].nb[2] = nf;
  }
  for (uint32_t nf : fresh) start_of_[F_[nf].v[0]] = kNone;
  for (uint32_t g : visible) {
    for (uint32_t p : F_[g].outside) {
      if (p == eye) continue;
      for (uint32_t nf : fresh)
        if (dist(F_[nf], p) > eps_) {
          F_[nf].outside.push_back(p);
          break;
        }
    }
    F_[g].outside.clear();
    F_[g].outside.shrink_to_fit();
    F_[g].alive = false;
  }
  for (uint32_t nf : fresh)
    if (!F_[nf].outside.empty()) stack.push_back(nf);
}

ConvexHull Quickhull::collect() const {
  std::vector<uint32_t> id(F_.size(), kNone);
  ConvexHull h;
  for (uint32_t f = 0; f < F_.size(); ++f)
    if (F_[f].alive) id[f] = uint32_t(h.triangles.size()), h.triangles.push_back(F_[f].v);
  for (uint32_t f = 0; f < F_.size(); ++f)
    if (F_[f].alive) h.neighbours.push_back({id[F_[f].nb[0]], id[F_[f].nb[1]], id[F_[f].nb[2]]});
  return h;
}

/// Counter-clockwise convex hull of 2D points (Andrew's monotone chain), as indices into `pts`.
std::vector<uint32_t> hull_2d(const std::vector<Vec2d>& pts) {
  std::vector<uint32_t> idx(pts.size());
  for (uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](uint32_t a, uint32_t b) {
    return pts[a].x != pts[b].x ? pts[a].x < pts[b].x : pts[a].y < pts[b].y;
  });
  if (idx.size() < 3) return idx;
  std::vector<uint32_t> h(2 * idx.size());
  size_t k = 0;
  auto turn = [&](uint32_t o, uint32_t a, uint32_t b) { return cross(pts[a] - pts[o], pts[b] - pts[o]); };
  for (uint32_t i : idx) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], i) <= 0) --k;
    h[k++] = i;
  }
  for (size_t j = idx.size() - 1, lo = k + 1; j-- > 0;) {
    while (k >= lo && turn(h[k - 2], h[k - 1], idx[j]) <= 0) --k;
    h[k++] = idx[j];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

ConvexHull convex_hull(const std::vector<Vec3d>& points, double eps) {
  if (!(eps > 0)) {
    BBox3d box;
    for (const Vec3d& p : points) box.add(p);
    eps = 1e-9 * std::max(box.diagonal(), 1e-300);
  }
  return Quickhull(points, eps).run();
}

std::vector<HullFacet> hull_facets(const std::vector<Vec3d>& points, const ConvexHull& hull, double flat_tol,
                                   std::vector<uint32_t>* triangle_facet) {
  const size_t nt = hull.triangles.size();
  std::vector<Vec3d> tn(nt);
  std::vector<double> ta(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = hull.triangles[t];
    const Vec3d c = cross(points[v[1]] - points[v[0]], points[v[2]] - points[v[0]]);
    tn[t] = normalized(c), ta[t] = 0.5 * norm(c);
  }
  std::vector<uint32_t> order(nt);
  for (uint32_t t = 0; t < nt; ++t) order[t] = t;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return ta[a] > ta[b]; });
  std::vector<char> used(nt, 0);
  std::vector<uint32_t> facet_of(nt, 0);
  std::vector<HullFacet> out;
  for (uint32_t seed : order) {
    if (used[seed]) continue;
    const Vec3d n = tn[seed];
    const double off = dot(n, points[hull.triangles[seed][0]]);
    auto on_plane = [&](uint32_t t) {
      for (uint32_t v : hull.triangles[t])
        if (std::abs(dot(n, points[v]) - off) > flat_tol) return false;
      return dot(tn[t], n) > 0;
    };
    std::vector<uint32_t> region{seed}, verts;
    used[seed] = 1;
    for (size_t k = 0; k < region.size(); ++k)
      for (uint32_t u : hull.neighbours[region[k]])
        if (!used[u] && on_plane(u)) used[u] = 1, region.push_back(u);
    for (uint32_t t : region) {
      facet_of[t] = uint32_t(out.size());
      for (uint32_t v : hull.triangles[t]) verts.push_back(v);
    }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    // Polygon in the plane's frame (e1 x e2 = n: counter-clockwise seen from outside).
    const Vec3d e1 = normalized(cross(std::abs(n.z) < 0.9 ? Vec3d{0, 0, 1} : Vec3d{1, 0, 0}, n)), e2 = cross(n, e1);
    std::vector<Vec2d> p2(verts.size());
    HullFacet f;
    f.normal = n;
    f.offset = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < verts.size(); ++i) {
      p2[i] = {dot(points[verts[i]], e1), dot(points[verts[i]], e2)};
      f.offset = std::max(f.offset, dot(n, points[verts[i]]));
    }
    const std::vector<uint32_t> poly = hull_2d(p2);
    for (size_t i = 0; i < poly.size(); ++i) {
      f.points.push_back(verts[poly[i]]);
      f.area += 0.5 * cross(p2[poly[i]], p2[poly[(i + 1) % poly.size()]]);
    }
    out.push_back(std::move(f));
  }
  std::vector<uint32_t> order_f(out.size()), rank(out.size());
  for (uint32_t i = 0; i < out.size(); ++i) order_f[i] = i;
  std::stable_sort(order_f.begin(), order_f.end(), [&](uint32_t a, uint32_t b) { return out[a].area > out[b].area; });
  std::vector<HullFacet> sorted;
  for (uint32_t i = 0; i < order_f.size(); ++i) rank[order_f[i]] = i, sorted.push_back(std::move(out[order_f[i]]));
  if (triangle_facet) {
    triangle_facet->resize(nt);
    for (size_t t = 0; t < nt; ++t) (*triangle_facet)[t] = rank[facet_of[t]];
  }
  return sorted;
}

}  // namespace curvy
