// Painting on coarse meshes (issue 8): strokes on a CAD model's faces, each
// refining the mesh under the brush's rim to radius / 3 (mesh/refine.hpp)
// before painting, as the Studio does. Per stroke (8 dabs a quarter radius
// apart, down a wall or across a face): faces added, refinement milliseconds
// (all dabs), milliseconds of the whole stroke (refine + topology + paint).
//   build/bin/bench_refine [MODEL] [RADIUS_MM] [STROKES]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/quality/quality_field.hpp"

#ifndef CURVY_SHARED_MODELS_DIR
#define CURVY_SHARED_MODELS_DIR "../shared/models"
#endif

using namespace curvy;

int main(int argc, char** argv) {
  const std::filesystem::path file =
      argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path(CURVY_SHARED_MODELS_DIR) / "castle.stl";
  const double radius = argc > 2 ? std::atof(argv[2]) : 3.0;
  const int strokes = argc > 3 ? std::atoi(argv[3]) : 10;
  TriangleMesh mesh = load_mesh(file);
  validate_and_repair(mesh, file.string());
  const size_t faces0 = mesh.faces.size();
  // Stroke starts: centres of the largest faces, in turn; each stroke runs along the face's longest edge.
  std::vector<size_t> order(mesh.faces.size());
  for (size_t f = 0; f < order.size(); ++f) order[f] = f;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return mesh.face_area(a) > mesh.face_area(b); });
  QualityField q(mesh);
  std::printf("%s: %zu faces, brush radius %.2f mm, refined to %.2f mm\n", file.filename().c_str(), faces0, radius,
              radius / 3);
  std::printf("stroke  faces_added  refine_ms  stroke_ms  mesh_faces\n");
  double total_ms = 0;
  for (int s = 0; s < strokes && size_t(s) < order.size(); ++s) {
    const Face& t = mesh.faces[order[size_t(s)]];
    const Vec3d c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    Vec3d dir = mesh.vertices[t[1]] - mesh.vertices[t[0]];
    for (int k = 1; k < 3; ++k)
      if (norm(mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]]) > norm(dir)) dir = mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]];
    dir = normalized(dir);
    const auto t0 = std::chrono::steady_clock::now();
    double refine_s = 0;
    size_t added = 0;
    q.begin_group("stroke");
    for (int d = 0; d < 8; ++d) {
      BrushStroke b;
      b.center = c + dir * (radius * 0.25 * (d - 3.5));
      b.radius = radius;
      b.refine_edge = radius / 3;
      q.brush(b);
      refine_s += q.last_refinement().seconds;
      added += q.last_refinement().faces_added;
    }
    q.end_group();
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total_ms += ms;
    std::printf("%6d  %11zu  %9.1f  %9.1f  %10zu\n", s + 1, added, 1e3 * refine_s, ms, q.mesh().faces.size());
  }
  const MeshTopology topo(q.mesh());
  std::printf("after %d strokes: %zu faces (+%zu), %zu boundary / %zu non-manifold edges, %.1f ms per stroke\n",
              strokes, q.mesh().faces.size(), q.mesh().faces.size() - faces0, topo.boundary_edge_count(),
              topo.non_manifold_edge_count(), total_ms / strokes);
  return topo.boundary_edge_count() == 0 && topo.non_manifold_edge_count() == 0 ? 0 : 1;
}
