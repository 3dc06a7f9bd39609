#pragma once
// The Studio's one door to the library: the open model, its quality field Q,
// the settings, and the long jobs (open, orient, generate) on a worker thread.
// The UI never calls a pipeline function itself. Generation goes through one
// pipeline Session per open model (curvy/pipeline/session.hpp), kept between
// generations: after a paint stroke only the support pattern is recomputed,
// and of it only the layers the change reaches. The Session is touched only
// by the worker thread (jobs run one at a time), as its thread rule asks.
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "curvy/analysis/layer_paths.hpp"
#include "curvy/core/progress.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/raycast.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/pipeline/support_figures.hpp"
#include "curvy/quality/quality_field.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/render/render.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy::studio {

/// The long operations; one runs at a time.
enum class JobKind { None, Open, Orient, Generate, LayerView, OrientPreview, Inject };
/// Jobs that only show something (the layer view's fields, the ω preview): another
/// job cancels them instead of waiting for them.
bool preemptible(JobKind k);
const char* job_name(JobKind k);

/// What the UI shows about the running job.
struct JobStatus {
  JobKind kind = JobKind::None;
  std::string stage;      ///< the library's stage name ("slice", "support_pattern", ...)
  double fraction = 0;    ///< of the current stage
  double seconds = 0;     ///< since the job started
};

/// Figures of one support pattern for the stats panel (curvy/pipeline/support_figures.hpp).
struct PatternStats {
  bool ready = false;     ///< false until the G-code (and for the baseline its zigzag) is written
  PrintFigures print;     ///< support material, total material, the G-code's time estimate
  SupportContact contact; ///< support contact area, and the part on Q > 0.5
  SupportPathFigures paths;  ///< how the support is broken up: paths per layer, stubs
};

/// The result of the last generation, for the 3D view, the layer slider and the stats panel.
/// Shown as soon as the support pattern is done; the G-code and the figures follow
/// on the same job (gcode is null until then).
struct SupportPreview {
  uint64_t id = 0;                  ///< which generation (the job fills in the rest by it)
  SupportMode mode = SupportMode::Curvy;
  /// The support's extrusions per layer (every layer, with its z), straight from the
  /// Session's pattern snapshot (analysis/layer_paths.hpp append_layer_paths).
  std::vector<LayerPaths> layers;
  /// The object's, per layer; shared between generations while the object paths stay.
  std::shared_ptr<const std::vector<LayerPaths>> object_layers;
  std::shared_ptr<const SupportRegions> regions;   ///< S, T, C, E per layer (the layer view)
  std::shared_ptr<const GcodeOutput> gcode;  ///< the Session's G-code (Export writes it); null while it is written
  double filament_g = 0, print_time_s = 0;
  double support_filament_mm = 0, object_filament_mm = 0;
  PatternStats stats;     ///< this generation's pattern
  PatternStats baseline;  ///< the plain zigzag over the same regions (the paper's baseline)
  double view_seconds = 0;          ///< wall time until the paths could be shown
  double gcode_seconds = 0;         ///< until the G-code could be exported (0: not yet)
  double seconds = 0;               ///< wall time of the job
  std::vector<std::string> messages;
  /// The Session's run counters (Session::runs) after this generation: which steps it re-ran.
  std::array<size_t, kSteps> step_runs{};
  uint64_t quality_version = 0;  ///< Document::quality_version() of the Q it was generated from
};

/// What the Studio tells a user about a freshly placed model (PrusaSlicer's import checks).
struct ModelAdvice {
  std::string fit_warning;      ///< "" or why the model does not fit the bed, and by how much
  std::string scale_hint;       ///< "" or why the size looks wrong (a file without units, tiny)
  std::vector<std::pair<std::string, double>> scale_offers;  ///< button label, model.scale to set
  bool offer_y_up = false;      ///< a graphics format (OBJ, PLY) still placed Z-up
};

/// How a dab reaches the surface, besides radius, value and strength (the tools panel).
struct BrushOptions {
  BrushShape shape = BrushShape::Sphere;
  bool overhangs_only = false;      ///< only faces needing support in the current placement
  bool visible_only = true;         ///< circle: only faces seen from the camera (BrushStroke::visible_only)
  bool refine = true;               ///< split coarse faces under the brush's rim (refine.hpp)
  double refine_per_radius = 1.0 / 3;  ///< the edge length refined to, as a fraction of the radius
  BrushFalloff falloff = BrushFalloff::Smooth;
  Vec3d view_dir{0, 0, -1};         ///< build coordinates; the circle brush looks along it
};

/// The model being designed: loaded once, placed per the settings, with Q on its vertices.
/// A stroke on a coarse mesh refines it (QualityField::brush); the refined mesh is then the
/// model everywhere: the view, the saved quality PLY, the project and the Session.
class Document {
 public:
  Document();
  ~Document();  ///< cancels and joins a running job
  /// Cancels a running job and waits for its thread (before the window that its wake
  /// callback posts to goes away).
  void stop();
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;

  // --- settings (the CLI's keys) ---
  const Settings& settings() const { return settings_; }
  /// Sets one key (text form, as `--set`); throws Error(BadSettings) naming the key.
  /// Model and bed keys re-place the model; every key makes the preview stale.
  void set_setting(const std::string& key, const std::string& value);

  // --- files ---
  /// Starts loading a mesh (STL/OBJ/PLY/3MF) or a project (.json) on the worker. A mesh
  /// gets the scale, up axis and rotation the first model opened got (each model its own;
  /// a 3MF's unit is applied by the reader). `unsaved`: the result counts as modified
  /// (a restored autosave).
  void start_open(const std::filesystem::path& path, bool unsaved = false);
  /// Work a save would keep: strokes, rotations or settings since the open or the last save.
  bool modified() const {
    return field_ && (quality_version_ != saved_quality_ || geometry_version_ != saved_geometry_ ||
                      settings_version_ != saved_settings_);
  }
  /// The current state is saved (a project written).
  void mark_saved();
  /// The checks of the current placement (bed fit, a suspicious size).
  const ModelAdvice& advice() const { return advice_; }
  bool has_model() const { return field_ != nullptr; }
  const std::filesystem::path& model_path() const { return model_path_; }
  /// The model in the file's coordinates with Q as a per-vertex `quality` (binary PLY, atomic).
  void save_quality(const std::filesystem::path& ply) const;
  /// JSON: model path, Q, settings (with the rotation found by Optimise).
  void save_project(const std::filesystem::path& path) const;
  /// What save_project writes, as a copy (for the autosave worker, AutosaveWriter).
  Project project_snapshot() const;
  /// Writes the last generated G-code to `path` (atomic). Throws when there is none.
  void export_gcode(const std::filesystem::path& path) const;
  /// Starts adding the painted model's supports to another slicer's G-code `theirs`
  /// (sliced with supports off), written to `out` (atomic), as `curvy inject` does
  /// (document_inject.cpp). Throws at once for no model or `out` being `theirs`.
  void start_inject(const std::filesystem::path& theirs, const std::filesystem::path& out);

  // --- geometry (build coordinates, mm) ---
  const TriangleMesh& placed_mesh() const { return placed_; }
  /// Per-vertex unit normals of placed_mesh() (area weighted).
  const std::vector<Vec3d>& placed_normals() const { return normals_; }
  /// Changes whenever placed_mesh() does (open, model.* settings, orientation).
  uint64_t geometry_version() const { return geometry_version_; }
  /// The first hit beyond t_min (the clipping plane) along origin + t·dir.
  std::optional<RayHit> pick(const Vec3d& origin, const Vec3d& dir, double t_min = 0) const;
  /// The point of a hit on placed_mesh() in the model file's coordinates (same barycentrics).
  Vec3d file_point(const RayHit& hit) const;
  /// The face nearest to a point given in the model file's coordinates (scripted picks),
  /// if one is within max_mm of it.
  std::optional<uint32_t> face_near(const Vec3d& file_point, double max_mm) const;
  /// mm per file unit (model.scale).
  double mm_per_unit() const { return settings_.model.scale; }
  /// Faces that need support in the current placement (support.overhang_angle_deg), per face.
  std::vector<char> faces_needing_support() const;

  // --- quality field Q (paper Sec. 3.2) ---
  const std::vector<float>& quality() const;
  /// Per vertex of the current (maybe refined) mesh.
  const std::vector<float>& saliency() const;
  BrushOptions& brush_options() { return brush_; }
  const BrushOptions& brush_options() const { return brush_; }
  /// Whether strokes have refined the model (what the project then stores).
  bool mesh_refined() const { return field_ && field_->mesh_refined(); }
  /// Faces and seconds the refinement of the last stroke took (all its dabs).
  size_t stroke_faces_added() const { return stroke_faces_added_; }
  double stroke_refine_seconds() const { return stroke_refine_s_; }
  /// Changes whenever Q does (strokes, undo, redo, reset, open).
  uint64_t quality_version() const { return quality_version_; }
  /// A stroke is one undo step; dabs are spheres centred in the file's coordinates.
  void begin_stroke();
  void dab(const Vec3d& file_center, double radius_mm, float value, double strength, BrushMode mode);
  void end_stroke();
  bool stroke_open() const { return stroke_open_; }
  /// Smart fill: the faces reachable from `face` across edges whose normal is within
  /// max_angle_deg of its normal get Q = value (one undo step). `face` indexes placed_mesh().
  void fill_by_angle(uint32_t face, double max_angle_deg, float value);
  /// The planar face `face` belongs to (mechanical parts) gets Q = value.
  void fill_planar(uint32_t face, float value);
  /// The faces fill_planar (planar) or fill_by_angle would fill from `face`, for the
  /// hover preview; empty during a stroke.
  std::vector<uint32_t> fill_region(uint32_t face, bool planar, double max_angle_deg) const {
    if (!field_ || stroke_open_ || face >= placed_.faces.size()) return {};
    return planar ? field_->planar_face(face) : field_->faces_by_angle(face, max_angle_deg);
  }
  bool can_undo() const { return field_ && (field_->can_undo() || !rot_undo_.empty()); }
  bool can_redo() const { return field_ && (field_->can_redo() || !rot_redo_.empty()); }
  bool undo();
  bool redo();
  void reset_to_saliency();

  // --- orientation (each change one undo step, in one timeline with the strokes) ---
  /// model.rotate_deg (X, then Y, then Z, degrees) by hand; re-places the model.
  void set_rotation(const std::array<double, 3>& rotate_deg);
  /// Turns the model so that face `face` of placed_mesh() points straight down (onto the bed).
  void lay_flat(uint32_t face);
  /// The optimum for ω = omega (and the other orient.* settings), for the live preview:
  /// computed on the worker, not applied. Replaces a preview still running.
  void start_orient_preview(double omega);
  struct OrientPreview {
    double omega = 0;
    std::array<double, 3> rotate_deg{};  ///< what Apply would set
    double before = 0, after = 0;        ///< eq. 2 now and at the optimum
    std::shared_ptr<const TriangleMesh> mesh;  ///< the model placed so (build coordinates)
    std::vector<Vec3d> normals;                ///< its per-vertex normals
  };
  /// The last finished preview (none before the first).
  const std::optional<OrientPreview>& orient_preview() const { return orient_preview_; }
  /// Sets the previewed rotation (and its ω into orient.omega); one undo step.
  void apply_orient_preview();

  // --- stable poses (document_orient.cpp) ---
  /// One of the best stable poses, as `curvy orient --candidates` lists them.
  struct OrientChoice {
    OrientCandidate candidate;           ///< its terms; alpha, beta relative to the placement it was found in
    std::array<double, 3> rotate_deg{};  ///< model.rotate_deg that puts the model in this pose
    Image thumbnail;                     ///< the model so placed, iso view, Q and overhangs coloured
  };
  /// Scores the stable poses (the print objective, whatever orient.objective says)
  /// on the worker and keeps the `n` best; with `apply_best` the best one is set
  /// (one undo step), as Optimise does.
  void start_orient_candidates(size_t n, bool apply_best);
  /// The last list (empty before the first, and after another model was opened).
  const std::vector<OrientChoice>& orient_candidates() const;
  /// Changes whenever the list does.
  uint64_t orient_candidates_version() const { return orient_choices_version_; }
  /// Puts the model into candidate `index` (0 = best); one undo step.
  void pick_orient_candidate(size_t index);
  /// Turns the model so that `face` rests on the bed, snapped onto the stable pose
  /// of the hull facet under `build_point` (on the face) when that facet is within
  /// orient.snap_deg of the face; else the face itself points down. One undo step.
  /// Returns whether it snapped.
  bool place_on_face(uint32_t face, const Vec3d& build_point);

  // --- layer view ---
  /// Computes the curvy fields and lines of `layer` (D, B, streamlines, connectors) on
  /// the worker, for the generation shown (support.mode curvy; a no-op otherwise).
  void start_layer_view(size_t layer);
  /// The last computed layer's, or null.
  const CurvyLayerDebug* layer_debug() const { return layer_debug_.get(); }

  // --- jobs ---
  /// Optimises the build orientation (paper Sec. 3.3) with the current Q and
  /// orient.* settings; the rotation goes into model.rotate_deg.
  void start_orient();
  /// Slices with supports (support.mode none becomes curvy) and parses the G-code back.
  /// Only the steps a change made stale since the last generation run (a stroke: the
  /// support pattern alone).
  void start_generate();
  void cancel();
  bool busy() const;
  /// No job runs, or only a preview that a new job cancels. A generation whose paths are
  /// shown gives way to the next generation too (its G-code and figures would be stale).
  bool can_start(JobKind next = JobKind::None) const {
    return !busy() || preemptible(status().kind) || (next == JobKind::Generate && generate_yields_);
  }
  JobStatus status() const;
  /// Called once a frame by the UI thread: applies a finished job. Returns the
  /// error of a failed job ("" for none; cancelled jobs report "cancelled").
  std::string poll();
  const SupportPreview* preview() const { return preview_.get(); }
  /// Settings or Q changed since the preview was generated.
  bool preview_stale() const { return preview_stale_; }
  /// Costs of eq. 2 before and after the last optimisation (-1 when none).
  double orient_cost_before() const { return orient_before_; }
  double orient_cost_after() const { return orient_after_; }
  /// Called from the worker when it has something for poll() (the UI may be waiting for events).
  void set_wake(std::function<void()> wake) { wake_ = std::move(wake); }
  /// Informational lines for the log panel (repairs, orientation, timings).
  const std::vector<std::string>& log() const { return log_; }

 private:
  using Apply = std::function<void(Document&)>;
  void run_job(JobKind kind, std::function<Apply(const Progress&)> work);
  /// From the worker: `apply` runs on the UI thread at the next poll, while the job goes on.
  void post(Apply apply);
  /// Records the rotation before a change as an undo step.
  void push_rotation_undo();
  void apply_rotation(const std::array<double, 3>& rotate_deg);
  void replace(bool keep_preview = false);  // placement of file_ per settings_ into placed_
  /// After the field's mesh changed (a refining dab, undo, redo): file_, placed_ and the picking follow.
  void sync_mesh();
  void compute_normals();
  void rebuild_caster();
  void bump_quality();
  /// advice_ for the current placement (document_advice.cpp).
  void check_placement(const std::string& placement_error);

  Settings settings_;
  std::filesystem::path model_path_;
  TriangleMesh file_;                    ///< as loaded and repaired, file coordinates
  std::unique_ptr<QualityField> field_;  ///< Q on file_'s vertices
  TriangleMesh placed_;
  std::optional<AffineMap> to_file_;     ///< build -> file coordinates (for brush directions)
  std::optional<AffineMap> to_placed_;   ///< file -> build coordinates
  TriangleMesh pick_mesh_;               ///< the placed mesh caster_ was built on
  bool caster_stale_ = false;            ///< placed_ was refined during the open stroke
  BrushOptions brush_;
  uint64_t mesh_version_ = 0;            ///< field_->mesh_version() that file_ has
  size_t stroke_faces_added_ = 0;
  double stroke_refine_s_ = 0;
  bool stroke_limit_logged_ = false;
  std::vector<Vec3d> normals_;
  std::unique_ptr<RayCaster> caster_;
  uint64_t geometry_version_ = 0, quality_version_ = 0, settings_version_ = 0;
  uint64_t saved_geometry_ = 0, saved_quality_ = 0, saved_settings_ = 0;
  /// model.* as the first open had them: every mesh opened later starts from these.
  std::optional<ModelSettings> model_defaults_;
  bool model_has_units_ = false;  ///< the open file states its unit (3MF)
  ModelAdvice advice_;
  bool stroke_open_ = false;
  std::unique_ptr<SupportPreview> preview_;
  bool preview_stale_ = false;
  double orient_before_ = -1, orient_after_ = -1;
  std::optional<OrientPreview> orient_preview_;
  std::vector<OrientChoice> orient_choices_;
  std::filesystem::path orient_choices_model_;  ///< the model they were found for
  uint64_t orient_choices_version_ = 0;
  std::shared_ptr<const CurvyLayerDebug> layer_debug_;
  uint64_t preview_serial_ = 0;
  /// Rotations in the undo timeline: the rotation before the change and the depth of
  /// Q's undo stack then; undo reverts a rotation when no stroke came after it.
  struct RotationStep {
    std::array<double, 3> rotate_deg{};
    size_t q_depth = 0;
  };
  std::vector<RotationStep> rot_undo_, rot_redo_;
  bool history_step(bool back);  ///< undo (back) or redo
  bool in_history_ = false;  ///< undo/redo running: Q changes keep the rotation redo steps
  std::vector<std::string> log_;
  /// The pipeline session of the open model; created by the first generation,
  /// dropped on open. Only the worker touches it (and the UI only while no job runs).
  struct Engine {
    std::unique_ptr<Session> session;
    uint64_t quality_version = 0;  ///< the Q the session has (set_quality)
    uint64_t mesh_version = 0;     ///< the field's mesh the session has (set_model_mesh)
    // The view's object paths, converted once per object toolpaths snapshot.
    std::shared_ptr<const ObjectPaths> view_object;
    std::shared_ptr<const std::vector<LayerPaths>> object_layers;
    // The baseline zigzag, kept while the regions, object paths and settings stay.
    std::shared_ptr<const SupportRegions> baseline_regions;
    std::shared_ptr<const ObjectPaths> baseline_object;
    std::vector<std::pair<std::string, std::string>> baseline_settings;
    ZigzagBaseline baseline;
  };
  std::shared_ptr<Engine> engine_ = std::make_shared<Engine>();

  // Worker state: the thread works on copies and hands back an Apply to run on the UI thread.
  mutable std::mutex mutex_;
  std::atomic<bool> generate_yields_{false};
  std::function<void()> wake_;  ///< set before the first job; called from the worker  ///< the running generation has shown its paths
  std::thread worker_;
  std::unique_ptr<CancelToken> cancel_;
  JobStatus status_;
  double started_ = 0;
  bool finished_ = false;
  Apply apply_;
  std::vector<Apply> posted_;
  std::string error_;
};

}  // namespace curvy::studio
