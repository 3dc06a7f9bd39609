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
#include "curvy/pipeline/session.hpp"
#include "curvy/quality/quality_field.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy::studio {

/// The long operations; one runs at a time.
enum class JobKind { None, Open, Orient, Generate };
const char* job_name(JobKind k);

/// What the UI shows about the running job.
struct JobStatus {
  JobKind kind = JobKind::None;
  std::string stage;      ///< the library's stage name ("slice", "support_pattern", ...)
  double fraction = 0;    ///< of the current stage
  double seconds = 0;     ///< since the job started
};

/// The result of the last generation, for the 3D view, the layer slider and the stats panel.
struct SupportPreview {
  std::vector<LayerPaths> layers;   ///< the G-code's extrusions parsed back, per layer
  std::shared_ptr<const GcodeOutput> gcode;  ///< the Session's G-code (Export writes it)
  double filament_g = 0, print_time_s = 0;
  double support_filament_mm = 0, object_filament_mm = 0;
  double seconds = 0;               ///< wall time of the job
  std::vector<std::string> messages;
  /// The Session's run counters (Session::runs) after this generation: which steps it re-ran.
  std::array<size_t, kSteps> step_runs{};
};

/// How a dab reaches the surface, besides radius, value and strength (the tools panel).
struct BrushOptions {
  BrushShape shape = BrushShape::Sphere;
  bool overhangs_only = false;      ///< only faces needing support in the current placement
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
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;

  // --- settings (the CLI's keys) ---
  const Settings& settings() const { return settings_; }
  /// Sets one key (text form, as `--set`); throws Error(BadSettings) naming the key.
  /// Model and bed keys re-place the model; every key makes the preview stale.
  void set_setting(const std::string& key, const std::string& value);

  // --- files ---
  /// Starts loading a mesh (STL/OBJ/PLY/3MF) or a project (.json) on the worker.
  void start_open(const std::filesystem::path& path);
  bool has_model() const { return field_ != nullptr; }
  const std::filesystem::path& model_path() const { return model_path_; }
  /// The model in the file's coordinates with Q as a per-vertex `quality` (binary PLY, atomic).
  void save_quality(const std::filesystem::path& ply) const;
  /// JSON: model path, Q, settings (with the rotation found by Optimise).
  void save_project(const std::filesystem::path& path) const;
  /// Writes the last generated G-code to `path` (atomic). Throws when there is none.
  void export_gcode(const std::filesystem::path& path) const;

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
  /// A point of the model file's coordinates in build coordinates (for the cursor of scripted strokes).
  Vec3d placed_point(const Vec3d& file_point) const;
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
  bool can_undo() const { return field_ && field_->can_undo(); }
  bool can_redo() const { return field_ && field_->can_redo(); }
  bool undo();
  bool redo();
  void reset_to_saliency();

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
  /// Informational lines for the log panel (repairs, orientation, timings).
  const std::vector<std::string>& log() const { return log_; }

 private:
  using Apply = std::function<void(Document&)>;
  void run_job(JobKind kind, std::function<Apply(const Progress&)> work);
  void replace(bool keep_preview = false);  // placement of file_ per settings_ into placed_
  /// After the field's mesh changed (a refining dab, undo, redo): file_, placed_ and the picking follow.
  void sync_mesh();
  void compute_normals();
  void rebuild_caster();
  void bump_quality();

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
  uint64_t geometry_version_ = 0, quality_version_ = 0;
  bool stroke_open_ = false;
  std::unique_ptr<SupportPreview> preview_;
  bool preview_stale_ = false;
  double orient_before_ = -1, orient_after_ = -1;
  std::vector<std::string> log_;
  /// The pipeline session of the open model; created by the first generation,
  /// dropped on open. Only the worker touches it (and the UI only while no job runs).
  struct Engine {
    std::unique_ptr<Session> session;
    uint64_t quality_version = 0;  ///< the Q the session has (set_quality)
    uint64_t mesh_version = 0;     ///< the field's mesh the session has (set_model_mesh)
  };
  std::shared_ptr<Engine> engine_ = std::make_shared<Engine>();

  // Worker state: the thread works on copies and hands back an Apply to run on the UI thread.
  mutable std::mutex mutex_;
  std::thread worker_;
  std::unique_ptr<CancelToken> cancel_;
  JobStatus status_;
  double started_ = 0;
  bool finished_ = false;
  Apply apply_;
  std::string error_;
};

}  // namespace curvy::studio
