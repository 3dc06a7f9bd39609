#pragma once
// Ray casting against a triangle mesh through a bounding volume hierarchy, for
// picking on the model (the Studio's brush and lay-flat need the face under the
// cursor; the brush's dab asks it which faces lie near the brush). Binned-free median split on the longest axis of the centroids' box,
// leaves of up to 4 triangles; Möller–Trumbore for the triangle test. The mesh
// must outlive the caster and not change (rebuild after an edit).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

struct RayHit {
  uint32_t face = 0;
  double t = 0;       ///< distance along the (unit) direction
  double u = 0, v = 0;  ///< barycentrics of vertices 1 and 2 of the face
  Vec3d point;
};

class RayCaster {
 public:
  explicit RayCaster(const TriangleMesh& mesh);
  /// The nearest hit with t in (t_min, t_max] of the ray origin + t·dir
  /// (dir need not be unit; t is then in its units). Both sides of a face count.
  std::optional<RayHit> cast(const Vec3d& origin, const Vec3d& dir, double t_max = 1e300,
                             double t_min = 0) const;
  size_t node_count() const { return nodes_.size(); }
  /// Appends to `out` the faces of every leaf whose box passes `box_test(lo, hi)` (a
  /// conservative overlap test of the caller's region): a superset of the faces meeting
  /// the region, in no particular order. For range queries (the brush's dab).
  void faces_in(const std::function<bool(const Vec3d& lo, const Vec3d& hi)>& box_test,
                std::vector<uint32_t>& out) const;

 private:
  struct Node {
    Vec3d lo, hi;
    uint32_t first = 0, count = 0;  ///< leaf: faces order_[first, first + count)
    uint32_t right = 0;             ///< inner: left child is this + 1
  };
  uint32_t build(uint32_t first, uint32_t count);
  const TriangleMesh& mesh_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;
  std::vector<Vec3d> centroid_;
};

}  // namespace curvy
