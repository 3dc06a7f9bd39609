// curvy slice MODEL -o OUT.gcode [--quality Q.ply]: the whole pipeline.
#include <cstdio>

#include "commands.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/pipeline/slice_job.hpp"

namespace curvy::cli {

namespace {
struct SliceArgs {
  std::string model, quality, out, stats;
  bool quiet = false;
  SettingsArgs settings;
};

int run_slice(const SliceArgs& a) {
  const Settings s = build_settings(a.settings);
  const SliceJobResult r = run_slice_job(SliceJobInput{a.model, a.quality}, s, a.out, make_progress(a.quiet));
  if (!a.quiet)
    for (const auto& m : r.messages) std::fprintf(stderr, "curvy: %s\n", m.c_str());
  if (!a.stats.empty()) {
    const std::string json = slice_stats_json(r);
    write_file_atomically(a.stats, [&](std::ostream& o) { o << json << "\n"; });
  }
  if (!a.quiet) {
    std::printf("%s: %zu layers, %.1f x %.1f x %.1f mm\n", a.out.c_str(), r.gcode.layers, r.placement.size_mm.x,
                r.placement.size_mm.y, r.placement.size_mm.z);
    std::printf("  filament %.2f m (%.2f cm3, %.1f g), estimated time %s\n", r.gcode.filament_mm / 1000,
                r.gcode.filament_cm3, r.gcode.filament_g, fmt_time(r.gcode.print_time_s).c_str());
    std::printf("  sliced in %.2f s (", r.timings.total());
    for (size_t i = 0; i < r.timings.stages.size(); ++i)
      std::printf("%s%s %.2f", i ? ", " : "", r.timings.stages[i].first.c_str(), r.timings.stages[i].second);
    std::printf(")\n");
  }
  return 0;
}
}  // namespace

Command add_slice_command(CLI::App& app) {
  auto a = std::make_shared<SliceArgs>();
  auto* cmd = app.add_subcommand("slice", "slice a mesh (STL, OBJ, PLY, 3MF) into G-code");
  cmd->add_option("model", a->model, "mesh file")->required();
  cmd->add_option("-o,--output", a->out, "G-code file to write (written atomically)")->required();
  cmd->add_option("--quality", a->quality,
                  "PLY with per-vertex quality for MODEL (from 'curvy saliency' or the editor), in MODEL's own "
                  "coordinates; vertices are matched by position. Default per quality.source");
  cmd->add_option("--stats", a->stats, "write statistics (layers, filament, time, timings) as JSON");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress or summary");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_slice(*a); }};
}

}  // namespace curvy::cli
