// Build orientation on every shared model: the paper's eq. 1-2 alone (today's
// orient.objective=paper, annealing) against the print objective's stable
// pose, both judged by the same terms (bed contact, support volume, support
// contact on Q > 0.5, height), plus the least support volume of any stable
// hull facet (exhaustive) and the time of each. Q is the models' saliency, as
// quality.source=auto gives them. Prints a Markdown table (the README's).
// Usage: bench_orient_poses [MODELS_DIR] [--all MODEL SCALE UP]   (--all: every candidate of one model)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/saliency/saliency.hpp"

namespace {

using namespace curvy;

struct Case {
  std::string file;
  double scale;
  UpAxis up;
};

TriangleMesh placed(const std::filesystem::path& dir, const Case& c) {
  TriangleMesh m = load_mesh(dir / c.file);
  validate_and_repair(m, c.file);
  PlacementOptions o;
  o.scale = c.scale;
  o.up = c.up;
  o.bed_x_mm = o.bed_y_mm = o.max_z_mm = 1e6;
  place_on_bed(m, o);
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print_all(const TriangleMesh& m, const std::vector<float>& q) {
  OrientOptions o;
  o.max_candidates = 1000000;
  if (const char* e = std::getenv("CURVY_ORIENT_P")) o.p = std::atof(e);  // for tuning
  if (const char* e = std::getenv("CURVY_ORIENT_QW")) o.weights.quality = std::atof(e);
  const auto cands = orientation_candidates(m, q, o);
  const PoseEvaluator ev(m, q, o.omega, o.p, o.overhang_angle_deg, o.first_layer_mm);
  const RestingPoses rp = resting_poses(m, o.flat_tol_mm);
  std::printf("part volume %.0f mm^3, surface %.0f mm^2, largest hull facet %.0f mm^2 (up %.2f %.2f %.2f)\n",
              ev.part_volume(), ev.surface_area(), rp.largest_facet_area, rp.poses[0].up.x, rp.poses[0].up.y,
              rp.poses[0].up.z);
  std::printf("%5s %6s %7s %7s %6s %10s %9s %9s %9s %6s %8s %7s %7s %s\n", "rank", "eq1", "alpha", "beta", "score", "supp_mm3",
              "cont_mm2", "highQ", "bed_mm2", "facet", "h_mm", "margin", "tip", "refused");
  for (size_t i = 0; i < cands.size(); ++i) {
    const OrientCandidate& c = cands[i];
    std::printf("%5zu %6.4f %7.1f %7.1f %6.3f %10.0f %9.0f %9.0f %9.1f %6.0f %8.1f %6.0f%% %7.1f %s\n", i, c.terms.quality, rad_to_deg(c.alpha),
                rad_to_deg(c.beta), c.score, c.terms.support_volume_mm3, c.terms.support_contact_mm2(),
                c.terms.contact_high_q_mm2, c.terms.bed_contact_mm2, c.pose.facet_area, c.terms.height_mm, 100 * c.pose.margin_fraction,
                c.pose.tip_angle_deg, c.refused.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir = CURVY_BENCH_MODELS_DIR;
  if (argc > 1 && std::strcmp(argv[1], "--all") != 0) dir = argv[1], --argc, ++argv;
  if (argc == 5 && std::strcmp(argv[1], "--all") == 0) {
    const Case c{argv[2], std::atof(argv[3]), std::strcmp(argv[4], "y") == 0 ? UpAxis::Y : UpAxis::Z};
    const TriangleMesh m = placed(dir, c);
    print_all(m, mesh_saliency(m));
    return 0;
  }
  const std::vector<Case> cases = {
      {"anchor.obj", 40, UpAxis::Z},   {"arc.stl", 1, UpAxis::Z},         {"armadillo.obj", 70, UpAxis::Y},
      {"bunny.obj", 40, UpAxis::Y},    {"bunny_lowpoly.stl", 0.6, UpAxis::Z}, {"cactus.obj", 50, UpAxis::Y},
      {"castle.stl", 1, UpAxis::Z},    {"extruder_idler.obj", 1, UpAxis::Z}, {"gazebo.stl", 1, UpAxis::Z},
      {"hilbert_cube.stl", 15, UpAxis::Z}, {"moai.stl", 6, UpAxis::Y},    {"mushroom.obj", 10, UpAxis::Y},
      {"pinion.obj", 20, UpAxis::Z},   {"spot.obj", 35, UpAxis::Y},       {"teapot.stl", 30, UpAxis::Z},
      {"u_overhang.obj", 1, UpAxis::Z}, {"umbrella.stl", 1, UpAxis::Z},
  };
  std::printf("| model | objective | pose (up in the file) | bed contact mm^2 | support mm^3 | contact on Q>0.5 mm^2 | "
              "height mm | CoM margin | stable | s |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const TriangleMesh m = placed(dir, c);
    const auto q = mesh_saliency(m);
    OrientOptions o;
    const PoseEvaluator eval(m, q, o.omega, o.p, o.overhang_angle_deg, o.first_layer_mm);
    const RestingPoses rp = resting_poses(m, o.flat_tol_mm);
    double best_support = -1;
    for (const RestingPose& p : rp.poses)
      if (p.margin_fraction >= o.min_margin) {
        const double v = eval(p.up).support_volume_mm3;
        if (best_support < 0 || v < best_support) best_support = v;
      }
    for (OrientObjectiveKind kind : {OrientObjectiveKind::Paper, OrientObjectiveKind::Print}) {
      o.objective = kind;
      const auto t0 = std::chrono::steady_clock::now();
      const OrientResult r = optimize_orientation(m, q, o);
      const double secs = seconds_since(t0);
      const Vec3d up = orient_up_direction(r.alpha, r.beta);
      const PoseTerms t = eval(up);
      // The paper's pose judged as a resting pose: the facet it would fall onto is not modelled,
      // so its margin is the snapped facet's, when it is within snap_deg of one.
      const auto snap = snap_to_resting_pose(rp, up, o.snap_deg);
      const bool on_facet = kind == OrientObjectiveKind::Print || (snap && dot(rp.poses[*snap].up, up) > 1 - 1e-9);
      char margin[32] = "-";
      if (kind == OrientObjectiveKind::Print) std::snprintf(margin, sizeof margin, "%.0f%%", 100 * r.chosen.pose.margin_fraction);
      std::printf("| %s x%g | %s | (%.2f, %.2f, %.2f) | %.1f | %.0f | %.0f | %.1f | %s | %s | %.2f |\n", c.file.c_str(),
                  c.scale, kind == OrientObjectiveKind::Paper ? "paper" : "print", up.x, up.y, up.z, t.bed_contact_mm2,
                  t.support_volume_mm3, t.contact_high_q_mm2, t.height_mm, margin,
                  kind == OrientObjectiveKind::Paper ? (on_facet ? "on a facet" : "no") : (r.stable ? "yes" : "best of none"),
                  secs);
    }
    std::printf("|  | least support of a stable facet |  |  | %.0f |  |  |  |  |  |\n", best_support);
    std::fflush(stdout);
  }
  return 0;
}
