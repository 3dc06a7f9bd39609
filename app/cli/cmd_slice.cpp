// curvy slice MODEL -o OUT.gcode [--quality Q.ply]: the whole pipeline.
#include <cstdio>

#include "commands.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/toolpath/debug_pictures.hpp"
#include <filesystem>

namespace curvy::cli {

namespace {
struct SliceArgs {
  std::string model, quality, out, stats, debug_dir;
  std::vector<size_t> debug_layers;
  bool quiet = false, supports = false;
  SettingsArgs settings;
};

/// The folders that creating --debug-dir made, removed again (those still empty)
/// when the run fails, so a failed run leaves nothing behind.
struct MadeFolders {
  std::vector<std::filesystem::path> made;  // outermost first
  bool keep = false;
  void note(const std::filesystem::path& dir) {
    std::error_code ec;
    for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(std::filesystem::symlink_status(p, ec));
         p = p.parent_path()) {
      made.insert(made.begin(), p);
      if (p == p.parent_path()) break;
    }
  }
  ~MadeFolders() {
    std::error_code ec;
    if (!keep)
      for (auto it = made.rbegin(); it != made.rend(); ++it) std::filesystem::remove(*it, ec);  // only if empty
  }
};

int run_slice(const SliceArgs& a) {
  // Every output is checked before any work and renamed into place only when the whole run succeeded.
  MadeFolders made;  // destroyed after `io`, whose pending pictures are gone by then
  OutputSet io;
  io.add_input(a.model, "the model");
  io.add_input(a.quality, "the --quality file");
  add_settings_inputs(io, a.settings);
  io.add_output(a.out, "-o");
  if (!a.stats.empty()) io.add_output(a.stats, "--stats");
  Settings s = load_settings(a.settings);
  if (a.supports && s.support.mode == SupportMode::None) s.support.mode = SupportMode::Curvy;
  SliceJobOptions job;
  job.debug_layers = a.debug_layers;
  if (!a.debug_layers.empty()) {
    if (s.support.mode != SupportMode::Curvy)
      throw Error(ErrorKind::BadSettings, "--debug-layers draws the curvy pattern; add --supports (support.mode=curvy)");
    if (a.debug_dir.empty()) throw Error(ErrorKind::BadSettings, "--debug-layers needs --debug-dir DIR (where the pictures go)");
    std::error_code ec;
    made.note(a.debug_dir);
    std::filesystem::create_directories(a.debug_dir, ec);
    if (ec || !std::filesystem::is_directory(a.debug_dir))
      throw Error(ErrorKind::Io, "cannot create the debug folder " + a.debug_dir + ": " + ec.message());
    for (size_t L : a.debug_layers) {
      const auto base = std::filesystem::path(a.debug_dir) / ("layer_" + std::to_string(L));
      io.add_output(base.string() + ".png", "the --debug-dir picture");
      io.add_output(base.string() + ".svg", "the --debug-dir picture");
    }
  }
  const SliceJobResult r = run_slice_job(SliceJobInput{a.model, a.quality}, s, a.out, make_progress(a.quiet), job);
  for (const CurvyLayerDebug& d : r.curvy_debug) {
    const auto base = std::filesystem::path(a.debug_dir) / ("layer_" + std::to_string(d.index));
    write_curvy_debug_png(d, base.string() + ".png");
    const std::string svg = curvy_debug_svg(d);
    write_file_atomically(base.string() + ".svg", [&](std::ostream& o) { o << svg; });
    if (!a.quiet) print_note("wrote " + base.string() + ".png and .svg");
  }
  if (!a.quiet)
    for (size_t L : a.debug_layers) {
      bool found = false;
      for (const auto& d : r.curvy_debug) found = found || d.index == L;
      if (!found) std::fprintf(stderr, "curvy: layer %zu has no support; no debug picture\n", L);
    }
  if (!a.quiet)
    for (const auto& m : r.messages) print_note(m);
  if (!a.stats.empty()) {
    const std::string json = slice_stats_json(r);
    write_file_atomically(a.stats, [&](std::ostream& o) { o << json << "\n"; });
  }
  io.commit();
  made.keep = true;
  if (!a.quiet) {
    std::printf("%s: %zu layers, %.1f x %.1f x %.1f mm\n", printable(a.out).c_str(), r.gcode.layers, r.placement.size_mm.x,
                r.placement.size_mm.y, r.placement.size_mm.z);
    std::printf("  filament %.2f m (%.2f cm3, %.1f g), estimated time %s\n", r.gcode.filament_mm / 1000,
                r.gcode.filament_cm3, r.gcode.filament_g, fmt_time(r.gcode.print_time_s).c_str());
    std::printf("  sliced in %.2f s (", r.timings.total());
    for (size_t i = 0; i < r.timings.stages.size(); ++i)
      std::printf("%s%s %.2f", i ? ", " : "", r.timings.stages[i].first.c_str(), r.timings.stages[i].second);
    std::printf(")%s\n", r.timings.wall_s > 0 ? "; toolpaths and support_regions run side by side" : "");
    if (r.has_curvy && r.curvy.layers.empty()) {
      std::printf("  curvy supports: none needed (no face overhangs more than support.overhang_angle_deg)\n");
    } else if (r.has_curvy) {
      const CurvyLayerReport t = r.curvy.total();
      std::printf("  curvy supports: %zu layers, %zu streamlines (%zu carried, %zu gap-filling) joined into %zu paths;"
                  " widest gap under the object %.2f mm, %.1f of %.1f mm2 farther than d_max/2 from a line;"
                  " %zu short lines dropped (%.1f mm); quality from %s\n",
                  r.curvy.layers.size(), t.lines, t.carried, t.gap_fill_lines, t.paths, t.max_gap_mm, t.uncovered_mm2,
                  t.e_area_mm2, t.dropped_short, t.dropped_length_mm, r.quality_source.c_str());
    }
  }
  return 0;
}
}  // namespace

Command add_slice_command(CLI::App& app) {
  auto a = std::make_shared<SliceArgs>();
  auto* cmd = app.add_subcommand("slice", "slice a mesh (STL, OBJ, PLY, 3MF) into G-code");
  cmd->add_option("model", a->model, "mesh file")->required();
  cmd->add_option("-o,--output", a->out, "G-code file to write (written atomically)")
      ->required()
      ->check(NonEmptyFileName);
  cmd->add_option("--quality", a->quality,
                  "PLY with per-vertex quality for MODEL (from 'curvy saliency' or the editor), in MODEL's own "
                  "coordinates; vertices are matched by position. Default per quality.source");
  cmd->add_option("--stats", a->stats, "write statistics (layers, filament, time, timings) as JSON")
      ->check(NonEmptyFileName);
  cmd->add_flag("-q,--quiet", a->quiet, "no progress or summary");
  cmd->add_flag("--supports", a->supports,
                "generate supports with the curvy pattern (same as --set support.mode=curvy; an explicit support.mode wins)");
  cmd->add_option("--debug-layers", a->debug_layers,
                  "curvy: write pictures of these layers (regions, D, B, streamlines, connectors), e.g. 40,80")
      ->delimiter(',');
  cmd->add_option("--debug-dir", a->debug_dir, "folder for the --debug-layers pictures (layer_N.png / .svg)")
      ->check(NonEmptyFileName);
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_slice(*a); }};
}

}  // namespace curvy::cli
