#pragma once
// Helpers for the support tests: constructed meshes, slicing with the default
// schedule, projections and area measures.
#include <vector>

#include "curvy/geometry/polygon.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/slicing/slicer.hpp"
#include "curvy/support/support_regions.hpp"

namespace curvy::support_test {

/// A convex polygon given counter-clockwise in the (x, z) plane, extruded from y0 to y1 (outward normals).
inline TriangleMesh extrude_xz(const std::vector<Vec2d>& xz, double y0, double y1) {
  TriangleMesh m;
  const auto n = static_cast<uint32_t>(xz.size());
  for (const auto& p : xz) m.vertices.push_back({p.x, y0, p.y});
  for (const auto& p : xz) m.vertices.push_back({p.x, y1, p.y});
  for (uint32_t i = 1; i + 1 < n; ++i) {
    m.faces.push_back({0, i, i + 1});              // y0 cap, normal -y
    m.faces.push_back({n, n + i + 1, n + i});      // y1 cap, normal +y
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t a = i, b = (i + 1) % n, c = n + b, d = n + a;
    m.faces.push_back({a, c, b});
    m.faces.push_back({a, d, c});
  }
  return m;
}

/// A 10 mm wide block on the bed, `height` tall, whose +x side is a flat face
/// tilted alpha_deg from horizontal that overhangs (faces down and out).
inline TriangleMesh overhanging_wedge(double alpha_deg, double height = 5) {
  const double run = height / std::tan(deg_to_rad(alpha_deg));
  return extrude_xz({{0, 0}, {10, 0}, {10 + run, height}, {0, height}}, 0, 10);
}

inline std::vector<SliceLayer> slice(const TriangleMesh& m) { return slice_mesh(m, SliceOptions{}).layers; }

/// Union of S over all layers (the support's footprint seen from above).
inline geo::ExPolygons footprint(const SupportResult& r) {
  // Union layer by layer keeps holes right (a ring soup under non-zero would not).
  geo::ExPolygons acc;
  for (const auto& l : r.layers)
    if (!l.S.empty()) acc = acc.empty() ? l.S : geo::union_ex(acc, l.S);
  return acc;
}

/// Projection onto z = 0 of the faces flagged by the face rule (mesh/overhang.hpp).
geo::ExPolygons flagged_face_projection(const TriangleMesh& m, double phi_t_deg);

/// Area of the symmetric difference of a and b (mm^2).
inline double xor_area(const geo::ExPolygons& a, const geo::ExPolygons& b) {
  return geo::area_mm2(geo::difference_ex(a, b)) + geo::area_mm2(geo::difference_ex(b, a));
}

/// How far support comes into the object's keep-out zones, the worst layer's
/// area (mm^2) of each: S^i within xy_gap_overhang of the slice O_i (anywhere);
/// S^i within xy_gap of O_i yet farther than 2 xy_gap from the overhang right
/// above (O_{i+1} .. O_{i+1+g} beyond O_i: a wall near it is within xy_gap of
/// it, a support point near that wall within xy_gap more); S^i inside the
/// object's slices of the top-gap layers. All three should be ~0. O_i is what
/// the object prints of slice i (printed_islands with o.min_printed_width_mm).
struct GapViolations {
  double near_overhang = 0;  ///< closer than xy_gap_overhang anywhere
  double away = 0;           ///< closer than xy_gap away from overhangs
  double top_gap = 0;        ///< inside O_{i+1} .. O_{i+g}
};
GapViolations gap_violations(const SupportResult& r, const std::vector<SliceLayer>& L, const SupportOptions& o);

}  // namespace curvy::support_test
