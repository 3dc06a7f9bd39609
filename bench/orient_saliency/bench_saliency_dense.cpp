// Saliency (paper Sec. 3.2) on dense geodesic icospheres: the face counts of
// issue 9 (1M, 1.3M, 2M), where the exact Gaussian sums grow with density and
// the proxy (SaliencyMethod::Auto picks it) does not. Plain timer, one run each
// (wall and CPU). Usage: bench_saliency_dense [FACES_MILLIONS ...] [--exact | --proxy] [--cell SIGMAS]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <unordered_map>
#include <vector>

#include "curvy/saliency/saliency.hpp"

namespace {

using namespace curvy;

/// A geodesic sphere of radius 1: every icosahedron face cut into f^2
/// triangles (20 f^2 faces), vertices pushed onto the sphere and shared.
TriangleMesh geodesic_sphere(int f) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  const Vec3d ico[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  TriangleMesh m;
  std::unordered_map<uint64_t, uint32_t> index;
  auto vertex = [&](const Vec3d& p) {
    const Vec3d q = normalized(p);
    auto k = [](double x) { return uint64_t(std::llround((x + 1.5) * 1e6)); };
    const uint64_t key = (k(q.x) << 42) ^ (k(q.y) << 21) ^ k(q.z);
    auto [it, fresh] = index.try_emplace(key, uint32_t(m.vertices.size()));
    if (fresh) m.vertices.push_back(q);
    return it->second;
  };
  for (const auto& fc : faces) {
    const Vec3d a = ico[fc[0]], b = ico[fc[1]], c = ico[fc[2]];
    auto at = [&](int i, int j) { return vertex(a + (b - a) * (double(i) / f) + (c - a) * (double(j) / f)); };
    for (int i = 0; i < f; ++i)
      for (int j = 0; i + j < f; ++j) {
        m.faces.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < f) m.faces.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> millions;
  SaliencyOptions opt;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--exact") == 0) opt.method = SaliencyMethod::Exact;
    else if (std::strcmp(argv[i], "--proxy") == 0) opt.method = SaliencyMethod::Proxy;
    else if (std::strcmp(argv[i], "--cell") == 0 && i + 1 < argc) opt.proxy_cell_sigmas = std::atof(argv[++i]);
    else millions.push_back(std::atof(argv[i]));
  }
  if (millions.empty()) millions = {1.0, 1.31, 2.0};
  for (double mf : millions) {
    const int f = int(std::lround(std::sqrt(mf * 1e6 / 20)));
    const TriangleMesh m = geodesic_sphere(f);
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<float> s = mesh_saliency(m, opt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("icosphere %8zu faces %7zu vertices  saliency (%s) %.2f s wall, %.2f s CPU\n", m.faces.size(),
                m.vertices.size(), opt.method == SaliencyMethod::Exact ? "exact" : opt.method == SaliencyMethod::Proxy ? "proxy" : "auto", wall, cpu);
  }
  return 0;
}
