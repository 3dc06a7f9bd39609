#include "curvy/quality/detail/planar_region.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "curvy/core/assert.hpp"

namespace curvy::detail {

namespace {

/// The region's plane from running sums: the vector area (twice the area times the normal,
/// exact for any triangulation of a flat polygon, slivers included) and the area-weighted centroid.
struct PlaneFit {
  Vec3d vector_area{0, 0, 0}, weighted_centroid{0, 0, 0};
  double area = 0;
  Vec3d point{0, 0, 0};  ///< a point of the plane while the area is still 0
  void add(const TriangleMesh& m, uint32_t f) {
    const Face& t = m.faces[f];
    const Vec3d a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Vec3d cr = cross(b - a, c - a);
    const double ar = 0.5 * norm(cr);
    vector_area = vector_area + cr;
    weighted_centroid = weighted_centroid + (a + b + c) * (ar / 3.0);
    area += ar;
    if (area == 0) point = a;
  }
  Vec3d normal() const { return normalized(vector_area); }
  Vec3d centroid() const { return area > 0 ? weighted_centroid / area : point; }
};

}  // namespace

std::vector<uint32_t> planar_region(const TriangleMesh& mesh, const MeshTopology& topo, uint32_t seed,
                                    const PlanarRegionOptions& opt) {
  CURVY_ASSERT(seed < mesh.faces.size(), "the seed is a face of the mesh");
  const double tol = opt.max_dist_rel * std::max(mesh.bbox().diagonal(), 1e-12);
  const double max_angle = deg_to_rad(std::clamp(opt.max_angle_deg, 0.0, 90.0));
  PlaneFit fit;
  fit.add(mesh, seed);
  // A face joins when every corner is within `tol` of the region's plane and, if it is
  // large enough for its normal to mean something, that normal agrees: corners `tol` off
  // the plane tilt a face of height h by up to atan(2 tol / h), so that much is allowed
  // beyond max_angle (a sliver is judged by its corners alone).
  auto joins = [&](uint32_t g) {
    const Vec3d n = fit.normal(), c = fit.centroid();
    const Face& t = mesh.faces[g];
    for (uint32_t v : t)
      if (std::abs(dot(mesh.vertices[v] - c, n)) > tol) return false;
    const Vec3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], d = mesh.vertices[t[2]];
    const Vec3d cr = cross(b - a, d - a);
    const double twice_area = norm(cr);
    const double longest = std::max({norm(b - a), norm(d - b), norm(a - d)});
    if (twice_area <= 0 || longest <= 0) return true;
    const double height = twice_area / longest;
    const double allowed = max_angle + std::atan(2 * tol / height);
    return allowed >= kPi / 2 ? dot(cr, n) >= 0 : dot(cr / twice_area, n) >= std::cos(allowed);
  };
  std::vector<char> state(mesh.faces.size(), 0);  // 1: in the region, 2: refused so far
  std::vector<uint32_t> region{seed}, refused;
  std::deque<uint32_t> queue{seed};
  state[seed] = 1;
  // Breadth first, so the plane is refitted from a region growing evenly around the seed;
  // faces refused while the fit was young get another look once it has grown.
  for (int round = 0; round < 4; ++round) {
    while (!queue.empty()) {
      const uint32_t f = queue.front();
      queue.pop_front();
      topo.for_each_adjacent_face(f, [&](uint32_t g) {
        if (state[g] == 1) return;
        if (!joins(g)) {
          if (state[g] == 0) refused.push_back(g);
          state[g] = 2;
          return;
        }
        state[g] = 1;
        fit.add(mesh, g);
        region.push_back(g);
        queue.push_back(g);
      });
    }
    const size_t before = region.size();
    std::vector<uint32_t> still;
    for (uint32_t g : refused) {
      if (state[g] == 1) continue;
      if (joins(g)) {
        state[g] = 1;
        fit.add(mesh, g);
        region.push_back(g);
        queue.push_back(g);
      } else {
        still.push_back(g);
      }
    }
    refused.swap(still);
    if (region.size() == before) break;
  }
  std::sort(region.begin(), region.end());
  return region;
}

}  // namespace curvy::detail
