// curvy inject THEIRS.gcode -o OUT.gcode [--quality Q.ply | --model MESH]: Curvy's supports
// added to another slicer's G-code (src/curvy/inject/).
#include <cstdio>

#include "commands.hpp"
#include "curvy/core/error.hpp"
#include "curvy/inject/inject.hpp"

namespace curvy::cli {

namespace {
struct InjectArgs {
  std::string gcode, out, quality, model;
  bool quiet = false, replace = false;
  SettingsArgs settings;
};

int run_inject(const InjectArgs& a) {
  OutputSet io;
  io.add_input(a.gcode, "their G-code");
  io.add_input(a.quality, "the --quality file");
  io.add_input(a.model, "the --model file");
  add_settings_inputs(io, a.settings);
  io.add_output(a.out, "-o");
  if (!a.quality.empty() && !a.model.empty())
    throw Error(ErrorKind::BadSettings, "give --quality or --model, not both (--quality is a painted Q; --model "
                                        "gives Q from the model's own quality or its saliency)");
  const Progress progress = make_progress(a.quiet);
  // Their config as the first overrides: the user's profiles and files come before it
  // (load_settings applies every override last), only --set wins over it.
  auto settings_for = [&](const TheirGcode& g) {
    SettingsArgs sources = a.settings;
    const std::vector<std::string> theirs = their_settings(g);
    sources.overrides.insert(sources.overrides.begin(), theirs.begin(), theirs.end());
    return load_settings(sources);
  };
  const InjectReport r = inject_gcode_file(a.gcode, a.out, a.replace, settings_for, InjectInput{a.quality, a.model},
                                           progress);
  io.commit();
  if (!a.quiet) {
    if (a.replace) print_note("--replace: took out " + std::to_string(r.removed_sections) + " sections of their support");
    for (const auto& m : r.messages) print_note(m);
    std::printf("%s: %s G-code, %zu layers; support on %zu layers (%zu paths), %.2f m of filament, about %s more "
                "printing%s\n",
                printable(a.out).c_str(), their_slicer_name(r.slicer), r.layers, r.support_layers, r.support_paths,
                r.support_filament_mm / 1000, fmt_time(r.support_time_s).c_str(),
                r.their_time_s > 0 ? (" (theirs: " + fmt_time(r.their_time_s) + ")").c_str() : "");
    std::printf("  quality from %s; done in %.2f s (", r.quality_source.c_str(), r.timings.total());
    for (size_t i = 0; i < r.timings.stages.size(); ++i)
      std::printf("%s%s %.2f", i ? ", " : "", r.timings.stages[i].first.c_str(), r.timings.stages[i].second);
    std::printf(")\n");
    if (r.support_layers == 0) std::printf("  no support needed: nothing overhangs more than support.overhang_angle_deg\n");
  }
  return 0;
}
}  // namespace

Command add_inject_command(CLI::App& app) {
  auto a = std::make_shared<InjectArgs>();
  auto* cmd = app.add_subcommand("inject", "add Curvy's supports to another slicer's G-code (sliced with supports off)");
  cmd->add_option("gcode", a->gcode, "G-code from PrusaSlicer, SuperSlicer, OrcaSlicer, Bambu Studio or Cura")->required();
  cmd->add_option("-o,--output", a->out, "G-code file to write (written atomically)")->required()->check(NonEmptyFileName);
  cmd->add_option("--quality", a->quality,
                  "PLY with per-vertex quality in bed coordinates (the model as placed on their plate); default: Q "
                  "uniform (quality.uniform_value)");
  cmd->add_option("--model", a->model, "the model (bed coordinates): Q from its own per-vertex quality, else its saliency");
  cmd->add_flag("--replace", a->replace,
                "the G-code has supports of its own: take them out (their E kept by G92) and put ours in");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress or summary");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_inject(*a); }};
}

}  // namespace curvy::cli
