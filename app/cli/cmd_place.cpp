// curvy place MODEL -o OUT.stl|ply: the repaired, placed mesh (for peers and viewers).
#include <cctype>
#include <cstdio>

#include "commands.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/pipeline/slice_job.hpp"

namespace curvy::cli {

namespace {
struct PlaceArgs {
  std::string model, out;
  bool quiet = false;
  SettingsArgs settings;
};

int run_place(const PlaceArgs& a) {
  OutputSet io;
  io.add_input(a.model, "the model");
  add_settings_inputs(io, a.settings);
  io.add_output(a.out, "-o");
  const Settings s = load_settings(a.settings);
  const std::string ext = lower_extension(a.out);
  if (ext != ".stl" && ext != ".ply")
    throw Error(ErrorKind::BadInput, "output '" + a.out + "': use a .stl or .ply file name");
  SliceJobResult r;
  const TriangleMesh mesh = load_placed_mesh(a.model, s, r);
  if (ext == ".stl") write_stl(mesh, a.out);
  else write_ply(mesh, a.out);
  io.commit();
  if (!a.quiet) {
    for (const auto& m : r.messages) print_note(m);
    std::printf("%s: %zu faces, %.1f x %.1f x %.1f mm\n", a.out.c_str(), mesh.faces.size(), r.placement.size_mm.x,
                r.placement.size_mm.y, r.placement.size_mm.z);
  }
  return 0;
}
}  // namespace

Command add_place_command(CLI::App& app) {
  auto a = std::make_shared<PlaceArgs>();
  auto* cmd = app.add_subcommand("place", "load, repair, scale, rotate and drop a mesh on the bed; write STL or PLY");
  cmd->add_option("model", a->model, "mesh file")->required();
  cmd->add_option("-o,--output", a->out, "mesh file to write (.stl or .ply)")->required()->check(NonEmptyFileName);
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_place(*a); }};
}

}  // namespace curvy::cli
