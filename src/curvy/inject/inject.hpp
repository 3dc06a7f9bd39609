#pragma once
// `curvy inject`: Curvy's supports added to another slicer's G-code, which is left as it
// was apart from the inserted blocks and the totals they change.
//
//   their G-code --read_their_gcode--> layers: outline, their lines, insertion point
//     -> SliceLayer per their layer (their Z and heights)  [no mesh needed]
//     -> generate_support_regions (S, T, C, E, the gaps: the same as `curvy slice`)
//     -> make_support_paths (the curvy or zigzag pattern, f from their fills; Sec. 3.4)
//     -> one block per layer before their first extrusion (support_block.hpp)
//     -> their totals (filament, time, M73) updated.
//
// Each block is marked by kInjectBegin / kInjectEnd lines and leaves the machine as it
// found it (position, Z, feed, retraction; with absolute E the register is set back by
// G92), so none of their lines changes.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/core/timer.hpp"
#include "curvy/inject/their_gcode.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"

namespace curvy {

/// The first and last line of every block `curvy inject` adds.
inline constexpr const char* kInjectBegin = "; curvy inject begin";
inline constexpr const char* kInjectEnd = "; curvy inject end";

/// Where Q comes from (at most one of them; none: Q = quality.uniform_value).
struct InjectInput {
  /// A PLY with per-vertex `quality`, in bed coordinates (as the slicer's plate export writes).
  std::filesystem::path quality;
  /// A mesh of the object: its own per-vertex quality, else its saliency.
  std::filesystem::path model;
  /// The object in memory with its per-vertex quality (the Studio's painted model, as it
  /// places it); like a file, moved onto the object of the G-code when it lies elsewhere.
  const TriangleMesh* mesh = nullptr;
  std::string mesh_name = "the painted model";  ///< for messages
};

struct InjectReport {
  TheirSlicer slicer = TheirSlicer::Unknown;
  size_t layers = 0;
  size_t support_layers = 0;    ///< layers that got a block
  size_t support_paths = 0;
  double support_filament_mm = 0;
  double support_time_s = 0;    ///< estimated
  double their_time_s = 0;      ///< their estimate (0: none found)
  std::string quality_source;   ///< "uniform", "file Q.ply", "saliency of M.stl", ...
  bool has_curvy = false;
  CurvyReport curvy;
  size_t removed_sections = 0;  ///< inject_gcode_file with replace: their support sections taken out
  std::vector<std::string> messages;
  StageTimings timings;
};

/// Their config (PrusaSlicer's `; key = value` dump, their layer heights and widths) as
/// `section.key=value` overrides for Curvy's settings: support width and speeds, retraction,
/// travel, filament, layer heights. Apply them before the user's own --set.
std::vector<std::string> their_settings(const TheirGcode& g);

/// Adds the support to `g` and writes the whole result to `out`. support.mode none means
/// curvy here. Throws curvy::Error (bad quality file, work over budget, ...).
InjectReport inject_support(const TheirGcode& g, const Settings& settings, const InjectInput& in, std::string& out,
                            const Progress& progress = {});

/// The whole job on files, as `curvy inject` runs it: reads `theirs` (with `replace`, their
/// own support taken out first, InjectReport::removed_sections), takes the settings from
/// `settings_for` (given their G-code: their config as overrides, then the caller's), adds
/// the support and writes `out` atomically (nothing is left when it throws).
InjectReport inject_gcode_file(const std::filesystem::path& theirs, const std::filesystem::path& out, bool replace,
                               const std::function<Settings(const TheirGcode&)>& settings_for,
                               const InjectInput& in, const Progress& progress = {});

/// `injected` with every marked block removed: their file again, apart from the totals
/// lines (used by tests and by anyone who wants the original back).
std::string strip_injected(std::string_view injected);

}  // namespace curvy
