// The orientation step: the optimum fitted to the build volume (orient_step.hpp).
#include "curvy/pipeline/orient_step.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "curvy/core/error.hpp"
#include "curvy/core/vec.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/pipeline/options.hpp"

namespace curvy {

OrientResult orient_placed_mesh(TriangleMesh& mesh, const std::vector<float>& quality, const Settings& s,
                                const Progress& progress) {
  OrientResult r = optimize_orientation(mesh, quality, orient_options(s), progress);
  // Whether the model turned by (alpha, beta) fits the bed and the height (placement only translates).
  auto fits = [&](double a, double b) {
    BBox3d box;
    for (const Vec3d& v : mesh.vertices) box.add(orient_rotate(a, b, v));
    const Vec3d size = box.size();
    return size.x <= s.printer.bed_x && size.y <= s.printer.bed_y && size.z <= s.printer.max_z;
  };
  if (r.print_objective && !fits(r.alpha, r.beta)) {
    // The best candidate that fits; the grid below only when none does.
    for (const OrientCandidate& c : r.candidates)
      if (fits(c.alpha, c.beta)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the best pose (score %.4f) does not fit the build volume; took the best "
                      "orientation that fits (a stable pose, score %.4f)", r.cost, c.score);
        r.note = buf;
        r.chosen = c;
        r.alpha = c.alpha, r.beta = c.beta, r.cost = c.score, r.stable = c.within_limits;
        if (!r.stable) r.note += "; " + orient_unstable_note(c);
        break;
      }
  }
  if (!fits(r.alpha, r.beta)) {
    r.print_objective = false;  // the grid scores eq. 1-2
    const OrientOptions oo = orient_options(s);
    const OrientObjective obj(mesh, quality, oo.omega, oo.p, oo.overhang_angle_deg);
    double best = std::numeric_limits<double>::infinity(), ba = 0, bb = 0;
    for (int bdeg = 0; bdeg <= 180; bdeg += 5)
      for (int adeg = -180; adeg < 180; adeg += 5) {
        const double a = deg_to_rad(adeg), b = deg_to_rad(bdeg);
        const double c = obj(a, b);
        ++r.evaluations;
        if (c < best && fits(a, b)) { best = c; ba = a; bb = b; }
        if (bdeg == 0 || bdeg == 180) break;  // alpha only spins about the build direction there
      }
    if (!std::isfinite(best)) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "no orientation of the model fits the build volume (bed %.0f x %.0f mm, height %.0f mm); "
                    "scale it down with --set model.scale=... or check the file's units",
                    s.printer.bed_x, s.printer.bed_y, s.printer.max_z);
      throw Error(ErrorKind::BadInput, buf);
    }
    {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the optimum (cost %.5f) does not fit the build volume; took the best orientation that fits "
                    "(cost %.5f, 5 deg grid)", r.cost, best);
      r.note = buf;
      r.alpha = ba;
      r.beta = bb;
      r.cost = best;
    }
  }
  orient_rotate_mesh(mesh, r.alpha, r.beta);
  PlacementOptions place;  // already scaled and turned: only drop and centre
  place.bed_x_mm = s.printer.bed_x;
  place.bed_y_mm = s.printer.bed_y;
  place.max_z_mm = s.printer.max_z;
  place_on_bed(mesh, place);
  return r;
}

}  // namespace curvy
