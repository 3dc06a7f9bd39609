// Times saliency (paper Sec. 3.2) and build orientation (Sec. 3.3, every
// method) on the bunny, the armadillo and the umbrella. Plain timer; prints
// one line per model and method, the median of RUNS runs (wall and CPU: on a
// shared machine the wall clock includes waiting for the cores).
// Usage: bench_orient_saliency [MODELS_DIR] [RUNS=3]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "median_time.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/saliency/saliency.hpp"

using curvy::bench::median_time;
using curvy::bench::Timing;

int main(int argc, char** argv) {
  using namespace curvy;
  const std::filesystem::path dir = argc > 1 ? argv[1] : CURVY_BENCH_MODELS_DIR;
  const int runs = std::max(1, argc > 2 ? std::atoi(argv[2]) : 3);
  struct Case {
    const char* file;
    double scale;
    UpAxis up;
  };
  const Case cases[] = {{"bunny.obj", 40, UpAxis::Y}, {"armadillo.obj", 70, UpAxis::Y}, {"umbrella.stl", 1, UpAxis::Z}};
  for (const Case& c : cases) {
    TriangleMesh m = load_mesh(dir / c.file);
    validate_and_repair(m, c.file);
    PlacementOptions po;
    po.scale = c.scale;
    po.up = c.up;
    po.bed_x_mm = po.bed_y_mm = po.max_z_mm = 1e6;
    place_on_bed(m, po);
    std::vector<float> sal;
    const Timing ts = median_time(runs, [&] { sal = mesh_saliency(m); });
    std::printf("%-14s %7zu vertices %7zu faces  saliency %.3f s wall, %.3f s CPU (median of %d)\n", c.file,
                m.vertices.size(), m.faces.size(), ts.wall, ts.cpu, runs);
    for (double omega : {0.0, 1.0})
      for (OrientMethod method : {OrientMethod::Anneal, OrientMethod::Global}) {
        OrientOptions o;
        o.omega = omega;
        o.method = method;
        OrientResult r;
        const Timing t = median_time(runs, [&] { r = optimize_orientation(m, sal, o); });
        std::printf("  omega %.0f %-7s cost %.6f (initial %.6f)  alpha %7.2f beta %7.2f  %5zu evals  %.3f s wall, "
                    "%.3f s CPU (%.0f us CPU/eval)\n",
                    omega, r.method.c_str(), r.cost, r.cost_initial, rad_to_deg(r.alpha), rad_to_deg(r.beta),
                    r.evaluations, t.wall, t.cpu, 1e6 * t.cpu / double(r.evaluations));
      }
  }
  return 0;
}
