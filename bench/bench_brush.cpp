// The cost of a paint stroke on a fine mesh (issue 8): strokes of 8 dabs a quarter
// radius apart over the model, as a drag in the Studio makes them, with the sphere
// and the circle brush (refining under the rim to radius / 3, as the Studio does).
// A dab asks the field's BVH for the faces near it (quality_field.hpp), so its cost
// follows what the brush touches, not the size of the mesh. Prints the median CPU
// milliseconds per dab of each brush (this thread's CPU time: robust on a busy machine).
//   build/bin/bench_brush [MODEL] [SCALE] [RADIUS_MM] [STROKES]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <vector>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/quality/quality_field.hpp"

#ifndef CURVY_SHARED_MODELS_DIR
#define CURVY_SHARED_MODELS_DIR "../shared/models"
#endif

using namespace curvy;

namespace {
double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path file =
      argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path(CURVY_SHARED_MODELS_DIR) / "bunny.obj";
  const double scale = argc > 2 ? std::atof(argv[2]) : 40.0;     // mm per file unit (the Studio's model.scale)
  const double radius_mm = argc > 3 ? std::atof(argv[3]) : 3.0;  // the Studio's default brush
  const int strokes = argc > 4 ? std::atoi(argv[4]) : 20;
  TriangleMesh mesh = load_mesh(file);
  validate_and_repair(mesh, file.string());
  const double r = radius_mm / scale;  // the field lives in the file's units
  std::printf("%s: %zu faces, %zu vertices, brush radius %.1f mm (x%.0f), %d strokes of 8 dabs\n",
              file.filename().c_str(), mesh.faces.size(), mesh.vertices.size(), radius_mm, scale, strokes);
  for (const BrushShape shape : {BrushShape::Sphere, BrushShape::Circle}) {
    QualityField q(mesh);
    std::vector<double> per_dab;
    size_t changed = 0;
    for (int s = 0; s < strokes; ++s) {
      // Start at a vertex spread over the model, run along a fixed direction.
      const Vec3d c = mesh.vertices[(size_t(s) * 104729) % mesh.vertices.size()];
      const Vec3d dir = normalized(Vec3d{1, 0.3, 0.2});
      q.begin_group("stroke");
      const double t0 = cpu_s();
      for (int d = 0; d < 8; ++d) {
        BrushStroke b;
        b.center = c + dir * (r * 0.25 * (d - 3.5));
        b.radius = r;
        b.refine_edge = r / 3;
        b.shape = shape;
        b.view_dir = normalized(Vec3d{-1, -0.2, -0.5});
        b.strength = 0.6;
        changed += q.brush(b);
      }
      per_dab.push_back(1e3 * (cpu_s() - t0) / 8);
      q.end_group();
    }
    std::sort(per_dab.begin(), per_dab.end());
    std::printf("%-6s: median %.3f ms per dab (min %.3f, max %.3f), %zu vertex changes\n",
                shape == BrushShape::Sphere ? "sphere" : "circle", per_dab[per_dab.size() / 2], per_dab.front(),
                per_dab.back(), changed);
  }
  return 0;
}
