#include "curvy/pipeline/orient_report.hpp"

#include "curvy/core/vec.hpp"

namespace curvy {

nlohmann::ordered_json orient_candidate_json(const OrientCandidate& c, size_t rank) {
  const PoseTerms& t = c.terms;
  return {{"rank", rank},
          {"alpha_deg", rad_to_deg(c.alpha)},
          {"beta_deg", rad_to_deg(c.beta)},
          {"up", {c.pose.up.x, c.pose.up.y, c.pose.up.z}},
          {"score", c.score},
          {"within_limits", c.within_limits},
          {"refused", c.refused},
          {"quality", t.quality},
          {"support_volume_mm3", t.support_volume_mm3},
          {"support_contact_mm2", t.support_contact_mm2()},
          {"contact_high_q_mm2", t.contact_high_q_mm2},
          {"bed_contact_mm2", t.bed_contact_mm2},
          {"height_mm", t.height_mm},
          {"tilt_deg", t.tilt_deg},
          {"facet_area_mm2", c.pose.facet_area},
          {"com_margin_fraction", c.pose.margin_fraction},
          {"tip_angle_deg", c.pose.tip_angle_deg}};
}

}  // namespace curvy
