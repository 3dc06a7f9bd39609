#include "curvy/mesh/mesh.hpp"

namespace curvy {

BBox3d TriangleMesh::bbox() const {
  BBox3d b;
  for (const auto& v : vertices) b.add(v);
  return b;
}

Vec3d TriangleMesh::face_normal(size_t f) const {
  const auto& t = faces[f];
  return cross(vertices[t[1]] - vertices[t[0]], vertices[t[2]] - vertices[t[0]]);
}

double TriangleMesh::face_area(size_t f) const { return 0.5 * norm(face_normal(f)); }

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : faces) v += dot(vertices[t[0]], cross(vertices[t[1]], vertices[t[2]]));
  return v / 6.0;
}

}  // namespace curvy
