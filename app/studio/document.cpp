#include "document.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "curvy/pipeline/support_figures.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/saliency/saliency.hpp"
#include "curvy/settings/schema.hpp"
#include "rotation.hpp"

namespace fs = std::filesystem;

namespace curvy::studio {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// What an orientation step found, folded into the settings' rotation.
struct OrientOutcome {
  std::array<double, 3> rotate_deg{};
  double before = 0, after = 0;
  std::string message;
};

OrientOutcome orient_step(TriangleMesh placed, const std::vector<float>& q, const Settings& s,
                          const Progress& progress) {
  const OrientResult r = orient_placed_mesh(placed, q, s, progress);
  return {compose_orientation(s.model.rotate_deg, r.alpha, r.beta), r.cost_initial, r.cost, orient_message(r)};
}

const std::vector<float> kEmpty;
}  // namespace

const char* job_name(JobKind k) {
  switch (k) {
    case JobKind::Open: return "open";
    case JobKind::Orient: return "optimise orientation";
    case JobKind::Generate: return "generate supports";
    case JobKind::LayerView: return "layer view";
    case JobKind::OrientPreview: return "orientation preview";
    case JobKind::Inject: return "inject into G-code";
    case JobKind::None: break;
  }
  return "none";
}

bool preemptible(JobKind k) { return k == JobKind::LayerView || k == JobKind::OrientPreview; }

// A generation's G-code and the figures read off it, into the preview (when the G-code is
// ready, and again with the baseline when the job is done).
void set_gcode(SupportPreview& v, const std::shared_ptr<const GcodeOutput>& gcode, const PatternStats& stats,
               double gcode_seconds) {
  v.gcode = gcode;
  v.stats = stats;
  v.filament_g = gcode->stats.filament_g;
  v.print_time_s = gcode->stats.print_time_s;
  v.support_filament_mm = stats.print.support_filament_mm;
  v.object_filament_mm = gcode->stats.filament_mm - stats.print.support_filament_mm;
  v.gcode_seconds = gcode_seconds;
}

Document::Document() {
  // The Studio is for designing supports: supports are on (curvy), as `curvy slice --supports`.
  settings_.support.mode = SupportMode::Curvy;
}

Document::~Document() { stop(); }

void Document::stop() {
  if (cancel_) cancel_->cancel();
  if (worker_.joinable()) worker_.join();
}

void Document::set_setting(const std::string& key, const std::string& value) {
  apply_setting(settings_, key, value);  // throws Error(BadSettings) naming the key
  ++settings_version_;
  if (key.rfind("model.", 0) == 0 || key.rfind("printer.bed_", 0) == 0 || key == "printer.max_z") replace();
  preview_stale_ = preview_ != nullptr;
}

void Document::start_open(const fs::path& path, bool unsaved) {
  struct Loaded {
    fs::path model;
    TriangleMesh mesh;
    std::vector<float> q, saliency;
    Settings settings;
    bool project = false;
    std::optional<TriangleMesh> refined;  ///< a project's refined mesh
    std::vector<std::string> messages;
  };
  if (!model_defaults_) model_defaults_ = settings_.model;
  Settings current = settings_;
  // A new mesh never inherits the last model's placement (a project brings its own).
  current.model.scale = model_defaults_->scale;
  current.model.up = model_defaults_->up;
  current.model.rotate_deg = model_defaults_->rotate_deg;
  run_job(JobKind::Open, [path, current, unsaved](const Progress& progress) -> Apply {
    auto l = std::make_shared<Loaded>();
    l->model = path;
    l->settings = current;
    if (lower_ext(path) == ".json") {
      Project p = load_project(path);
      l->model = p.model;
      l->q = std::move(p.quality);
      l->settings = p.settings;
      l->project = true;
      l->refined = std::move(p.mesh);
    }
    progress("load", 0);
    std::vector<std::string> read_notes;
    MeshReadOptions ro;
    ro.notes = &read_notes;
    l->mesh = l->refined ? std::move(*l->refined) : load_mesh(l->model, ro);
    progress("validate", 0);
    const ValidationReport rep = validate_and_repair(l->mesh, l->model.string());
    l->messages = std::move(read_notes);
    for (auto& m : rep.messages()) l->messages.push_back(std::move(m));
    // Saliency is the baseline Q and the display of the saliency view (Sec. 3.2).
    l->saliency = mesh_saliency(l->mesh, {}, progress);
    const size_t n = l->mesh.vertices.size();
    if (l->q.empty()) l->q = l->mesh.quality.size() == n ? l->mesh.quality : l->saliency;
    if (l->q.size() != n)
      throw Error(ErrorKind::BadInput, path.string() + ": the project's quality has " + std::to_string(l->q.size()) +
                                           " values but the model has " + std::to_string(n) +
                                           " vertices; was the model file changed?");
    l->mesh.quality.clear();
    return [l, unsaved](Document& d) {
      d.settings_ = l->settings;
      d.model_has_units_ = lower_ext(l->model) == ".3mf";
      d.rot_undo_.clear();
      d.rot_redo_.clear();
      d.orient_preview_.reset();
      d.model_path_ = l->model;
      d.field_ = std::make_unique<QualityField>(l->mesh, l->q, l->saliency);
      d.mesh_version_ = d.field_->mesh_version();
      d.file_ = std::move(l->mesh);
      d.engine_ = std::make_shared<Engine>();  // a new model: a new session
      d.stroke_open_ = false;
      d.preview_.reset();
      d.preview_stale_ = false;
      d.orient_before_ = d.orient_after_ = -1;
      d.log_.push_back("opened " + l->model.string() + " (" + std::to_string(d.file_.faces.size()) + " faces)");
      for (auto& m : l->messages) d.log_.push_back(m);
      d.replace();
      d.bump_quality();
      d.mark_saved();
      if (unsaved) d.saved_quality_ = ~uint64_t(0);
    };
  });
}

void Document::mark_saved() {
  saved_quality_ = quality_version_;
  saved_geometry_ = geometry_version_;
  saved_settings_ = settings_version_;
}

void Document::replace(bool keep_preview) {
  // Supports of another placement would float in the wrong place: they go with it
  // (not after a refinement, which keeps the surface and so the placement).
  if (!keep_preview) {
    preview_.reset();
    preview_stale_ = false;
    layer_debug_.reset();
  }
  caster_.reset();
  placed_ = file_;
  placed_.quality.clear();
  std::string placement_error;
  if (!placed_.vertices.empty()) {
    PlacementOptions po = placement_options(settings_);
    try {
      place_on_bed(placed_, po);
    } catch (const Error& e) {
      // Show it anyway (generating reports the same error); centred on the bed by hand.
      log_.push_back(std::string("placement: ") + e.what());
      placement_error = e.what();
      placed_ = file_;
      po.bed_x_mm = po.bed_y_mm = po.max_z_mm = 1e12;
      po.center = false;
      place_on_bed(placed_, po);
      const BBox3d b = placed_.bbox();
      const Vec3d shift{settings_.printer.bed_x / 2 - (b.min.x + b.max.x) / 2,
                        settings_.printer.bed_y / 2 - (b.min.y + b.max.y) / 2, 0};
      for (Vec3d& v : placed_.vertices) v += shift;
    }
  }
  compute_normals();
  rebuild_caster();
  to_placed_ = fit_affine_map(file_.vertices, placed_.vertices);
  to_file_ = to_placed_ ? to_placed_->inverse() : std::nullopt;
  ++geometry_version_;
  if (!keep_preview) check_placement(placement_error);
}

void Document::compute_normals() {
  normals_.assign(placed_.vertices.size(), Vec3d{});
  for (size_t f = 0; f < placed_.faces.size(); ++f) {
    const Vec3d n = placed_.face_normal(f);  // area weighted
    for (uint32_t v : placed_.faces[f]) normals_[v] += n;
  }
  for (Vec3d& n : normals_) {
    const double len = norm(n);
    n = len > 0 ? n / len : Vec3d{0, 0, 1};
  }
}

void Document::rebuild_caster() {
  pick_mesh_ = placed_;
  caster_ = std::make_unique<RayCaster>(pick_mesh_);
  caster_stale_ = false;
}

void Document::sync_mesh() {
  if (!field_ || field_->mesh_version() == mesh_version_) return;
  file_ = field_->mesh();
  mesh_version_ = field_->mesh_version();
  if (!to_placed_) return replace(true);
  // A refinement, its undo or redo: the old vertices stay where they are, new ones follow
  // the placement's map (same surface, so the same placement).
  const size_t n = std::min(placed_.vertices.size(), file_.vertices.size());
  placed_.vertices.resize(n);
  for (size_t v = n; v < file_.vertices.size(); ++v) placed_.vertices.push_back(to_placed_->apply(file_.vertices[v]));
  placed_.faces = file_.faces;
  compute_normals();
  // Picking during a stroke stays on the mesh it was built for (the same surface); the
  // ray caster is rebuilt once the stroke ends, not after every dab.
  if (stroke_open_) caster_stale_ = true;
  else rebuild_caster();
  ++geometry_version_;
}

const std::vector<float>& Document::saliency() const { return field_ ? field_->baseline() : kEmpty; }

void Document::bump_quality() {
  ++quality_version_;
  if (!in_history_) rot_redo_.clear();
  preview_stale_ = preview_ != nullptr;
}

void Document::save_quality(const fs::path& ply) const {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  write_ply(field_->mesh_with_quality(), ply);
}

Project Document::project_snapshot() const {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  Project p{model_path_, field_->values(), settings_, std::nullopt};
  if (field_->mesh_refined()) p.mesh = field_->mesh();  // no file holds the refined mesh
  return p;
}

void Document::save_project(const fs::path& path) const { curvy::save_project(path, project_snapshot()); }

void Document::export_gcode(const fs::path& path) const {
  if (!preview_) throw Error(ErrorKind::BadInput, "nothing generated yet; press Generate first");
  const auto g = preview_->gcode;  // an immutable snapshot: a running generation does not touch it
  if (!g)
    throw Error(ErrorKind::BadInput, "the G-code is not written yet (generation still running, or cancelled); "
                                     "wait for it or press Generate");
  write_file_atomically(path, [&](std::ostream& out) { out << g->text; }, true);
}

std::optional<RayHit> Document::pick(const Vec3d& origin, const Vec3d& dir, double t_min) const {
  if (!caster_) return std::nullopt;
  return caster_->cast(origin, dir, 1e300, t_min);
}

Vec3d Document::file_point(const RayHit& hit) const {
  if (caster_stale_ && to_file_) return to_file_->apply(hit.point);  // hit.face is of pick_mesh_
  const Face& f = file_.faces[hit.face];
  return file_.vertices[f[0]] * (1 - hit.u - hit.v) + file_.vertices[f[1]] * hit.u + file_.vertices[f[2]] * hit.v;
}

std::vector<char> Document::faces_needing_support() const {
  return curvy::faces_needing_support(placed_, settings_.support.overhang_angle_deg);
}

const std::vector<float>& Document::quality() const { return field_ ? field_->values() : kEmpty; }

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

bool Document::undo() {
  end_stroke();
  if (!field_) return false;
  // One timeline: a rotation recorded after every stroke still on Q's stack goes first
  // (or when Q has nothing left, e.g. its oldest steps were dropped by the history limit).
  if (!rot_undo_.empty() && (rot_undo_.back().q_depth >= field_->undo_depth() || !field_->can_undo())) {
    rot_redo_.push_back({settings_.model.rotate_deg, field_->undo_depth()});
    apply_rotation(rot_undo_.back().rotate_deg);
    rot_undo_.pop_back();
    return true;
  }
  in_history_ = true;
  const bool done = field_->undo();
  if (done) {
    sync_mesh();  // the stroke's refinement goes with it (placed under the current rotation)
    bump_quality();
  }
  in_history_ = false;
  return done;
}

bool Document::redo() {
  end_stroke();
  if (!field_) return false;
  if (!rot_redo_.empty() && (rot_redo_.back().q_depth <= field_->undo_depth() || !field_->can_redo())) {
    rot_undo_.push_back({settings_.model.rotate_deg, field_->undo_depth()});
    apply_rotation(rot_redo_.back().rotate_deg);
    rot_redo_.pop_back();
    return true;
  }
  in_history_ = true;
  const bool done = field_->redo();
  if (done) {
    sync_mesh();
    bump_quality();
  }
  in_history_ = false;
  return done;
}

void Document::reset_to_saliency() {
  end_stroke();
  if (field_ && field_->reset_to_baseline() > 0) bump_quality();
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

void Document::start_layer_view(size_t layer) {
  if (!preview_ || preview_->mode != SupportMode::Curvy || !engine_->session) return;
  const std::shared_ptr<Engine> engine = engine_;
  const uint64_t id = preview_->id;
  run_job(JobKind::LayerView, [engine, layer, id](const Progress& progress) -> Apply {
    // Only the layer newly asked for runs again (Session::set_debug_layers).
    engine->session->set_debug_layers({layer});
    engine->session->ensure(Step::SupportPattern, progress);
    std::shared_ptr<const CurvyLayerDebug> debug;
    for (const CurvyLayerDebug& l : engine->session->support_paths()->debug)
      if (l.index == layer) debug = std::make_shared<const CurvyLayerDebug>(l);
    return [debug, id](Document& d) {
      if (d.preview_ && d.preview_->id == id) d.layer_debug_ = debug;
    };
  });
}

void Document::start_generate() {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  if (!can_start(JobKind::Generate)) throw Error(ErrorKind::BadInput, std::string("'") + job_name(status().kind) +
                                                   "' is still running; wait for it or press Cancel");
  Settings s = settings_;
  if (s.support.mode == SupportMode::None) s.support.mode = SupportMode::Curvy;
  s.quality.source = QualitySourceKind::File;  // the painted Q is the truth
  validate_settings(s);       // a bad combination is reported before any work
  // Q per vertex of the model file's mesh, which is the session's model (same indexing).
  auto q = std::make_shared<std::vector<float>>(field_->values());
  auto placed = std::make_shared<TriangleMesh>(placed_);
  std::shared_ptr<TriangleMesh> model;  // for a new session, or the refined mesh for the kept one
  const uint64_t mv = field_->mesh_version();
  const bool new_mesh = engine_->session && engine_->mesh_version != mv;
  if (!engine_->session || new_mesh) {
    model = std::make_shared<TriangleMesh>(file_);
    model->quality = *q;
  }
  const std::shared_ptr<Engine> engine = engine_;
  const uint64_t qv = quality_version_;
  const uint64_t id = ++preview_serial_;
  run_job(JobKind::Generate, [=, this](const Progress& progress) mutable -> Apply {
    const double t0 = now_s();
    std::optional<OrientOutcome> o;
    if (s.orient.mode == OrientMode::Auto) {  // orient here, so the view shows what is sliced
      o = orient_step(*placed, *q, s, progress);
      s.model.rotate_deg = o->rotate_deg;
    }
    s.orient.mode = OrientMode::None;  // the rotation is in model.rotate_deg
    if (!engine->session) {
      engine->session = std::make_unique<Session>(SessionModel{std::move(*model), ""}, s);
      engine->quality_version = qv;
      engine->mesh_version = mv;
    } else {
      engine->session->set_settings(s);  // stales only the steps reading a changed key
    }
    Session& session = *engine->session;
    if (new_mesh) {  // refined (or undone): the slices stay, the pattern re-runs
      session.set_model_mesh(std::move(*model), *q);
      engine->mesh_version = mv;
      engine->quality_version = qv;
    } else if (engine->quality_version != qv) {
      session.set_quality(*q);  // a stroke: the support pattern only
      engine->quality_version = qv;
    }
    // 1. The paths, shown as soon as the pattern is done: straight from the Session's
    //    snapshots, without writing the G-code and reading it back.
    session.ensure(Step::SupportPattern, progress);
    const double t_pattern = now_s();
    progress("preview", 0);
    const GcodeOptions go = gcode_options(s);
    const auto object = session.object_toolpaths();
    const auto pattern = session.support_paths();
    const auto regions = session.support_regions();
    if (engine->view_object != object) {  // the object's paths change with geometry and print settings only
      auto layers = std::make_shared<std::vector<LayerPaths>>(object->layers.size());
      for (size_t i = 0; i < object->layers.size(); ++i) {
        LayerPaths& l = (*layers)[i];
        l.layer = int(i);
        l.z_mm = object->layers[i].print_z;
        l.height_mm = object->layers[i].height_mm;
        append_layer_paths(l, object->layers[i].groups, go.filament_diameter_mm);
      }
      engine->object_layers = std::move(layers);
      engine->view_object = object;
    }
    auto p = std::make_shared<SupportPreview>();
    p->id = id;
    p->quality_version = qv;
    p->mode = s.support.mode;
    p->object_layers = engine->object_layers;
    p->regions = regions;
    p->layers.resize(object->layers.size());
    for (size_t i = 0; i < object->layers.size(); ++i) {
      LayerPaths& l = p->layers[i];
      l.layer = int(i);
      l.z_mm = object->layers[i].print_z;
      l.height_mm = object->layers[i].height_mm;
      if (i < pattern->groups.size() && pattern->groups[i]) append_layer_paths(l, *pattern->groups[i], go.filament_diameter_mm);
    }
    p->messages = session.sliced()->messages;
    p->view_seconds = now_s() - t0;
    const double t_view = now_s();
    post([p, o, qv](Document& d) {
      if (o) {
        d.settings_.model.rotate_deg = o->rotate_deg;
        d.orient_before_ = o->before;
        d.orient_after_ = o->after;
        d.log_.push_back(o->message);
        d.replace();
      }
      d.preview_ = std::make_unique<SupportPreview>(*p);
      d.preview_stale_ = d.quality_version_ != qv;
      d.layer_debug_.reset();
    });
    generate_yields_ = true;  // from here on only the G-code and figures run: a newer design preempts them

    // 2. The G-code (Export) and its figures.
    session.ensure(Step::GCode, progress);
    const double t_gcode = now_s();
    const auto gcode = session.gcode();
    const auto sliced = session.sliced();
    const TriangleMesh& mesh = sliced->mesh;
    PatternStats stats;
    stats.print = print_figures(gcode->stats, go);
    stats.contact = support_contact(regions->support, pattern->groups, mesh, *q);
    stats.paths = support_path_figures(pattern->groups);
    stats.ready = true;
    const double gcode_seconds = now_s() - t0;
    // The G-code can be exported now, as `curvy slice` would have written it; the
    // baseline's figures follow.
    post([=](Document& d) {
      if (d.preview_ && d.preview_->id == id) set_gcode(*d.preview_, gcode, stats, gcode_seconds);
    });

    // 3. The baseline zigzag over the same regions (kept while they and the settings stay:
    //    after a stroke only its contact on the new Q is measured again).
    progress("baseline zigzag", 0);
    PatternStats baseline = stats;
    if (s.support.mode != SupportMode::Zigzag) {
      const auto values = settings_values(s);
      if (engine->baseline_regions != regions || engine->baseline_object != object ||
          engine->baseline_settings != values) {
        engine->baseline = zigzag_baseline(s, *object, *regions, progress);
        engine->baseline_regions = regions;
        engine->baseline_object = object;
        engine->baseline_settings = values;
      }
      baseline.print = print_figures(engine->baseline.stats, go);
      baseline.contact = support_contact(regions->support, engine->baseline.paths->groups, mesh, *q);
      baseline.paths = support_path_figures(engine->baseline.paths->groups);
    }
    std::array<size_t, kSteps> runs{};
    for (size_t k = 0; k < kSteps; ++k) runs[k] = session.runs(Step(k));
    char line[200];
    std::snprintf(line, sizeof line,
                  "support pattern: %zu layers placed; paths shown after %.2f s (pipeline %.2f s), G-code %.2f s, "
                  "figures and baseline %.2f s",
                  pattern->layers_placed, p->view_seconds, t_pattern - t0, t_gcode - t_view, now_s() - t_gcode);
    const std::string message = line;
    const double seconds = now_s() - t0;
    return [=](Document& d) {
      d.log_.push_back(message);
      char msg[160];
      std::snprintf(msg, sizeof msg, "generated %zu layers in %.2f s", p->layers.size(), seconds);
      d.log_.push_back(msg);
      if (!d.preview_ || d.preview_->id != id) return;  // replaced meanwhile (a new placement)
      SupportPreview& v = *d.preview_;
      set_gcode(v, gcode, stats, gcode_seconds);
      v.baseline = baseline;
      v.step_runs = runs;
      v.seconds = seconds;
      for (const auto& m : p->messages) d.log_.push_back(m);
    };
  });
}

void Document::run_job(JobKind kind, std::function<Apply(const Progress&)> work) {
  const bool yielding = kind == JobKind::Generate && generate_yields_;
  if (busy() && (preemptible(status().kind) || yielding)) {  // a preview gives way: cancelled, its result dropped
    cancel_->cancel();
    worker_.join();
    std::lock_guard lock(mutex_);
    status_ = JobStatus{};
    apply_ = nullptr;
    if (!yielding) posted_.clear();  // a generation's posted paths are still the newest shown
  }
  generate_yields_ = false;
  if (busy()) throw Error(ErrorKind::BadInput, std::string("'") + job_name(status().kind) +
                                                   "' is still running; wait for it or press Cancel");
  if (worker_.joinable()) worker_.join();
  cancel_ = std::make_unique<CancelToken>();
  {
    std::lock_guard lock(mutex_);
    status_ = JobStatus{kind, "start", 0, 0};
    finished_ = false;
    apply_ = nullptr;
    error_.clear();
    started_ = now_s();
  }
  Progress progress;
  progress.cancel = cancel_.get();
  progress.report = [this](std::string_view stage, double fraction) {
    std::lock_guard lock(mutex_);
    status_.stage = std::string(stage);
    status_.fraction = fraction;
  };
  worker_ = std::thread([this, work = std::move(work), progress] {
    Apply apply;
    std::string error;
    try {
      apply = work(progress);
    } catch (const Cancelled&) {
      error = "cancelled";
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown error";
    }
    {
      std::lock_guard lock(mutex_);
      apply_ = std::move(apply);
      error_ = std::move(error);
      finished_ = true;
    }
    if (wake_) wake_();
  });
}

void Document::post(Apply apply) {
  {
    std::lock_guard lock(mutex_);
    posted_.push_back(std::move(apply));
  }
  if (wake_) wake_();
}

void Document::cancel() {
  if (cancel_) cancel_->cancel();
}

bool Document::busy() const {
  std::lock_guard lock(mutex_);
  return status_.kind != JobKind::None;
}

JobStatus Document::status() const {
  std::lock_guard lock(mutex_);
  JobStatus s = status_;
  if (s.kind != JobKind::None) s.seconds = now_s() - started_;
  return s;
}

std::string Document::poll() {
  Apply apply;
  std::string error;
  JobKind kind = JobKind::None;
  std::vector<Apply> posted;
  {
    std::lock_guard lock(mutex_);
    posted.swap(posted_);
  }
  for (Apply& a : posted) {
    try {
      a(*this);
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  {
    std::lock_guard lock(mutex_);
    if (status_.kind == JobKind::None || !finished_) return "";
    apply = std::move(apply_);
    error = std::move(error_);
    kind = status_.kind;
    status_ = JobStatus{};
  }
  worker_.join();
  if (!error.empty()) return std::string(job_name(kind)) + ": " + error;
  try {
    if (apply) apply(*this);
  } catch (const std::exception& e) {
    return std::string(job_name(kind)) + ": " + e.what();
  }
  return "";
}

}  // namespace curvy::studio
