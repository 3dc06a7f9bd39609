// curvy preview OUT.gcode --layer N -o layer.png|svg: a picture of one layer in
// PrusaSlicer's feature colours, extrusion widths to scale.
#include <cctype>
#include <cstdio>

#include "commands.hpp"
#include "curvy/analysis/preview.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"

namespace curvy::cli {

namespace {
struct PreviewArgs {
  std::string gcode, out;
  bool quiet = false;
  PreviewOptions opt;
};

int run_preview(const PreviewArgs& a) {
  const std::string ext = lower_extension(a.out);
  if (ext != ".png" && ext != ".svg")
    throw Error(ErrorKind::BadInput, "output '" + a.out + "': use a .png or .svg file name");
  OutputSet io;
  io.add_input(a.gcode, "the G-code file");
  io.add_output(a.out, "-o");
  // Streamed: only the layer, the support below it and its travels are kept.
  const PreviewLayer in = read_preview_layer(a.gcode, a.opt);
  if (in.moves == 0)
    throw Error(ErrorKind::BadInput, "'" + a.gcode + "' is not G-code: it has no G0/G1 moves");
  if (ext == ".svg") {
    const std::string svg = render_layer_svg(in, a.opt);
    write_file_atomically(a.out, [&](std::ostream& f) { f << svg; }, true);
  } else {
    write_png(render_layer(in, a.opt), a.out);
  }
  io.commit();
  if (!a.quiet)
    std::printf("%s: layer %d of %zu (z %.3f mm)\n", a.out.c_str(), a.opt.layer, in.layer_count, in.layer.z_mm);
  return 0;
}
}  // namespace

Command add_preview_command(CLI::App& app) {
  auto a = std::make_shared<PreviewArgs>();
  auto* cmd = app.add_subcommand("preview", "draw one layer of a G-code as PNG or SVG, in feature colours");
  cmd->add_option("gcode", a->gcode, "G-code file (Curvy, PrusaSlicer or CuraEngine)")->required();
  cmd->add_option("--layer", a->opt.layer, "layer index, from 0 (as `curvy analyze` numbers them)")->required();
  cmd->add_option("-o,--output", a->out, "image to write (.png or .svg)")->required()->check(NonEmptyFileName);
  cmd->add_option("--width", a->opt.width_px, "image width in pixels")->capture_default_str();
  cmd->add_flag("--travel", a->opt.travel, "draw travel moves, faint");
  cmd->add_flag("--below", a->opt.below, "draw the support of the layers up to 0.45 mm below, faint, over this layer (to see bridging)");
  cmd->add_flag("--no-text", [a](int64_t) { a->opt.text = false; }, "no title and legend");
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  return {cmd, [a] { return run_preview(*a); }};
}

}  // namespace curvy::cli
