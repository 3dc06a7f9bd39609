#pragma once
// The named steps from a mesh file to a G-code file: load, validate, place,
// slice, toolpaths, G-code. Each step is timed; progress and cancellation go
// through `Progress`. The GUI and the CLI both call this.
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/core/timer.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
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
  std::vector<std::string> messages;  ///< warnings and repairs to show the user
  std::string quality_source;         ///< where Q came from (when orientation or curvy used it)
  bool has_curvy = false;
  CurvyReport curvy;                  ///< the curvy pattern's figures (support.mode = curvy)
  std::vector<CurvyLayerDebug> curvy_debug;  ///< fields and lines of the layers asked for
};

/// What a slice job does beyond the settings.
struct SliceJobOptions {
  std::vector<size_t> debug_layers;   ///< curvy: keep these layers' fields and lines (result.curvy_debug)
};

/// Loads, repairs and places the model per `settings` (build coordinates, mm).
TriangleMesh load_placed_mesh(const std::filesystem::path& model, const Settings& settings,
                              SliceJobResult& result);

/// Runs every step and writes `out_gcode` atomically. Throws curvy::Error.
SliceJobResult run_slice_job(const std::filesystem::path& model, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress = {},
                             const SliceJobOptions& job = {});

/// The --stats JSON: layers, filament, time, per-type extrusion, per-stage timings.
std::string slice_stats_json(const SliceJobResult& r);

}  // namespace curvy
