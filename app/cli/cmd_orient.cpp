// curvy orient MODEL [--quality Q.ply] --report R.json [-o ROTATED.ply]:
// the quality-aware build orientation of the paper's Sec. 3.3 (eq. 1-2).
#include <cctype>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/quality/quality_io.hpp"

namespace curvy::cli {

namespace {
struct OrientArgs {
  std::string model, quality, report, out;
  bool quiet = false;
  SettingsArgs settings;
};

int run_orient(const OrientArgs& a) {
  OutputSet io;
  io.add_input(a.model, "the model");
  io.add_input(a.quality, "the --quality file");
  add_settings_inputs(io, a.settings);
  if (!a.report.empty()) io.add_output(a.report, "--report");
  if (!a.out.empty()) io.add_output(a.out, "-o");
  const Settings s = load_settings(a.settings);
  const std::string ext = lower_extension(a.out);
  if (!a.out.empty() && ext != ".stl" && ext != ".ply")
    throw Error(ErrorKind::BadInput, "output '" + a.out + "': use a .stl or .ply file name");
  SliceJobResult job;
  const SliceJobInput in{a.model, a.quality};
  TriangleMesh mesh = load_placed_mesh(in, s, job);  // matches a.quality before placement
  const QualitySource q = placed_quality(mesh, in, s);
  const double phi = s.support.overhang_angle_deg;
  const double area_before = overhang_area_mm2(mesh, phi);
  const OrientResult r = orient_placed_mesh(mesh, q.values, s);
  const double area_after = overhang_area_mm2(mesh, phi);
  if (!a.report.empty()) {
    nlohmann::ordered_json j;
    j["model"] = a.model;
    j["alpha_deg"] = rad_to_deg(r.alpha);
    j["beta_deg"] = rad_to_deg(r.beta);
    j["cost"] = r.cost;
    j["cost_initial"] = r.cost_initial;
    j["evaluations"] = r.evaluations;
    j["seconds"] = r.seconds;
    j["method"] = r.method;
    if (r.anneal_cost >= 0) j["anneal"] = {{"cost", r.anneal_cost}, {"seconds", r.anneal_seconds}};
    if (r.global_cost >= 0) j["global"] = {{"cost", r.global_cost}, {"seconds", r.global_seconds}};
    j["omega"] = s.orient.omega;
    j["p"] = s.orient.p;
    j["overhang_angle_deg"] = phi;
    j["quality_source"] = q.source;
    j["faces"] = mesh.faces.size();
    j["support_area_mm2_initial"] = area_before;
    j["support_area_mm2"] = area_after;
    const std::string text = j.dump(2);
    write_file_atomically(a.report, [&](std::ostream& out) { out << text << '\n'; });
  }
  if (!a.out.empty()) {
    mesh.quality = q.values;
    if (ext == ".stl") write_stl(mesh, a.out);
    else write_ply(mesh, a.out);
  }
  io.commit();
  if (!a.quiet) {
    for (const auto& m : job.messages) print_note(m);
    std::printf("%s; quality from %s; support area %.1f -> %.1f mm^2\n", orient_message(r).c_str(), q.source.c_str(),
                area_before, area_after);
  }
  return 0;
}
}  // namespace

Command add_orient_command(CLI::App& app) {
  auto a = std::make_shared<OrientArgs>();
  auto* cmd = app.add_subcommand("orient", "choose the build orientation that keeps supports off high-quality surface "
                                           "(paper eq. 1-2; settings orient.*)");
  cmd->add_option("model", a->model, "mesh file")->required();
  cmd->add_option("--quality", a->quality,
                  "PLY with per-vertex quality for MODEL (from 'curvy saliency' or the editor); "
                  "default per quality.source");
  cmd->add_option("--report", a->report, "JSON file: alpha_deg, beta_deg, cost, cost_initial, evaluations, seconds")
      ->check(NonEmptyFileName);
  cmd->add_option("-o,--output", a->out, "rotated, placed mesh to write (.stl or .ply with quality)")
      ->check(NonEmptyFileName);
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_orient(*a); }};
}

}  // namespace curvy::cli
