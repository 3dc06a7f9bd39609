#pragma once
// A pipeline session: the named steps from a loaded model to G-code, each
// caching its result, invalidated by setting key (PrusaSlicer's print steps,
// Print.hpp posSlice ... posSupportMaterial and PrintApply.cpp; STYLE.md
// habit 4). The CLI runs every step once through it up to the support pattern
// and streams the G-code itself (run_slice_job); the Studio keeps one and
// re-runs only what a change made stale.
//
//   Place -> Orient -> Slice -> ObjectToolpaths ---------------> GCode
//        \            ^       \-> SupportRegions -> SupportPattern -^
//         \-> Quality -(auto)----------(curvy)------------^
//                                  (ObjectToolpaths -^ : f, Sec. 3.4.1)
//
// Quality is Q per vertex: the painted one (set_quality), else quality.source resolved
// on the placed mesh. Its readers depend on the settings: orientation with
// orient.mode=auto (Sec. 3.3), the curvy pattern (Sec. 3.4); a new Q stales only them
// (and what follows them). The slice step's budget check reads it too, but the pattern
// checks again on the exact areas, so a new Q does not re-slice.
//
// - set_settings compares what each step reads of the old and the new settings (its
//   options, steps_reading in session.cpp) and stales the steps that differ and
//   everything after them.
// - set_quality (a paint stroke) stales Quality and the support pattern only (not the
//   orientation, unless asked), and the pattern then recomputes only the layers the
//   change reaches (curvy_zigzag.hpp). So does a quality.* setting without orient.mode=auto.
// - set_rotation (the manual rotation, applied after orientation) stales from
//   slicing on.
// - ensure(step) computes the stale steps up to `step`. A cancelled or failed
//   step stays stale; the results before it stay.
//
// Threads: one thread at a time calls the non-const members (ensure and the
// set_* calls; in the Studio the worker runs ensure and the UI calls set_*
// only when no ensure is running). The result accessors return immutable
// snapshots (shared_ptr<const ...>) and may be called from any thread at any
// time, also while ensure runs: a snapshot is the last completed result of
// the step (null while stale) and stays valid however long it is held.
#include <array>
#include <cstddef>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/core/timer.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/path/toolpaths.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/slicing/slicer.hpp"
#include "curvy/support/support_regions.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"

namespace curvy {

/// The named steps, in the order they run.
enum class Step { Place, Quality, Orient, Slice, ObjectToolpaths, SupportRegions, SupportPattern, GCode };
inline constexpr size_t kSteps = 8;
/// "place", "orient", ... for messages and benchmarks.
const char* step_name(Step s);

/// The model a session works on.
struct SessionModel {
  /// Loaded and repaired, in the file's own coordinates. mesh.quality: a quality
  /// file's or the file's own Q per vertex (empty when there is none).
  TriangleMesh mesh;
  std::string quality_file;  ///< the quality file's path, for reports ("" when none)
};

/// Place: scaled, turned and dropped on the bed.
// The meshes of Place, Orient and Slice are shared: a step that does not move the model
// (orient.mode=manual, no manual rotation) holds the one before it, not a copy.
using SharedMesh = std::shared_ptr<const TriangleMesh>;

struct PlacedModel {
  SharedMesh mesh;                   ///< build coordinates, mm
  PlacementResult placement;
  StageTimings timings;              ///< "place"
};

/// Quality: Q per vertex of the model (the same indexing in every step's mesh), resolved
/// when a step reads it or when that is cheap: saliency is not computed for nothing.
struct ModelQuality {
  std::vector<float> values;         ///< empty when not resolved
  std::string source;                ///< "painting", "uniform", "saliency", "file ..."; "" when not resolved
  StageTimings timings;              ///< "quality"
};

/// Orient: with orient.mode=auto, the placed mesh rotated to the optimum (Sec. 3.3).
struct OrientedModel {
  SharedMesh mesh;
  bool optimised = false;            ///< orient.mode=auto ran
  OrientResult orient;
  std::string message;               ///< "orient: rotated ...", "" when not optimised
  StageTimings timings;
};

/// Slice: the mesh as sliced (after the manual rotation) and its layers.
struct SlicedModel {
  SharedMesh mesh;                   ///< the build mesh; Q is per vertex of it (same indexing)
  SliceResult slices;
  std::vector<std::string> messages;
  StageTimings timings;
};

/// ObjectToolpaths: the object's own paths per layer, without support.
struct ObjectPaths {
  std::vector<LayerToolpaths> layers;
  StageTimings timings;
};

/// SupportRegions: S, T, C, E per layer (empty when support.mode=none).
struct SupportRegions {
  SupportResult support;
  StageTimings timings;
};

/// SupportPattern: the support's paths per layer (zigzag or curvy).
struct SupportPaths {
  SupportMode mode = SupportMode::None;
  /// Per layer index: the support's path groups; null where there is none.
  std::vector<std::shared_ptr<const std::vector<PathGroup>>> groups;
  CurvyReport curvy;                 ///< mode = curvy
  std::vector<CurvyLayerDebug> debug;  ///< the debug layers asked for (set_debug_layers)
  size_t layers_placed = 0;          ///< curvy: layers whose streamlines this run placed
  StageTimings timings;
};

/// GCode: the text and its figures.
struct GcodeOutput {
  std::string text;
  GcodeStats stats;
  StageTimings timings;
};

class Session {
 public:
  /// Throws Error(BadSettings) when `settings` are invalid.
  Session(SessionModel model, const Settings& settings);

  const Settings& settings() const { return settings_; }
  /// New settings: stales the steps that read a changed key. Throws
  /// Error(BadSettings) (and changes nothing) when they are invalid.
  void set_settings(const Settings& settings);
  /// Q per vertex of the model (a paint stroke); empty: back to quality.source.
  /// Stales the support pattern only (curvy reads Q), or with `reorient` and
  /// orient.mode=auto the orientation too. Throws Error(BadInput) on a size mismatch.
  void set_quality(std::vector<float> quality, bool reorient = false);
  /// A new model mesh with the same surface: the Studio's refinement under the
  /// brush (curvy/mesh/refine.hpp) or its undo. The vertices both meshes have
  /// keep their index and position and the new ones lie on the old surface, so
  /// the placed, oriented and sliced meshes follow by the map each step applied
  /// (fitted on the old vertices, placement.hpp), and the slices, the object's
  /// paths and the support regions stay; the support pattern, which reads the
  /// mesh, is stale. `quality` is Q per vertex of the new mesh (as set_quality).
  /// When a map does not fit (another surface), everything from Place is stale.
  void set_model_mesh(TriangleMesh mesh, std::vector<float> quality);
  /// The manual rotation (degrees about X, then Y, then Z) applied after orientation,
  /// then dropped and centred on the bed again. Stales from slicing on.
  void set_rotation(const std::array<double, 3>& rotate_deg);
  const std::array<double, 3>& rotation() const { return rotation_; }
  /// Whether the curvy pattern keeps its per-layer state (fields, lines) for
  /// incremental runs after a stroke (default yes; a one-shot run such as
  /// run_slice_job says no and saves the memory of every layer's fields).
  void keep_incremental_state(bool keep);
  /// Layers whose curvy fields and lines are kept for pictures. Stales the pattern,
  /// which then re-runs only the layers newly asked for (the rest come from its
  /// cache); the G-code stays, since pictures change no path.
  void set_debug_layers(std::vector<size_t> layers);

  /// Computes the stale steps up to and including `step`. Throws curvy::Error
  /// or Cancelled; the step that threw and those after it stay stale.
  void ensure(Step step, const Progress& progress = {});
  /// Whether `step` has a current result.
  bool valid(Step step) const;
  /// How many times `step` has run to completion (for tests and benchmarks).
  size_t runs(Step step) const;

  // Snapshots of the last completed results (null while stale).
  std::shared_ptr<const PlacedModel> placed() const;
  std::shared_ptr<const ModelQuality> quality() const;
  std::shared_ptr<const OrientedModel> oriented() const;
  std::shared_ptr<const SlicedModel> sliced() const;
  std::shared_ptr<const ObjectPaths> object_toolpaths() const;
  std::shared_ptr<const SupportRegions> support_regions() const;
  std::shared_ptr<const SupportPaths> support_paths() const;
  std::shared_ptr<const GcodeOutput> gcode() const;

 private:
  void invalidate(Step step, bool keep_curvy_cache = false);
  void run_step(Step step, const Progress& progress);
  void run_place(const Progress& progress);
  void run_quality(const Progress& progress);
  void run_orient(const Progress& progress);
  void run_slice(const Progress& progress);
  void run_object_toolpaths(const Progress& progress);
  void run_support_regions(const Progress& progress);
  void run_support_pattern(const Progress& progress);
  void run_gcode(const Progress& progress);
  template <class T>
  std::shared_ptr<const T> get(Step s) const;
  void put(Step s, std::shared_ptr<const void> result);

  SessionModel model_;
  Settings settings_;
  std::array<double, 3> rotation_{0, 0, 0};
  std::vector<size_t> debug_layers_;
  std::shared_ptr<const std::vector<float>> painted_;   ///< set_quality's Q, the Quality step's input; null: quality.source
  CurvyCache curvy_cache_;
  bool incremental_ = true;
  std::array<size_t, kSteps> runs_{};
  mutable std::mutex mutex_;                            ///< guards results_
  std::array<std::shared_ptr<const void>, kSteps> results_;
};

/// The SupportPattern step on its own: the support's paths (support.mode zigzag or curvy;
/// none: no paths) for the support regions `regions` of the object layers `object`, with
/// Q per vertex of `mesh` (curvy). `curvy inject` calls it on another slicer's layers.
SupportPaths make_support_paths(const std::vector<LayerToolpaths>& object, const SupportResult& regions,
                                const TriangleMesh& mesh, const std::vector<float>& quality, const Settings& settings,
                                const Progress& progress = {}, const std::vector<size_t>& debug_layers = {},
                                CurvyCache* cache = nullptr);

/// The G-code step's writing into `text`: `paths` merged into `object` layer by layer
/// (support after a skirt, before the object), written per `settings`.
GcodeStats write_session_gcode(std::string& text, const ObjectPaths& object, const SupportPaths& paths,
                               const Settings& settings);
/// The same, streamed to `out` (the CLI: no copy of the whole text).
GcodeStats write_session_gcode(std::ostream& out, const ObjectPaths& object, const SupportPaths& paths,
                               const Settings& settings);

/// Which steps going from settings `a` to `b` stales directly (a bit per Step): those whose
/// options (options.hpp) differ; the steps after them follow by
/// dependency. Exposed for tests.
unsigned steps_reading(const Settings& a, const Settings& b);

}  // namespace curvy
