#include "document.hpp"
#include "document_jobs.hpp"


#include <algorithm>
#include <chrono>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/saliency/saliency.hpp"
#include "curvy/settings/schema.hpp"
#include "rotation.hpp"

namespace fs = std::filesystem;

namespace curvy::studio {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

OrientOutcome orient_step(TriangleMesh placed, const std::vector<float>& q, const Settings& s,
                          const Progress& progress) {
  const OrientResult r = orient_placed_mesh(placed, q, s, progress);
  return {compose_orientation(s.model.rotate_deg, r.alpha, r.beta), r.cost_initial, r.cost, orient_message(r)};
}

namespace {

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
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
