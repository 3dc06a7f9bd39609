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
  cli.add_option("--size", opt.width, "window width in pixels")->check(CLI::Range(320, 8192));
  CLI11_PARSE(cli, argc, argv);
  opt.model = model;
  opt.script = script;
  opt.height = opt.width * 10 / 16;
  // Mesa's software rasteriser (llvmpipe) allocates and frees its vertex buffers
  // on every draw; with glibc's default trim threshold each frame hands those pages
  // back to the kernel and faults them in again, which doubled the frame time on
  // the bunny. Keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  curvy::install_signal_cleanup();
  curvy::studio::App app;
  return app.run(opt);
}
