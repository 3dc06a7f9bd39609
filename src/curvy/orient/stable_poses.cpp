// Resting poses on the convex hull's facets and their stability: a part put
// on the bed settles onto a hull facet, and stays there when its centre of
// mass is above the facet's polygon (quasi-static stability).
#include "curvy/orient/stable_poses.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace curvy {

MassProperties solid_mass_properties(const TriangleMesh& mesh) {
  // Tetrahedra from the bounding-box centre: signed volumes sum to the
  // solid's volume for a closed mesh, and their centroids weighted by volume
  // to its centre of mass (inner shells and cavities subtract by their sign).
  MassProperties m;
  if (mesh.faces.empty()) return m;
  const Vec3d o = mesh.bbox().center();
  Vec3d moment{};
  for (const Face& f : mesh.faces) {
    const Vec3d a = mesh.vertices[f[0]] - o, b = mesh.vertices[f[1]] - o, c = mesh.vertices[f[2]] - o;
    const double v = dot(a, cross(b, c)) / 6.0;
    m.volume += v;
    moment += (a + b + c) * (v / 4.0);
  }
  m.centroid = o + (m.volume != 0 ? moment / m.volume : Vec3d{});
  return m;
}

namespace {

/// Signed distance from p to the edges of a convex polygon (counter-clockwise
/// around n), positive inside.
double polygon_margin(const std::vector<Vec3d>& pts, const HullFacet& f, const Vec3d& p) {
  double m = std::numeric_limits<double>::infinity();
  const size_t k = f.points.size();
  for (size_t i = 0; i < k; ++i) {
    const Vec3d a = pts[f.points[i]], b = pts[f.points[(i + 1) % k]];
    const Vec3d e = b - a;
    const double len = norm(e);
    if (len == 0) continue;
    // Inward edge normal in the plane: n x e points left of e, i.e. inside.
    const Vec3d in = cross(f.normal, e) / len;
    m = std::min(m, dot(p - a, in));
  }
  return std::isfinite(m) ? m : -std::numeric_limits<double>::infinity();
}

/// The CoM height at the top of the roll over hull edge (a, b) from the pose
/// down-normal nf to ng: heights along the roll are dot(a - c, u) for u on the
/// arc from nf to ng about the edge, highest where u points from the CoM to
/// the edge line, if the arc passes there.
double roll_height(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& nf, const Vec3d& ng, double hf,
                   double hg) {
  const Vec3d e = normalized(b - a);
  Vec3d w = a - c;
  w = w - e * dot(w, e);
  const double s = dot(cross(nf, ng), e);
  const bool inside = dot(cross(nf, w), e) * s >= 0 && dot(cross(w, ng), e) * s >= 0;
  return std::max({hf, hg, inside ? norm(w) : 0.0});
}

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) {
    for (uint32_t i = 0; i < n; ++i) parent[i] = i;
  }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

/// Energy barrier of each stable pose: how far its CoM must rise before the
/// part rolls into another stable pose's basin (0-dimensional persistence of
/// the CoM height over the facet graph, edges in order of their roll height).
/// A sphere's tessellation facets have almost none; a box face a lot.
void set_barriers(const ConvexHull& hull, const std::vector<uint32_t>& tri_facet, RestingPoses& rp) {
  struct Link { double h; uint32_t f, g; };
  std::vector<Link> links;
  const Vec3d c = rp.mass.centroid;
  for (size_t t = 0; t < hull.triangles.size(); ++t)
    for (size_t i = 0; i < 3; ++i) {
      const uint32_t u = hull.neighbours[t][i], f = tri_facet[t], g = tri_facet[u];
      if (f >= g) continue;  // each facet pair's edge once from the lower index; inner edges skipped
      const Vec3d& a = rp.hull_points[hull.triangles[t][i]];
      const Vec3d& b = rp.hull_points[hull.triangles[t][(i + 1) % 3]];
      links.push_back({roll_height(a, b, c, rp.facets[f].normal, rp.facets[g].normal, rp.poses[f].com_height,
                                   rp.poses[g].com_height), f, g});
    }
  std::stable_sort(links.begin(), links.end(), [](const Link& x, const Link& y) { return x.h < y.h; });
  const size_t n = rp.poses.size();
  UnionFind uf(n);
  std::vector<std::vector<uint32_t>> pending(n);  // stable poses of a component without a barrier yet
  double top = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (rp.poses[i].margin > 0) pending[i].push_back(i);
    top = std::max(top, rp.poses[i].com_height);
  }
  std::vector<char> has_stable(n, 0);
  for (uint32_t i = 0; i < n; ++i) has_stable[i] = rp.poses[i].margin > 0;
  for (const Link& l : links) {
    uint32_t x = uf.find(l.f), y = uf.find(l.g);
    if (x == y) continue;
    if (has_stable[x] && has_stable[y])
      for (uint32_t r : {x, y}) {
        for (uint32_t p : pending[r]) rp.poses[p].barrier = l.h - rp.poses[p].com_height;
        pending[r].clear();
      }
    if (pending[x].size() < pending[y].size()) std::swap(x, y);
    pending[x].insert(pending[x].end(), pending[y].begin(), pending[y].end());
    pending[y].clear();
    has_stable[x] = has_stable[x] || has_stable[y];
    uf.parent[y] = x;
  }
  for (const auto& list : pending)  // the only stable pose: every roll comes back
    for (uint32_t p : list) rp.poses[p].barrier = top - rp.poses[p].com_height;
  for (RestingPose& p : rp.poses) {
    const double h = std::max(p.com_height, 1e-12);
    p.tip_angle_deg = p.margin > 0 ? rad_to_deg(std::acos(std::clamp(h / (h + std::max(0.0, p.barrier)), -1.0, 1.0)))
                                   : rad_to_deg(std::atan2(p.margin, h));
  }
}

}  // namespace

RestingPoses resting_poses(const TriangleMesh& mesh, double flat_tol_mm) {
  RestingPoses rp;
  if (mesh.vertices.empty()) return rp;
  rp.origin = mesh.bbox().center();
  rp.hull_points.reserve(mesh.vertices.size());
  for (const Vec3d& v : mesh.vertices) rp.hull_points.push_back(v - rp.origin);
  rp.mass = solid_mass_properties(mesh);
  rp.mass.centroid = rp.mass.centroid - rp.origin;
  const ConvexHull hull = convex_hull(rp.hull_points);
  std::vector<uint32_t> tri_facet;
  rp.facets = hull_facets(rp.hull_points, hull, flat_tol_mm, &tri_facet);
  const Vec3d c = rp.mass.centroid;
  for (uint32_t i = 0; i < rp.facets.size(); ++i) {
    const HullFacet& f = rp.facets[i];
    RestingPose p;
    p.up = f.normal * -1.0;
    p.facet = i;
    p.facet_area = f.area;
    p.com_height = f.offset - dot(f.normal, c);
    const Vec3d proj = c + f.normal * p.com_height;  // the CoM dropped onto the facet's plane
    p.margin = f.points.size() >= 3 ? polygon_margin(rp.hull_points, f, proj) : -1;
    p.margin_fraction = f.area > 0 ? p.margin / std::sqrt(f.area) : -1;
    rp.largest_facet_area = std::max(rp.largest_facet_area, f.area);
    rp.poses.push_back(p);
  }
  set_barriers(hull, tri_facet, rp);
  return rp;
}

std::optional<size_t> snap_to_resting_pose(const RestingPoses& rp, const Vec3d& up, double max_deg) {
  const Vec3d d = normalized(up);
  std::optional<size_t> best;
  double best_cos = std::cos(deg_to_rad(max_deg));
  for (size_t i = 0; i < rp.poses.size(); ++i) {
    if (rp.poses[i].margin < 0) continue;
    const double c = dot(rp.poses[i].up, d);
    if (c >= best_cos) best_cos = c, best = i;
  }
  return best;
}

}  // namespace curvy
