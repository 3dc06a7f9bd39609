// curvy orient MODEL [--quality Q.ply] --report R.json [-o ROTATED.ply] [--candidates N [--json]]:
// the build orientation: by default the best stable pose (hull facets scored by
// quality, support, bed contact, height); orient.objective=paper minimises the
// paper's eq. 1-2 alone (Sec. 3.3).
#include <cctype>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/orient_report.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/quality/quality_io.hpp"

namespace curvy::cli {

namespace {
struct OrientArgs {
  std::string model, quality, report, out;
  bool quiet = false, json = false;
  int candidates = 0;
  SettingsArgs settings;
};

/// The --candidates table: one stable pose a line, best first.
void print_candidates(const std::vector<OrientCandidate>& cs, size_t n) {
  std::printf("%4s %7s %7s %7s %9s %9s %8s %8s %7s %7s %6s  %s\n", "rank", "alpha", "beta", "score", "support",
              "contact", "high-Q", "bed", "height", "margin", "tip", "limits");
  std::printf("%4s %7s %7s %7s %9s %9s %8s %8s %7s %7s %6s\n", "", "deg", "deg", "", "mm^3", "mm^2", "mm^2", "mm^2",
              "mm", "", "deg");
  for (size_t i = 0; i < std::min(n, cs.size()); ++i) {
    const OrientCandidate& c = cs[i];
    std::printf("%4zu %7.2f %7.2f %7.4f %9.0f %9.0f %8.0f %8.1f %7.1f %6.0f%% %6.1f  %s\n", i + 1,
                rad_to_deg(c.alpha), rad_to_deg(c.beta), c.score, c.terms.support_volume_mm3,
                c.terms.support_contact_mm2(), c.terms.contact_high_q_mm2, c.terms.bed_contact_mm2, c.terms.height_mm,
                100 * c.pose.margin_fraction, c.pose.tip_angle_deg, c.within_limits ? "ok" : c.refused.c_str());
  }
}

int run_orient(const OrientArgs& a) {
  OutputSet io;
  io.add_input(a.model, "the model");
  io.add_input(a.quality, "the --quality file");
  add_settings_inputs(io, a.settings);
  if (!a.report.empty()) io.add_output(a.report, "--report");
  if (!a.out.empty()) io.add_output(a.out, "-o");
  const Settings s = load_settings(a.settings);
  if (a.candidates > 0 && s.orient.objective != OrientGoal::Print)
    throw Error(ErrorKind::BadInput, "--candidates lists stable poses: it needs orient.objective=print");
  if (a.json && a.candidates == 0) throw Error(ErrorKind::BadInput, "--json prints the --candidates list: give --candidates N");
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
    j["objective"] = r.print_objective ? "print" : "paper";
    if (r.print_objective) {
      j["stable"] = r.stable;
      j["chosen"] = orient_candidate_json(r.chosen, 1);
    }
    if (!r.note.empty()) j["note"] = r.note;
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
  if (a.candidates > 0) {
    const size_t n = std::min(size_t(a.candidates), r.candidates.size());
    if (a.json) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (size_t i = 0; i < n; ++i) list.push_back(orient_candidate_json(r.candidates[i], i + 1));
      std::printf("%s\n", list.dump(2).c_str());
      return 0;
    }
    print_candidates(r.candidates, n);
  }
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
  cmd->add_option("--candidates", a->candidates,
                  "list the N best stable poses with each term (orient.objective=print); the first is the one taken")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--json", a->json, "print the --candidates list as JSON on stdout instead of a table");
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_orient(*a); }};
}

}  // namespace curvy::cli
