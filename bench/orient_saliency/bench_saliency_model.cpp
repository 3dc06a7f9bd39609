// Saliency (paper Sec. 3.2) on one model file: the bounded method (what Auto
// runs) against the methods of before (exact sums where they visit <= 2000
// vertices per vertex, else the per-vertex proxy) and, with --exact, the
// unbounded exact sums. Prints wall and CPU time (median of RUNS) and
// Spearman's rho of the bounded result against each reference. Bigger models
// with dense detail: bench_remesh (e.g. umbrella.stl to 225k faces).
//
//   bench_saliency_model MODEL [--runs N] [--exact] [--cell SIGMAS] [--target SIGMAS]
//     --cell, --target: the bounded method's proxy_cell_sigmas and target_cell_sigmas
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "median_time.hpp"
#include "curvy/core/rank_correlation.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/saliency/saliency.hpp"

namespace {

using namespace curvy;

using curvy::bench::median_time;
using curvy::bench::Timing;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_saliency_model MODEL [--runs N] [--exact] [--cell SIGMAS] [--target SIGMAS]\n");
    return 1;
  }
  int runs = 3;
  bool exact = false;
  SaliencyOptions opt;
  opt.method = SaliencyMethod::Bounded;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cell") == 0 && i + 1 < argc) opt.proxy_cell_sigmas = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--target") == 0 && i + 1 < argc) opt.target_cell_sigmas = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--exact") == 0) exact = true;
    else {
      std::fprintf(stderr, "bench_saliency_model: unknown argument %s\n", argv[i]);
      return 1;
    }
  }
  TriangleMesh m = load_mesh(argv[1]);
  validate_and_repair(m, argv[1]);
  const double neighbours = saliency_exact_neighbours(m);
  std::printf("%s: %zu faces, %zu vertices, exact sums visit ~%.0f vertices per vertex\n", argv[1], m.faces.size(),
              m.vertices.size(), neighbours);
  std::vector<float> bounded, before, reference;
  const Timing tb = median_time(runs, [&] { bounded = mesh_saliency(m, opt); });
  std::printf("  bounded          %.3f s wall, %.3f s CPU (median of %d); Auto takes %s\n", tb.wall, tb.cpu, runs,
              saliency_uses_proxy(m) ? "bounded" : "exact");
  // Auto of before: the proxy when the widest window's share of the surface
  // area held more than 2000 vertices (blind to a locally dense part).
  double area = 0;
  for (size_t f = 0; f < m.faces.size(); ++f) area += m.face_area(f);
  const double radius = 2 * 2 * 6 * 0.003 * m.bbox().diagonal();
  const double by_area = area > 0 ? double(m.vertices.size()) * std::min(1.0, kPi * radius * radius / area) : 0;
  SaliencyOptions old;
  old.method = by_area > 2000 ? SaliencyMethod::Proxy : SaliencyMethod::Exact;
  const Timing to = median_time(runs, [&] { before = mesh_saliency(m, old); });
  std::printf("  before (%s)  %.3f s wall, %.3f s CPU; rho(bounded, before) = %.4f\n",
              old.method == SaliencyMethod::Proxy ? "proxy" : "exact", to.wall, to.cpu, spearman_rho(bounded, before));
  if (exact) {
    // The exact sums take long on dense meshes: kept beside the model (MODEL.exact) for the next run.
    const std::string cache = std::string(argv[1]) + ".exact";
    Timing te;
    if (std::FILE* f = std::fopen(cache.c_str(), "rb")) {
      reference.resize(m.vertices.size());
      const size_t got = std::fread(reference.data(), sizeof(float), reference.size(), f);
      std::fclose(f);
      if (got != reference.size()) reference.clear();
    }
    if (reference.empty()) {
      SaliencyOptions e;
      e.method = SaliencyMethod::Exact;
      te = median_time(1, [&] { reference = mesh_saliency(m, e); });
      if (std::FILE* f = std::fopen(cache.c_str(), "wb")) {
        std::fwrite(reference.data(), sizeof(float), reference.size(), f);
        std::fclose(f);
      }
    }
    std::printf("  exact            %.3f s wall, %.3f s CPU%s; rho(bounded, exact) = %.4f, rho(before, exact) = %.4f\n",
                te.wall, te.cpu, te.wall == 0 ? " (kept from a run before)" : "", spearman_rho(bounded, reference),
                spearman_rho(before, reference));
  }
  return 0;
}
