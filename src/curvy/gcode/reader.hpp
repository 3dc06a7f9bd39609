#pragma once
// Parses G-code (ours, PrusaSlicer's, CuraEngine's, OrcaSlicer's / Bambu Studio's,
// Simplify3D's) into moves with feature types and layers, for tests, `curvy analyze`
// and statistics. Handles G0/G1, G2/G3 arcs (I/J or R, cut into chords within
// 0.01 mm), G20/G21 (inches / mm), G90/G91, M82/M83 (also mid-file), G92, and the
// comments ;TYPE: / ;LAYER_CHANGE / ;Z: / ;HEIGHT: / ;WIDTH: (PrusaSlicer), ;LAYER:
// (CuraEngine), ; FEATURE: / ; CHANGE_LAYER / ; Z_HEIGHT: / ; LAYER_HEIGHT: (Orca,
// Bambu) and ; feature ... / ; layer N, Z = ... (Simplify3D).
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy {

/// One linear move (an arc gives several, one per chord, with the arc's line).
struct GcodeMove {
  Vec3d from, to;
  double e = 0;           ///< filament pushed during the move (mm, relative)
  double feed_mm_s = 0;
  int layer = -1;         ///< index of the layer it belongs to (-1 before the first)
  std::string type;       ///< feature name (;TYPE:), normalised to PrusaSlicer's names
  double width_mm = 0;    ///< last ;WIDTH: seen (0 if none)
  double height_mm = 0;   ///< last ;HEIGHT: seen
  size_t line = 0;        ///< 1-based source line
  double e_register = 0;  ///< the E register after the move (the absolute E position)
  bool absolute_e = true; ///< M82 (true) / M83 when the move was read
  bool extrudes() const { return e > 1e-9; }
  double xy_length() const { return std::hypot(to.x - from.x, to.y - from.y); }
};

/// A temperature or fan command, with the index of the first move after it.
struct GcodeCommand {
  std::string code;  ///< "M104", "M109", "M140", "M190", "M106", "M107"; "M201", "M203", "M204", "M205"
  double value = 0;  ///< S parameter
  /// Every parameter with a value (letter, value): the machine limits' X, Y, E, P, R, T.
  std::vector<std::pair<char, double>> params;
  size_t before_move = 0;
  size_t line = 0;
};

/// The machine state the parser tracks; lets a snippet be parsed in context.
struct GcodeParseState {
  Vec3d pos;                 ///< mm, absolute machine position
  double e = 0;              ///< the E register (absolute extrusion position)
  double feed_mm_s = 0;      ///< last F / 60 (0: none seen yet)
  bool absolute_xyz = true;  ///< G90 (true) / G91
  bool absolute_e = true;    ///< M82 (true) / M83
  std::string type;          ///< last ;TYPE: (normalised)
};

struct ParsedGcode {
  std::vector<GcodeMove> moves;
  std::vector<GcodeCommand> commands;
  std::vector<double> layer_z;  ///< print_z per layer (from ;Z: or the first extruding Z)
  std::vector<std::string> header_comments;  ///< leading ';' lines
  /// Whole-line comments of the form `; key = value` (PrusaSlicer's totals and
  /// settings dump, ours too), in file order.
  std::vector<std::pair<std::string, std::string>> key_values;
  GcodeParseState end_state;  ///< state after the last line
};

/// The value of the last `; key = value` comment with that key, or nullptr.
const std::string* find_comment_value(const ParsedGcode& g, std::string_view key);

/// Maps CuraEngine and other names (WALL-OUTER, FILL, SUPPORT, ...) to PrusaSlicer's.
std::string normalise_feature_type(const std::string& type);

/// What the reader's first, quick pass over a file finds before any move is given out.
struct GcodeFacts {
  /// The file has layer comments (then layers start at them; else wherever the Z of
  /// extrusion changes).
  bool layer_markers = false;
  /// The last `; filament_diameter = ` value (PrusaSlicer writes its settings at the end), or empty.
  std::string filament_diameter;
};

/// Receives a G-code's content in file order (stream_gcode_*), so that a caller can
/// consume a file of any length layer by layer. Moves come with their layer index;
/// layers are numbered 0, 1, ... and layer_end(k, z) comes after the last move of layer k
/// and before the first move of layer k + 1 (also for layers without moves).
class GcodeSink {
 public:
  virtual ~GcodeSink() = default;
  virtual void start(const GcodeFacts& /*facts*/) {}
  /// The move is only valid during the call.
  virtual void move(const GcodeMove& m) = 0;
  /// Layer `layer` is complete; `z_mm` is its print Z (as ParsedGcode::layer_z).
  virtual void layer_end(size_t /*layer*/, double /*z_mm*/) {}
  virtual void header_comment(std::string_view /*line*/) {}  ///< a leading ';' line
  virtual void key_value(std::string_view /*key*/, std::string_view /*value*/) {}  ///< `; key = value`
  virtual void command(const GcodeCommand& /*c*/) {}
};

/// Streams the file to `sink` in two passes over it (the first gives GcodeFacts), holding
/// one block and one line in memory; returns the state after the last line. Errors as
/// parse_gcode; a line over 16 MiB is BadInput ("not G-code").
GcodeParseState stream_gcode_file(const std::filesystem::path& path, GcodeSink& sink);
/// The same over text in memory, starting from `start`.
GcodeParseState stream_gcode_text(std::string_view text, GcodeSink& sink, const std::string& source = "<text>",
                                  const GcodeParseState& start = {});

/// Throws Error(BadInput) naming `source` and the line on malformed input.
ParsedGcode parse_gcode(std::istream& in, const std::string& source = "<stream>");
ParsedGcode parse_gcode_file(const std::filesystem::path& path);
/// Parses text already in memory, starting from `start` (the writer uses this
/// to account for the moves of its start/end templates).
ParsedGcode parse_gcode_text(std::string_view text, const std::string& source = "<text>",
                             const GcodeParseState& start = {});

}  // namespace curvy
