#pragma once
// A slice job: a mesh file to a G-code file. Load and repair here, then every
// step of a pipeline session (session.hpp: place, orient, slice, toolpaths,
// support, G-code) once. Each stage is timed; progress and cancellation go
// through `Progress`.
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/core/timer.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/slicing/slicer.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"

namespace curvy {

struct SliceJobResult {
  std::filesystem::path model;
  size_t input_faces = 0;
  ValidationReport validation;
  PlacementResult placement;
  SliceReport slicing;
  GcodeStats gcode;
  StageTimings timings;
  std::string quality_source;          ///< where Q came from ("" when the job did not resolve Q)
  std::vector<std::string> messages;  ///< warnings and repairs to show the user
  bool has_curvy = false;
  CurvyReport curvy;                  ///< the curvy pattern's figures (support.mode = curvy)
  std::vector<CurvyLayerDebug> curvy_debug;  ///< fields and lines of the layers asked for
};

/// What a slice job does beyond the settings.
struct SliceJobOptions {
  std::vector<size_t> debug_layers;   ///< curvy: keep these layers' fields and lines (result.curvy_debug)
};

/// The files a job reads.
struct SliceJobInput {
  std::filesystem::path model;  ///< mesh file (STL, OBJ, PLY, 3MF)
  /// Optional PLY with a per-vertex `quality` for `model` (from `curvy saliency` or the
  /// editor), in the model file's own coordinates; matched to the loaded model vertex by
  /// vertex by position (load_quality_for). Empty: Q per quality.source alone. Used when
  /// quality.source is auto or file; with saliency or uniform it is ignored (with a message).
  std::filesystem::path quality;
};

/// The mesh that is sliced and its Q, vertex for vertex.
struct PreparedModel {
  TriangleMesh mesh;  ///< placed and, with orient.mode=auto, oriented (build coordinates, mm)
  /// Q per vertex of `mesh` (same indexing; placement and orientation move vertices,
  /// never renumber them). Empty only when no step of the job uses Q and it would cost
  /// a saliency computation (see prepare_model).
  std::vector<float> quality;
  std::string quality_source;  ///< "file Q.ply", "file" (the model's own), "saliency", "uniform"; "" when empty
};

/// Loads and repairs the model and matches a quality file to it (kept in
/// mesh.quality, model file's coordinates): the model a Session starts from.
/// Times "load", "validate", "quality_file" into result.timings. Throws curvy::Error.
SessionModel load_model(const SliceJobInput& in, const Settings& settings, SliceJobResult& result);
/// Scales, turns, drops and centres `mesh` per `settings` (model.*, the bed);
/// with orient.mode=auto the size is checked only after orientation.
PlacementResult place_for_settings(TriangleMesh& mesh, const Settings& settings);
/// The placement place_for_settings applies: placement_options, with the size left to the
/// orientation's fit when orient.mode is auto.
PlacementOptions place_step_options(const Settings& settings);

/// Loads, repairs and places the model per `settings` (build coordinates, mm). A quality
/// file is matched on the loaded, repaired mesh, before placement, and kept in
/// mesh.quality (repair removes faces only and placement moves vertices only, so the
/// indexing holds). Throws Error(BadInput) when the quality file does not fit the model.
TriangleMesh load_placed_mesh(const SliceJobInput& in, const Settings& settings, SliceJobResult& result);
/// The same without a quality file.
TriangleMesh load_placed_mesh(const std::filesystem::path& model, const Settings& settings,
                              SliceJobResult& result);

/// Q of a mesh from load_placed_mesh per quality.source (the file's Q kept in
/// mesh.quality counts as the model's own; its source is reported as "file <path>").
QualitySource placed_quality(const TriangleMesh& placed, const SliceJobInput& in, const Settings& settings);

/// The steps before slicing: load, repair, place, Q, orient (orient.mode=auto, paper
/// Sec. 3.3, using Q). Q is resolved when a step uses it (orientation) and otherwise
/// whenever it is cheap (a quality file, the model's own quality, uniform); saliency is
/// not computed for nothing. Throws curvy::Error.
PreparedModel prepare_model(const SliceJobInput& in, const Settings& settings, SliceJobResult& result,
                            const Progress& progress = {});

/// Runs every step and writes `out_gcode` atomically. Throws curvy::Error.
SliceJobResult run_slice_job(const SliceJobInput& in, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress = {},
                             const SliceJobOptions& job = {});
/// The same without a quality file.
SliceJobResult run_slice_job(const std::filesystem::path& model, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress = {},
                             const SliceJobOptions& job = {});

/// The --stats JSON: layers, filament, time, per-type extrusion, per-stage timings.
std::string slice_stats_json(const SliceJobResult& r);

}  // namespace curvy
