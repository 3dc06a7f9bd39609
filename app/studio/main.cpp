// curvy-studio: the interactive support design tool (README "Curvy Studio").
#include <CLI/CLI.hpp>

#include <malloc.h>

#include <cstdio>

#include "app.hpp"
#include "curvy/core/atomic_file.hpp"

int main(int argc, char** argv) {
  curvy::studio::StudioOptions opt;
  std::string model, script;
  CLI::App cli("Curvy Studio: paint the quality you want, see the supports, export G-code.", "curvy-studio");
  cli.add_option("model", model, "model (STL, OBJ, PLY, 3MF) or project (.json) to open");
  cli.add_option("--script", script, "run the UI actions of this JSON file, then exit (0 when all succeed)");
  cli.add_option("--set", opt.overrides, "set one key: section.key=value (repeatable), as in curvy slice");
  std::string size;
  cli.add_option("--size", size, "window size in pixels: WIDTH:HEIGHT (e.g. 1280:800), or WIDTH for 16:10")
      ->check([](const std::string& v) -> std::string {
        int w = 0, h = 0;
        char extra = 0;
        const int n = std::sscanf(v.c_str(), "%d%*[:xX]%d%c", &w, &h, &extra);
        const bool ok = (n == 1 && v.find_first_not_of("0123456789") == std::string::npos) || n == 2;
        if (!ok) return "expected WIDTH:HEIGHT (e.g. 1280:800) or WIDTH";
        if (w < curvy::studio::App::kMinWidth || w > 8192 ||
            (n == 2 && (h < curvy::studio::App::kMinHeight || h > 8192)))
          return "width " + std::to_string(curvy::studio::App::kMinWidth) + "..8192, height " +
                 std::to_string(curvy::studio::App::kMinHeight) + "..8192 pixels (the panel and the view must fit)";
        return "";
      });
  CLI11_PARSE(cli, argc, argv);
  opt.model = model;
  opt.script = script;
  if (!size.empty()) {
    int w = 0, h = 0;
    opt.width = std::sscanf(size.c_str(), "%d%*[:xX]%d", &w, &h) >= 1 ? w : opt.width;
    opt.height = h > 0 ? h : opt.width * 10 / 16;
  }
  // Mesa's software rasteriser (llvmpipe) allocates and frees its vertex buffers
  // on every draw; with glibc's default trim threshold each frame hands those pages
  // back to the kernel and faults them in again, which doubled the frame time on
  // the bunny. Keep freed memory in the process instead, and grow the heap in big
  // steps, as the CLI does for the pipeline's buffers (the same Session runs here).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  curvy::install_signal_cleanup();
  curvy::studio::App app;
  return app.run(opt);
}
