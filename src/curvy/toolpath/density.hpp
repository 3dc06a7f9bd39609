#pragma once
// Q^i and D^i of the paper (Ulu et al., arXiv:2102.10013, Sec. 3.4 "Generating Streamlines"):
// "taking a slab of Q between the layers i and i+1, and projecting the
// per-vertex quality values on the surface of this slab onto the ith layer"
// gives samples on the perimeter and inside of T^{i+1}; "the density field
// corresponds to the linear interpolation of the quality samples".
//
// Our reading, written down:
// - The slab of support layer i runs from its top (print_z_i) to the top of the
//   object layer it carries (T^{i+1}, the first layer above the top gap), so the
//   surface the support touches is in it, also with a Z gap.
// - Only faces that face down or sideways (n_z <= 0.1 |n|) count: an upward face
//   in the slab is the top of something below, never supported by this layer.
// - Each face is clipped to the slab and its projection rasterised with its Q
//   interpolated linearly (barycentric) across it. That is the exact linear
//   interpolation of the surface's own samples, with no triangulation of
//   scattered points; a coarse CAD face with three vertices is still one
//   linearly interpolated piece, not three samples. Where projections overlap,
//   the highest Q wins (the denser support is the safe side).
// - Beyond the samples (the parts of S^i under no sampled surface, i.e. C^i and
//   the rim of E^i outside T^{i+1}) D takes the value of the nearest sample:
//   nearest-neighbour extension. It keeps a dense patch dense right up to the
//   support's edge and never invents a value between two far samples.
#include <array>
#include <cstdint>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/geometry/raster_grid.hpp"

namespace curvy {

/// Faces of a mesh bucketed by the z-slabs they meet, for D^i of many layers. It keeps its
/// own copy of the down/side faces it samples (corners and Q), so it outlives its inputs.
class QualitySlabs {
 public:
  /// slabs[k] = {z_lo, z_hi}, bottom up (sorted by z_lo: an internal error otherwise); faces
  /// are listed per slab they touch (down/side faces only).
  QualitySlabs(const TriangleMesh& mesh, const std::vector<float>& quality,
               const std::vector<std::pair<double, double>>& slabs);
  /// A sampled corner: position and Q (clamped to [0, 1]).
  struct Corner {
    Vec3d p;
    float q = 0.f;
  };

  /// D over grid `g` for slab k: Q of the sampled surface where there is one,
  /// the nearest sample's elsewhere; all zero when the slab holds no face.
  /// `sampled` (optional) receives 1 for the cells covered by the slab's surface (none for a
  /// uniform Q, whose faces are not kept).
  std::vector<float> density(size_t k, const geo::RasterGrid& g, std::vector<uint8_t>* sampled = nullptr) const;
  size_t faces_in(size_t k) const { return faces_[k].size(); }  ///< 0 for a uniform Q
  /// Every vertex has the same Q (D is that value in every slab, with or without faces).
  bool uniform() const { return uniform_; }
  /// Per slab, 1 when one of its faces has `face_marked[f]` set: the slabs whose D a
  /// change of Q on those faces can change (for incremental regeneration; a uniform Q keeps
  /// no faces: every slab's D changes with it).
  std::vector<uint8_t> slabs_with_faces(const std::vector<uint8_t>& face_marked) const;

 private:
  std::vector<std::array<Corner, 3>> tris_;  ///< the down/side faces, in mesh order
  std::vector<uint32_t> tri_face_;           ///< per tris_ entry: its face in the mesh
  std::vector<std::pair<double, double>> slabs_;
  std::vector<std::vector<uint32_t>> faces_;  ///< per slab: indices into tris_
  bool uniform_ = false;      ///< every vertex has the same Q: D is that value everywhere
  float uniform_value_ = 0.f;
};

}  // namespace curvy
