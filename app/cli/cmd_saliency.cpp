// curvy saliency MODEL -o OUT.ply: mesh saliency (paper Sec. 3.2) as a PLY
// with per-vertex `quality`, in the model file's own coordinates (so the file
// lines up vertex for vertex with MODEL for `curvy orient --quality`).
#include <chrono>
#include <cctype>
#include <cstdio>

#include "commands.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/saliency/saliency.hpp"

namespace curvy::cli {

namespace {
struct SaliencyArgs {
  std::string model, out;
  bool quiet = false;
  double max_triangles = 20e6;
};

int run_saliency(const SaliencyArgs& a) {
  const std::string ext = lower_extension(a.out);
  if (ext != ".ply") throw Error(ErrorKind::BadInput, "output '" + a.out + "': use a .ply file name (it stores quality)");
  OutputSet io;
  io.add_input(a.model, "the model");
  io.add_output(a.out, "-o");
  MeshReadOptions ro;
  ro.max_triangles = static_cast<size_t>(a.max_triangles);
  std::vector<std::string> read_notes;
  ro.notes = &read_notes;
  TriangleMesh mesh = load_mesh(a.model, ro);
  const ValidationReport v = validate_and_repair(mesh, a.model);
  const auto t0 = std::chrono::steady_clock::now();
  mesh.quality = mesh_saliency(mesh);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_ply(mesh, a.out);
  io.commit();
  if (!a.quiet) {
    for (const auto& m : read_notes) print_note(m);
    for (const auto& m : v.messages()) print_note(m);
    std::printf("%s: saliency of %zu vertices in %.3f s\n", a.out.c_str(), mesh.vertices.size(), secs);
  }
  return 0;
}
}  // namespace

Command add_saliency_command(CLI::App& app) {
  auto a = std::make_shared<SaliencyArgs>();
  auto* cmd = app.add_subcommand(
      "saliency", "mesh saliency (Lee et al. 2005) as the starting quality; writes a PLY with per-vertex quality");
  cmd->add_option("model", a->model, "mesh file")->required();
  cmd->add_option("-o,--output", a->out, "PLY file to write (the model's coordinates, quality in [0, 1])")
      ->required()
      ->check(NonEmptyFileName);
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  cmd->add_option("--max-triangles", a->max_triangles, "refuse mesh files with more triangles (default 20000000)")
      ->check(CLI::Range(1.0, 4e9));
  return {cmd, [a] { return run_saliency(*a); }};
}

}  // namespace curvy::cli
