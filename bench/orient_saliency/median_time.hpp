#pragma once
// Median wall and CPU time of repeated calls, for the saliency and orientation benchmarks.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace curvy::bench {

struct Timing {
  double wall = 0, cpu = 0;
};

/// Median wall and CPU time of `runs` calls of fn (each median on its own; CPU time is
/// that of all threads of the process).
template <class Fn>
Timing median_time(int runs, Fn&& fn) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace curvy::bench
