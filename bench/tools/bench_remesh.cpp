// Bigger test models made from the shared ones: every face longer than L is
// split by longest-edge bisection (mesh/refine.hpp: the surface, its area and
// volume do not change), L shrinking by a fifth each round until the mesh has
// FACES faces. Sparse parts are refined and dense detail stays as it is, so the
// result has more faces but the same shape (for the scale bench and saliency).
//
// With --region F only the faces whose centroid lies in the last F of the
// model's x extent are refined: a mesh with a locally dense part, like a
// real-world model with fine detail in one place.
//
//   bench_remesh IN OUT.stl FACES [--region F]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/refine.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/mesh/validate.hpp"

int main(int argc, char** argv) {
  using namespace curvy;
  const bool region = argc == 6 && std::string(argv[4]) == "--region";
  if (argc != 4 && !region) {
    std::fprintf(stderr, "usage: bench_remesh IN OUT.stl FACES [--region F]\n");
    return 1;
  }
  try {
    TriangleMesh m = load_mesh(argv[1]);
    validate_and_repair(m, argv[1]);
    const size_t faces = size_t(std::atof(argv[3]));
    double longest = 0;
    for (const Face& f : m.faces)
      for (size_t k = 0; k < 3; ++k) longest = std::max(longest, norm(m.vertices[f[k]] - m.vertices[f[(k + 1) % 3]]));
    const BBox3d box = m.bbox();
    const double x_from = region ? box.max.x - std::atof(argv[5]) * (box.max.x - box.min.x) : box.min.x - 1;
    auto selected = [&](uint32_t f) {
      const Face& t = m.faces[f];
      return (m.vertices[t[0]].x + m.vertices[t[1]].x + m.vertices[t[2]].x) / 3 >= x_from;
    };
    std::vector<uint32_t> opposite = opposite_sides(MeshTopology(m));
    for (double L = longest * 0.8; m.faces.size() < faces && L > 1e-9 * longest; L *= 0.8) {
      RefineOptions o;
      o.max_edge = L;
      o.max_new_faces = faces - m.faces.size();
      refine_faces(m, opposite, selected, o);
    }
    write_stl(m, argv[2]);
    std::printf("%s: %zu faces, %zu vertices\n", argv[2], m.faces.size(), m.vertices.size());
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_remesh: %s\n", e.what());
    return 1;
  }
  return 0;
}
