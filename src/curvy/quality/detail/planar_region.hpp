#pragma once
// The planar face a seed triangle belongs to, by region growing with a refitted plane.
// A flat roof of a CAD export is often a strip or fan of long thin triangles whose
// normals carry the coordinates' rounding (a 0.04 mm sliver whose corners are 0.5 um off
// the plane tilts by 1.4 deg), so comparing normals alone stops at the seed. Here a face
// joins when its corners lie within a distance of the region's plane (its vector-area
// normal through its area-weighted centroid, refitted as it grows), and its normal agrees
// within a small angle plus what that distance allows across the face's height; a thin
// face is judged by position, a large one by its normal too.
#include <cstdint>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/mesh/topology.hpp"

namespace curvy::detail {

/// The tolerances of a planar face (relative to the model's size, as mesh tolerances are).
struct PlanarRegionOptions {
  double max_angle_deg = 0.5;    ///< normals of faces large enough to have a meaningful one
  double max_dist_rel = 1e-4;    ///< corners off the region's plane, times the bbox diagonal
};

/// The faces of the planar region grown from `seed` over edge-adjacent faces, ascending.
std::vector<uint32_t> planar_region(const TriangleMesh& mesh, const MeshTopology& topo, uint32_t seed,
                                    const PlanarRegionOptions& opt = {});

}  // namespace curvy::detail
