// curvy render MODEL -o view.png [--quality Q.ply] [--view iso] [--width PX]
// [--overhangs]: a picture of the quality field Q (blue low, grey, red high)
// and, with --overhangs, the faces that need support in green. With
// orient.mode=auto the model is oriented first (paper Sec. 3.3).
#include <cctype>
#include <cstdio>

#include "commands.hpp"
#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/render/render.hpp"

namespace curvy::cli {

namespace {
struct RenderArgs {
  std::string model, quality, out, view = "iso";
  int width = 800, height = 0;
  bool overhangs = false, flat = false, quiet = false;
  SettingsArgs settings;
};

int run_render(const RenderArgs& a) {
  OutputSet io;
  io.add_input(a.model, "the model");
  io.add_input(a.quality, "the --quality file");
  add_settings_inputs(io, a.settings);
  io.add_output(a.out, "-o");
  const Settings s = load_settings(a.settings);
  const std::string ext = lower_extension(a.out);
  if (ext != ".png") throw Error(ErrorKind::BadInput, "output '" + a.out + "': use a .png file name");
  RenderOptions ro;
  ro.view = parse_render_view(a.view);
  ro.width = a.width;
  ro.height = a.height;
  ro.smooth = !a.flat;
  SliceJobResult job;
  const SliceJobInput in{a.model, a.quality};
  TriangleMesh mesh = load_placed_mesh(in, s, job);  // matches a.quality before placement
  const QualitySource q = placed_quality(mesh, in, s);
  if (s.orient.mode == OrientMode::Auto)  // the same orientation `curvy slice` would apply
    job.messages.push_back(orient_message(orient_placed_mesh(mesh, q.values, s)));
  std::vector<char> green;
  if (a.overhangs) green = faces_needing_support(mesh, s.support.overhang_angle_deg);
  const Image img = render_mesh(mesh, q.values, green, ro);
  write_png(img, a.out);
  io.commit();
  if (!a.quiet) {
    for (const auto& m : job.messages) print_note(m);
    size_t n = 0;
    for (char g : green) n += g ? 1 : 0;
    std::printf("%s: %d x %d px, %s view, quality from %s", a.out.c_str(), img.width, img.height, a.view.c_str(),
                q.source.c_str());
    if (a.overhangs) std::printf(", %zu of %zu faces need support (green)", n, mesh.faces.size());
    std::printf("\n");
  }
  return 0;
}
}  // namespace

Command add_render_command(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "picture of the quality field (blue low, grey, red high) as PNG; "
                                           "--overhangs paints the faces that need support green");
  cmd->add_option("model", a->model, "mesh file")->required();
  cmd->add_option("-o,--output", a->out, "PNG file to write")->required()->check(NonEmptyFileName);
  cmd->add_option("--quality", a->quality,
                  "PLY with per-vertex quality for MODEL (from 'curvy saliency' or the editor); "
                  "default per quality.source");
  cmd->add_option("--view", a->view, "front | side | top | bottom | iso (default iso)");
  cmd->add_option("--width", a->width, "image width in pixels (default 800)");
  cmd->add_option("--height", a->height, "image height in pixels (default 3/4 of the width)");
  cmd->add_flag("--overhangs", a->overhangs, "paint the faces that need support (support.overhang_angle_deg) green");
  cmd->add_flag("--flat", a->flat, "flat shading instead of smooth");
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_render(*a); }};
}

}  // namespace curvy::cli
