#pragma once
// Another slicer's G-code, read for `curvy inject`: its text split into lines, and per
// layer what the support computation and the splicing need: the print Z and height,
// the object's outline rebuilt from its external perimeters, the object's own lines
// (f, the direction support lines should cross; Ulu et al., arXiv:2102.10013, Sec. 3.4.1), and where and in
// which machine state the support block goes in (before the layer's first extrusion).
//
// The moves come from the project's G-code reader (gcode/reader.hpp, which knows the
// roles and layer comments of PrusaSlicer, SuperSlicer, OrcaSlicer, Bambu Studio and
// CuraEngine); this file adds what the reader leaves out: line positions for the
// splice, firmware retraction (G10/G11), the retraction state and the comments to update.
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/polygon.hpp"
#include "curvy/path/toolpaths.hpp"

namespace curvy {

/// Which slicer wrote the file (from its header), for role names and comment formats.
enum class TheirSlicer { PrusaSlicer, SuperSlicer, OrcaSlicer, BambuStudio, Cura, Curvy, Unknown };
/// "PrusaSlicer", "CuraEngine", ... for messages.
const char* their_slicer_name(TheirSlicer s);

/// The machine as it stands where a support block is inserted (after the move before it).
struct MachineState {
  Vec3d pos;                 ///< mm
  double e_register = 0;     ///< the E register (absolute E)
  bool absolute_e = true;    ///< M82 / M83
  double feed_mm_s = 0;      ///< the modal feed rate (0: none yet)
  bool retracted = false;    ///< their filament is retracted here
  double width_mm = 0;       ///< the last ;WIDTH: (0: none)
};

/// One of their layers.
struct TheirLayer {
  size_t index = 0;
  double print_z = 0;        ///< mm
  double height_mm = 0;      ///< mm (;HEIGHT:, else the step from the layer below)
  geo::ExPolygons outline;   ///< the object's slice, rebuilt from the external perimeters
  LayerToolpaths object;     ///< their extrusions by role (only what support reads: fills, perimeters)
  bool extrudes = false;     ///< the layer extrudes anything
  size_t insert_line = 0;    ///< 0-based line the support block goes before
  /// The raw feature comment (";TYPE:..." line) to repeat after the block when it goes
  /// in mid-feature (before an extrusion rather than before a feature comment); "" if none.
  std::string type_line;
  MachineState state;        ///< the machine at insert_line
};

/// Lines holding totals that inserting support changes, by kind.
enum class TotalsKind { PrusaFilamentMm, PrusaFilamentCm3, PrusaFilamentG, PrusaTime, M73, CuraTime, CuraFilamentM,
                        CuraTimeElapsed };
struct TotalsLine {
  size_t line = 0;
  TotalsKind kind;
};

struct TheirGcode {
  std::string source;                 ///< file name for messages
  std::string text;                   ///< the whole file
  std::vector<size_t> line_starts;    ///< offset of each line in `text`; one more: text.size()
  TheirSlicer slicer = TheirSlicer::Unknown;
  std::vector<TheirLayer> layers;
  std::map<std::string, std::string> config;  ///< `; key = value` comments (last wins)
  bool firmware_retraction = false;   ///< G10/G11 seen
  size_t support_moves = 0;           ///< extrusions of their own support (refused unless replaced)
  size_t first_support_line = 0;      ///< 1-based line of the first of them
  std::vector<TotalsLine> totals;     ///< lines to update after inserting support
  double external_width_mm = 0.45;    ///< median width of the external perimeters (;WIDTH:, else config)
  std::string_view line(size_t i) const {  ///< line i without its newline
    size_t a = line_starts[i], b = line_starts[i + 1];
    while (b > a && (text[b - 1] == '\n' || text[b - 1] == '\r')) --b;
    return std::string_view(text).substr(a, b - a);
  }
  size_t line_count() const { return line_starts.size() - 1; }
};

/// How the outlines are rebuilt.
struct OutlineOptions {
  /// A chain of external perimeter moves is a closed loop when its ends are at most this
  /// many extrusion widths apart (PrusaSlicer stops a loop short of its start by its seam gap).
  double close_widths = 3.0;
  /// A long loop (100 mm and more) is also closed when its ends are 1% of its length apart,
  /// up to this (CuraEngine ends some outer walls a millimetre or two short of their start).
  double close_long_mm = 2.0;
  /// Open chains shorter than this are dropped (a wipe, a thin tip); longer ones are an error.
  double max_open_mm = 3.0;
  double simplify_mm = 0.01;          ///< Douglas-Peucker on the rebuilt rings
};

/// Reads `text` (the file `source`). Throws Error(BadInput) naming the file and the line:
/// not G-code (no moves), no layer comments, no external perimeter roles, their support
/// present (unless `allow_support`; replace.hpp takes it out), a layer whose outline cannot
/// be closed.
TheirGcode read_their_gcode(std::string text, const std::string& source, const OutlineOptions& opt = {},
                            bool allow_support = false);
/// A file's whole content (Error(Io) when it cannot be read).
std::string read_gcode_file_text(const std::string& path);
/// The same from a file (Error(Io) when it cannot be read).
TheirGcode read_their_gcode_file(const std::string& path, const OutlineOptions& opt = {}, bool allow_support = false);

}  // namespace curvy
