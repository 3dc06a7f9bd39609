#pragma once
// Indexed triangle mesh: connectivity (faces) and geometry (vertices) kept
// apart from attached per-vertex data (quality), as in geometry-central.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy {

using Face = std::array<uint32_t, 3>;

/// A triangle soup made indexed. Units are the file's until placement scales them to mm.
struct TriangleMesh {
  std::vector<Vec3d> vertices;
  std::vector<Face> faces;
  /// Optional per-vertex quality in [0, 1] (PLY `quality`); empty when the file had none.
  std::vector<float> quality;

  BBox3d bbox() const;
  /// Unnormalised face normal (cross product of edges; length = 2 * area).
  Vec3d face_normal(size_t f) const;
  double face_area(size_t f) const;
  /// Signed volume (positive for outward-oriented closed meshes).
  double volume() const;
};

}  // namespace curvy
