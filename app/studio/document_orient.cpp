// The Document's orientation: Optimise (and its ω preview), the stable poses the
// Orientation section shows as thumbnails, "Place on face" and the rotation by hand. Each
// turns the model through model.rotate_deg, one undo step, in the same timeline as the strokes.
#include <algorithm>
#include <cmath>

#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/orient/stable_poses.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "document.hpp"
#include "document_jobs.hpp"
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

void Document::start_orient() {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  const Settings s = settings_;
  auto placed = std::make_shared<TriangleMesh>(placed_);
  auto q = std::make_shared<std::vector<float>>(field_->values());
  run_job(JobKind::Orient, [s, placed, q](const Progress& progress) -> Apply {
    const OrientOutcome o = orient_step(*placed, *q, s, progress);
    return [o](Document& d) {
      d.push_rotation_undo();
      d.settings_.model.rotate_deg = o.rotate_deg;
      d.orient_before_ = o.before;
      d.orient_after_ = o.after;
      d.log_.push_back(o.message);
      d.replace();
    };
  });
}

void Document::push_rotation_undo() {
  if (!field_) return;
  rot_undo_.push_back({settings_.model.rotate_deg, field_->undo_depth()});
  rot_redo_.clear();
}

void Document::apply_rotation(const std::array<double, 3>& rotate_deg) {
  settings_.model.rotate_deg = rotate_deg;
  orient_before_ = orient_after_ = -1;
  orient_preview_.reset();
  replace();
}

void Document::set_rotation(const std::array<double, 3>& rotate_deg) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  for (double a : rotate_deg)
    if (!std::isfinite(a)) throw Error(ErrorKind::BadInput, "rotation: the angles must be finite numbers of degrees");
  if (rotate_deg == settings_.model.rotate_deg) return;
  end_stroke();
  push_rotation_undo();
  apply_rotation(rotate_deg);
}

void Document::lay_flat(uint32_t face) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  if (face >= placed_.faces.size())
    throw Error(ErrorKind::BadInput, "lay flat: face " + std::to_string(face) + " is not on the model");
  const Vec3d n = placed_.face_normal(face);
  if (!(norm(n) > 0)) throw Error(ErrorKind::BadInput, "lay flat: face " + std::to_string(face) + " has no area");
  // The up direction of the optimiser's rotation (Sec. 3.3) opposite the face's normal:
  // the face then points down and placement drops the model onto it.
  double alpha = 0, beta = 0;
  orient_angles_from_up(n * -1.0, alpha, beta);
  set_rotation(compose_orientation(settings_.model.rotate_deg, alpha, beta));
}

void Document::start_orient_preview(double omega) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  if (!(omega >= 0 && omega <= 1)) throw Error(ErrorKind::BadInput, "orientation preview: omega is in [0, 1]");
  Settings s = settings_;
  s.orient.omega = omega;
  auto placed = std::make_shared<TriangleMesh>(placed_);
  auto q = std::make_shared<std::vector<float>>(field_->values());
  const uint64_t gv = geometry_version_;
  run_job(JobKind::OrientPreview, [s, placed, q, omega, gv](const Progress& progress) -> Apply {
    const OrientOutcome o = orient_step(*placed, *q, s, progress);
    // The candidate placed as Apply would place it, for the view's ghost.
    Settings placed_s = s;
    placed_s.model.rotate_deg = o.rotate_deg;
    return [o, omega, gv, placed_s](Document& d) {
      if (d.geometry_version_ != gv) return;  // turned meanwhile: this optimum is of another placement
      auto mesh = std::make_shared<TriangleMesh>(d.file_);
      mesh->quality.clear();
      try {
        place_on_bed(*mesh, placement_options(placed_s));
      } catch (const Error&) {
        mesh.reset();  // does not fit the bed: no ghost (Apply reports it)
      }
      OrientPreview p{omega, o.rotate_deg, o.before, o.after, nullptr, {}};
      if (mesh) {
        p.normals.assign(mesh->vertices.size(), Vec3d{});
        for (size_t f = 0; f < mesh->faces.size(); ++f)
          for (uint32_t v : mesh->faces[f]) p.normals[v] += mesh->face_normal(f);
        for (Vec3d& n : p.normals) n = norm(n) > 0 ? n * (1.0 / norm(n)) : Vec3d{0, 0, 1};
        p.mesh = std::move(mesh);
      }
      d.orient_preview_ = std::move(p);
    };
  });
}

void Document::apply_orient_preview() {
  if (!orient_preview_) throw Error(ErrorKind::BadInput, "no orientation preview to apply");
  const OrientPreview p = *orient_preview_;
  settings_.orient.omega = p.omega;
  set_rotation(p.rotate_deg);
  orient_before_ = p.before;
  orient_after_ = p.after;
}

}  // namespace curvy::studio
