// The print objective's search: the paper's eq. 2 (Sec. 3.3) minimised over
// the part's resting poses instead of all (alpha, beta). The candidates are
// the convex hull's facets (a rotation about the vertical changes nothing a
// printer cares about); each stable one is scored in full.
#include <algorithm>
#include <cstdio>

#include <tbb/parallel_for.h>

#include "curvy/orient/orient.hpp"

namespace curvy {

namespace {

/// Why a pose is not within the limits, or "".
std::string refusal(const RestingPose& p, const PoseTerms& t, const OrientOptions& o) {
  char buf[160];
  if (p.margin_fraction < o.min_margin)
    std::snprintf(buf, sizeof buf, "centre of mass %.1f%% inside its contact polygon (needs %.1f%%)",
                  100 * p.margin_fraction, 100 * o.min_margin);
  else if (t.bed_contact_mm2 < o.min_bed_contact_mm2)
    std::snprintf(buf, sizeof buf, "stands on a point (%.2f mm^2 on the bed, needs %.2f)", t.bed_contact_mm2,
                  o.min_bed_contact_mm2);
  else if (p.tip_angle_deg < o.min_tip_angle_deg)
    std::snprintf(buf, sizeof buf, "tips over when tilted %.1f deg (needs %.1f)", p.tip_angle_deg,
                  o.min_tip_angle_deg);
  else
    return "";
  return buf;
}

/// The facets worth scoring: centre of mass above them (margin > 0), the
/// most stable first; when none is (an open or degenerate mesh), the largest margins.
std::vector<size_t> stable_facets(const RestingPoses& rp, const OrientOptions& o) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < rp.poses.size(); ++i)
    if (rp.poses[i].margin > 0) idx.push_back(i);
  auto more_stable = [&](size_t a, size_t b) {
    const RestingPose &p = rp.poses[a], &q = rp.poses[b];
    const bool pa = p.margin_fraction >= o.min_margin && p.tip_angle_deg >= o.min_tip_angle_deg;
    const bool qa = q.margin_fraction >= o.min_margin && q.tip_angle_deg >= o.min_tip_angle_deg;
    if (pa != qa) return pa;
    return p.tip_angle_deg != q.tip_angle_deg ? p.tip_angle_deg > q.tip_angle_deg : a < b;
  };
  if (idx.empty()) {
    for (size_t i = 0; i < rp.poses.size(); ++i) idx.push_back(i);
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return rp.poses[a].margin > rp.poses[b].margin; });
  } else {
    std::stable_sort(idx.begin(), idx.end(), more_stable);
  }
  if (idx.size() > size_t(std::max(1, o.max_candidates))) idx.resize(size_t(std::max(1, o.max_candidates)));
  return idx;
}

}  // namespace

std::vector<OrientCandidate> orientation_candidates(const TriangleMesh& mesh, const std::vector<float>& quality,
                                                    const OrientOptions& opt, const Progress& progress) {
  progress("orient", 0);
  const RestingPoses rp = resting_poses(mesh, opt.flat_tol_mm);
  const std::vector<size_t> idx = stable_facets(rp, opt);
  const PoseEvaluator eval(mesh, quality, opt.omega, opt.p, opt.overhang_angle_deg, opt.first_layer_mm);
  progress("orient", 0.2);
  std::vector<OrientCandidate> out(idx.size());
  tbb::parallel_for(size_t(0), idx.size(), [&](size_t k) {
    OrientCandidate& c = out[k];
    c.pose = rp.poses[idx[k]];
    orient_angles_from_up(c.pose.up, c.alpha, c.beta);
    c.terms = eval(c.pose.up);
    c.score = eval.score(c.terms, opt.weights, rp.largest_facet_area);
    c.refused = refusal(c.pose, c.terms, opt);
    c.within_limits = c.refused.empty();
  });
  // Within the limits first; then poses only too easy to tip; then those with
  // the centre of mass inside at all; then the rest.
  auto tier = [&](const OrientCandidate& c) {
    if (c.within_limits) return 0;
    if (c.terms.bed_contact_mm2 < opt.min_bed_contact_mm2 || !(c.pose.margin > 0)) return 3;
    return c.pose.margin_fraction >= opt.min_margin ? 1 : 2;
  };
  std::stable_sort(out.begin(), out.end(), [&](const OrientCandidate& a, const OrientCandidate& b) {
    if (tier(a) != tier(b)) return tier(a) < tier(b);
    return a.score < b.score;
  });
  progress("orient", 1);
  return out;
}

}  // namespace curvy
