// Times saliency (paper Sec. 3.2) and build orientation (Sec. 3.3, every
// method) on the bunny, the armadillo and the umbrella. Plain timer; prints
// one line per model and method. Usage: bench_orient_saliency [MODELS_DIR]
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <string>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/saliency/saliency.hpp"

int main(int argc, char** argv) {
  using namespace curvy;
  const std::filesystem::path dir = argc > 1 ? argv[1] : CURVY_BENCH_MODELS_DIR;
  struct Case {
    const char* file;
    double scale;
    UpAxis up;
  };
  const Case cases[] = {{"bunny.obj", 40, UpAxis::Y}, {"armadillo.obj", 70, UpAxis::Y}, {"umbrella.stl", 1, UpAxis::Z}};
  auto now = [] { return std::chrono::steady_clock::now(); };
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  for (const Case& c : cases) {
    TriangleMesh m = load_mesh(dir / c.file);
    validate_and_repair(m, c.file);
    PlacementOptions po;
    po.scale = c.scale;
    po.up = c.up;
    po.bed_x_mm = po.bed_y_mm = po.max_z_mm = 1e6;
    place_on_bed(m, po);
    // CPU time (all threads) next to wall time: on a shared machine the wall
    // clock includes waiting for the cores.
    const std::clock_t c0 = std::clock();
    const auto t0 = now();
    const auto sal = mesh_saliency(m);
    const auto t1 = now();
    std::printf("%-14s %7zu vertices %7zu faces  saliency %.3f s wall, %.3f s CPU\n", c.file, m.vertices.size(),
                m.faces.size(), secs(t0, t1), double(std::clock() - c0) / CLOCKS_PER_SEC);
    for (double omega : {0.0, 1.0})
      for (OrientMethod method : {OrientMethod::Anneal, OrientMethod::Global}) {
        OrientOptions o;
        o.omega = omega;
        o.method = method;
        const std::clock_t oc = std::clock();
        const OrientResult r = optimize_orientation(m, sal, o);
        const double cpu = double(std::clock() - oc) / CLOCKS_PER_SEC;
        std::printf("  omega %.0f %-7s cost %.6f (initial %.6f)  alpha %7.2f beta %7.2f  %5zu evals  %.3f s wall, "
                    "%.3f s CPU (%.0f us CPU/eval)\n",
                    omega, r.method.c_str(), r.cost, r.cost_initial, rad_to_deg(r.alpha), rad_to_deg(r.beta),
                    r.evaluations, r.seconds, cpu, 1e6 * cpu / double(r.evaluations));
      }
  }
  return 0;
}
