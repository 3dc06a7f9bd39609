// The Document's quality editor (paper Sec. 3.2): strokes of dabs on the model (refining
// coarse faces under the brush), the fills, undo and redo, and the reset to saliency.
#include "curvy/core/error.hpp"
#include "document.hpp"

namespace curvy::studio {

void Document::begin_stroke() {
  if (!field_ || stroke_open_) return;
  field_->begin_group("paint stroke");
  stroke_open_ = true;
  stroke_faces_added_ = 0;
  stroke_refine_s_ = 0;
  stroke_limit_logged_ = false;
}

void Document::dab(const Vec3d& file_center, double radius_mm, float value, double strength, BrushMode mode) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  BrushStroke s;
  s.center = file_center;
  s.radius = radius_mm / mm_per_unit();  // the field lives in the file's units
  s.value = value;
  s.strength = strength;
  s.mode = mode;
  s.falloff = brush_.falloff;
  // Directions of the build (view, +Z) in the file's coordinates, where the field lives.
  if (brush_.shape == BrushShape::Circle && to_file_) {
    s.shape = BrushShape::Circle;
    s.view_dir = normalized(to_file_->apply_linear(brush_.view_dir));
    s.visible_only = brush_.visible_only;
  }
  if (brush_.overhangs_only) {
    OverhangFilter o;
    o.up = to_file_ ? normalized(to_file_->apply_linear({0, 0, 1})) : Vec3d{0, 0, 1};
    o.phi_t_rad = deg_to_rad(settings_.support.overhang_angle_deg);
    o.bed_level = std::numeric_limits<double>::infinity();
    for (const Vec3d& v : file_.vertices) o.bed_level = std::min(o.bed_level, dot(v, o.up));
    o.bed_tol = kOnBedTolMm / mm_per_unit();
    s.overhangs_only = o;
  }
  // Coarse faces under the rim are split to radius / 3 first (refine.hpp), so the
  // stroke changes Q where it is and nowhere else.
  if (brush_.refine) s.refine_edge = s.radius * brush_.refine_per_radius;
  const size_t changed = field_->brush(s);
  const RefineReport& r = field_->last_refinement();
  stroke_faces_added_ += r.faces_added;
  stroke_refine_s_ += r.seconds;
  if (!r.limit_message.empty() && !stroke_limit_logged_) {
    log_.push_back("refinement: " + r.limit_message);
    stroke_limit_logged_ = true;
  }
  const bool refined = field_->mesh_version() != mesh_version_;
  sync_mesh();
  if (changed > 0 || refined) bump_quality();
}

void Document::end_stroke() {
  if (!field_ || !stroke_open_) return;
  field_->end_group();
  stroke_open_ = false;
  if (caster_stale_) rebuild_caster();
  if (stroke_faces_added_ > 0) {
    char line[200];
    std::snprintf(line, sizeof line, "refined %zu faces under the stroke in %.1f ms (the mesh has %zu faces)",
                  stroke_faces_added_, 1e3 * stroke_refine_s_, file_.faces.size());
    log_.push_back(line);
  }
}

void Document::fill_by_angle(uint32_t face, double max_angle_deg, float value) {
  end_stroke();
  // Same faces as the file mesh (placement moves vertices only), and angles survive placement.
  if (field_ && field_->fill_by_angle(face, max_angle_deg, value) > 0) bump_quality();
}

void Document::fill_planar(uint32_t face, float value) {
  end_stroke();
  if (field_ && field_->fill_planar_face(face, value) > 0) bump_quality();
}

// One step along the one timeline of strokes and rotations, back (undo) or forward (redo).
// A rotation recorded after every stroke still on Q's stack goes first going back, and last
// going forward (or whenever Q has no step left that way, e.g. its oldest steps were dropped
// by the history limit).
bool Document::history_step(bool back) {
  end_stroke();
  if (!field_) return false;
  std::vector<RotationStep>& from = back ? rot_undo_ : rot_redo_;
  std::vector<RotationStep>& to = back ? rot_redo_ : rot_undo_;
  const size_t depth = field_->undo_depth();
  const bool q_can = back ? field_->can_undo() : field_->can_redo();
  if (!from.empty() && (!q_can || (back ? from.back().q_depth >= depth : from.back().q_depth <= depth))) {
    to.push_back({settings_.model.rotate_deg, depth});
    apply_rotation(from.back().rotate_deg);
    from.pop_back();
    return true;
  }
  in_history_ = true;
  const bool done = back ? field_->undo() : field_->redo();
  if (done) {
    sync_mesh();  // a stroke's refinement goes and comes with it (placed under the current rotation)
    bump_quality();
  }
  in_history_ = false;
  return done;
}

bool Document::undo() { return history_step(true); }

bool Document::redo() { return history_step(false); }

void Document::reset_to_saliency() {
  end_stroke();
  if (field_ && field_->reset_to_baseline() > 0) bump_quality();
}

}  // namespace curvy::studio
