// The Document's stable poses: the candidates the Orientation section shows as
// thumbnails, and "Place on face". Both turn the model through model.rotate_deg,
// one undo step each, in the same timeline as the strokes.
#include <algorithm>
#include <cmath>

#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/stable_poses.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "document.hpp"
#include "rotation.hpp"

namespace curvy::studio {

namespace {
constexpr int kThumbWidth = 144;  // two fit side by side in the tools panel

/// The placed mesh turned into the candidate's pose, rendered as the
/// thumbnail: Q coloured, faces that still need support green.
Image candidate_thumbnail(const TriangleMesh& placed, const std::vector<float>& q, const OrientCandidate& c,
                          double phi_t_deg) {
  TriangleMesh m = placed;
  m.quality.clear();
  orient_rotate_mesh(m, c.alpha, c.beta);
  RenderOptions ro;
  ro.width = kThumbWidth;
  ro.height = kThumbWidth * 3 / 4;
  ro.view = RenderView::Front;
  ro.margin = 0.08;
  ro.background = {46, 48, 56};
  const std::vector<float>& qv = q.size() == m.vertices.size() ? q : std::vector<float>{};
  return render_mesh(m, qv, faces_needing_support(m, phi_t_deg), ro);
}
}  // namespace

void Document::start_orient_candidates(size_t n, bool apply_best) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  if (n == 0) throw Error(ErrorKind::BadInput, "stable poses: ask for at least one");
  Settings s = settings_;
  // The list is of stable poses, which only the print objective has.
  s.orient.objective = OrientGoal::Print;
  auto placed = std::make_shared<TriangleMesh>(placed_);
  auto q = std::make_shared<std::vector<float>>(field_->values());
  const std::filesystem::path model = model_path_;
  run_job(JobKind::Orient, [s, placed, q, n, apply_best, model](const Progress& progress) -> Apply {
    TriangleMesh turned = *placed;
    const OrientResult r = orient_placed_mesh(turned, *q, s, progress);
    std::vector<OrientChoice> list;
    for (size_t i = 0; i < std::min(n, r.candidates.size()); ++i) {
      const OrientCandidate& c = r.candidates[i];
      list.push_back({c, compose_orientation(s.model.rotate_deg, c.alpha, c.beta),
                      candidate_thumbnail(*placed, *q, c, s.support.overhang_angle_deg)});
    }
    const std::string message = orient_message(r);
    return [list = std::move(list), apply_best, model, message](Document& d) mutable {
      d.orient_choices_ = std::move(list);
      d.orient_choices_model_ = model;
      ++d.orient_choices_version_;
      d.log_.push_back(message);
      if (apply_best && !d.orient_choices_.empty()) d.pick_orient_candidate(0);
    };
  });
}

const std::vector<Document::OrientChoice>& Document::orient_candidates() const {
  static const std::vector<OrientChoice> none;
  return orient_choices_model_ == model_path_ ? orient_choices_ : none;
}

void Document::pick_orient_candidate(size_t index) {
  const std::vector<OrientChoice>& list = orient_candidates();
  if (index >= list.size())
    throw Error(ErrorKind::BadInput, "stable pose " + std::to_string(index + 1) + " is not in the list (" +
                                         std::to_string(list.size()) + " shown; Optimise orientation lists them)");
  set_rotation(list[index].rotate_deg);
}

bool Document::place_on_face(uint32_t face, const Vec3d& build_point) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  if (face >= placed_.faces.size())
    throw Error(ErrorKind::BadInput, "place on face: face " + std::to_string(face) + " is not on the model");
  const Vec3d n = placed_.face_normal(face);
  if (!(norm(n) > 0)) throw Error(ErrorKind::BadInput, "place on face: face " + std::to_string(face) + " has no area");
  const OrientOptions opt = orient_options(settings_);
  const RestingPoses rp = resting_poses(placed_, opt.flat_tol_mm);
  Vec3d up = normalized(n) * -1.0;
  bool snapped = false;
  // A face a few degrees off the hull facet it lies on (a slightly domed base, a
  // fillet's last triangle) would leave the part tipped onto that facet's edge;
  // the facet's own pose rests flat. Only the facet under the click counts: the
  // point must lie on its plane, within the tolerance of a pose off by snap_deg.
  if (const auto k = snap_to_resting_pose(rp, up, opt.snap_deg)) {
    const HullFacet& f = rp.facets[rp.poses[*k].facet];
    const double below = f.offset - dot(f.normal, build_point - rp.origin);
    const double reach = std::max(4 * opt.flat_tol_mm, std::sqrt(f.area) * std::sin(deg_to_rad(opt.snap_deg)));
    if (below >= -opt.flat_tol_mm && below <= reach) {
      up = rp.poses[*k].up;
      snapped = true;
    }
  }
  double alpha = 0, beta = 0;
  orient_angles_from_up(up, alpha, beta);
  set_rotation(compose_orientation(settings_.model.rotate_deg, alpha, beta));
  log_.push_back(snapped ? "place on face: resting on the hull facet under the click (a stable pose)"
                         : "place on face: the clicked face points down");
  return snapped;
}

}  // namespace curvy::studio
