// Per-stage timings of the slicing pipeline (load, validate, place, slice,
// toolpaths, G-code) on shared models: median of N runs, wall seconds.
//   build/bin/bench_stages [RUNS] [MODEL:SCALE:UP ...]
// Default: 5 runs of bunny.obj:40:y, umbrella.stl:1:z, armadillo.obj:70:y.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "curvy/pipeline/slice_job.hpp"
#include "curvy/settings/schema.hpp"

#ifndef CURVY_SHARED_MODELS_DIR
#define CURVY_SHARED_MODELS_DIR "../shared/models"
#endif

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::vector<std::string> specs;
  for (int i = 2; i < argc; ++i) specs.emplace_back(argv[i]);
  if (specs.empty()) specs = {"bunny.obj:40:y", "umbrella.stl:1:z", "armadillo.obj:70:y"};
  const fs::path out = fs::temp_directory_path() / "curvy-bench-stages.gcode";
  std::printf("| model | faces | layers | load | validate | slice | toolpaths | gcode | total (s, median of %d) |\n", runs);
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& spec : specs) {
    std::stringstream ss(spec);
    std::string file, scale = "1", up = "z";
    std::getline(ss, file, ':');
    std::getline(ss, scale, ':');
    std::getline(ss, up, ':');
    curvy::Settings s;
    s.model.scale = std::stod(scale);
    curvy::apply_setting(s, "model.up", up);
    std::map<std::string, std::vector<double>> t;
    curvy::SliceJobResult last;
    try {
      for (int r = 0; r < runs; ++r) {
        last = curvy::run_slice_job(fs::path(CURVY_SHARED_MODELS_DIR) / file, s, out);
        for (const auto& [name, secs] : last.timings.stages) t[name].push_back(secs);
        t["total"].push_back(last.timings.total());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
      return 1;
    }
    auto med = [&](const std::string& k) {
      auto v = t[k];
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("| %s | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", file.c_str(), last.input_faces,
                last.gcode.layers, med("load"), med("validate"), med("slice"), med("toolpaths"), med("gcode"),
                med("total"));
  }
  fs::remove(out);
  return 0;
}
