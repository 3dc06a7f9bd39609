// `curvy analyze` on one dense layer (issue 9): support lines under an object
// layer, each line cut into many short segments, so the segment count grows
// while the geometry stays. The figures' time should grow near-linearly with the
// segment count. Plain timer, one run per size (wall seconds).
// Usage: bench_analyze_dense [SEGMENTS_PER_LAYER ...] [--random]
//   --random: straight lines at random angles across a 100 mm square instead.
//        bench_analyze_dense --write-dense SEGMENTS FILE        the dense two-layer G-code, for `curvy analyze`
//        bench_analyze_dense --write-tiny-layers LAYERS FILE    LAYERS layers of 0.2 mm, each a 2 mm support
//          line under a 1 mm object square (4 + 1 moves): the many-layers case (bench/analyze/run)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "curvy/analysis/support_analysis.hpp"

namespace {

void add(std::string& s, const char* fmt, double a, double b, double c = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  s += buf;
}

/// Lines from (x0, y0) to (x1, y1) as `pieces` extruding moves.
void line(std::string& s, double x0, double y0, double x1, double y1, int pieces) {
  add(s, "G0 X%.5f Y%.5f\n", x0, y0);
  for (int k = 1; k <= pieces; ++k) {
    const double t = double(k) / pieces;
    add(s, "G1 X%.5f Y%.5f E%.5f\n", x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, 0.01);
  }
}

/// Two layers, support then object, `segments` moves each.
std::string dense_gcode(size_t segments, bool random) {
  std::string s = "; dense layer bench\nG21\nG90\nM83\n";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 100);
  for (int layer = 0; layer < 2; ++layer) {
    add(s, ";LAYER_CHANGE\n;Z:%.2f\n;HEIGHT:0.2\nG1 Z%.2f\n", 0.2 * (layer + 1), 0.2 * (layer + 1));
    s += layer == 0 ? ";TYPE:Support material\n;WIDTH:0.4\n" : ";TYPE:Internal infill\n;WIDTH:0.45\n";
    if (random) {
      const int lines = int(std::max<size_t>(1, segments / 20));
      for (int i = 0; i < lines; ++i) line(s, u(rng), u(rng), u(rng), u(rng), 20);
    } else {
      // 50 lines 2 mm apart over 100 mm (support along y, object along x).
      const int pieces = int(std::max<size_t>(1, segments / 50));
      for (int i = 0; i < 50; ++i) {
        const double c = 1 + 2.0 * i;
        if (layer == 0) line(s, c, 0, c, 100, pieces);
        else line(s, 0, c, 100, c, pieces);
      }
    }
  }
  return s;
}

/// `layers` tiny layers: even ones a support line, odd ones an object square on it.
void write_tiny_layers(size_t layers, const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (!f) {
    std::perror(path);
    std::exit(1);
  }
  std::fputs("; tiny layers bench\nG21\nG90\nM83\n", f);
  for (size_t l = 0; l < layers; ++l) {
    const double z = 0.2 * double(l + 1);
    std::fprintf(f, ";LAYER_CHANGE\n;Z:%.2f\n;HEIGHT:0.2\nG1 Z%.2f\n", z, z);
    if (l % 2 == 0) {
      std::fputs(";TYPE:Support material\n;WIDTH:0.4\nG0 X10 Y10.5\nG1 X12 Y10.5 E0.05\n", f);
    } else {
      std::fputs(";TYPE:External perimeter\n;WIDTH:0.45\nG0 X10.5 Y10\nG1 X11.5 Y10 E0.03\nG1 X11.5 Y11 E0.03\n"
                 "G1 X10.5 Y11 E0.03\nG1 X10.5 Y10 E0.03\n", f);
    }
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--write-tiny-layers") == 0) {
    write_tiny_layers(size_t(std::atof(argv[2])), argv[3]);
    return 0;
  }
  if (argc == 4 && std::strcmp(argv[1], "--write-dense") == 0) {
    const std::string text = dense_gcode(size_t(std::atof(argv[2])), false);
    std::FILE* f = std::fopen(argv[3], "w");
    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
      std::perror(argv[3]);
      return 1;
    }
    std::fclose(f);
    return 0;
  }
  std::vector<size_t> sizes;
  bool random = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--random") == 0) random = true;
    else sizes.push_back(size_t(std::atof(argv[i])));
  }
  if (sizes.empty()) sizes = {20000, 40000, 80000};
  for (size_t n : sizes) {
    const std::string text = dense_gcode(n, random);
    const auto t0 = std::chrono::steady_clock::now();
    const curvy::ParsedGcode g = curvy::parse_gcode_text(text);
    const auto t1 = std::chrono::steady_clock::now();
    const curvy::SupportAnalysis a = curvy::analyze_supports(g);
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("%s %8zu segments/layer  parse %.2f s  analyze %.2f s  (%zu crossings, %zu spacing samples)\n",
                random ? "random" : "lines ", n, std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count(), a.total.angles.count, a.total.spacing.count);
  }
  return 0;
}
