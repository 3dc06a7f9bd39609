#pragma once
// Printability of a G-code's supports: how much support, how much of it lies inside the
// object, how far the object's paths bridge between support contacts, at what angle
// support and object paths cross, and how far apart neighbouring support paths lie.
// The figures by which support patterns (ours, PrusaSlicer's, CuraEngine's) are compared;
// the paper wants short spans (Sec. 3.1, "bridging distance") and crossings near 90°
// ("perpendicular to both perimeter and infill toolpaths").
#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "curvy/analysis/layer_paths.hpp"
#include "curvy/gcode/reader.hpp"

namespace curvy {

struct SupportLayerFigures;

/// Parameters of analyze_supports. Defaults match the paper's d_max and 0.2 mm layers.
struct SupportAnalysisOptions {
  double d_max_mm = 2.0;                 ///< spans longer than this are counted as too long
  double inside_tolerance_mm = 0.1;      ///< overlap allowed before support counts as inside the object
  /// A bead rests on a bead one layer below only where the two overlap in XY by at least
  /// this much (0: touching counts). Beads side by side, one layer apart, only touch; a
  /// stricter test (0.1) shows how much of the contact is such touching.
  double contact_overlap_mm = 0.0;
  /// An object layer is carried by the highest support layer at most this far below it
  /// (top Z gap + one layer, with room for rounding).
  double carry_window_mm = 0.45;
  double spacing_step_mm = 0.5;          ///< sample pitch along support paths for the spacing
  /// A support segment gets at most this many spacing samples, evenly spread: 1024 steps
  /// of 0.5 mm are 512 mm, longer than any printer's bed, so real files' figures are
  /// unchanged, while hostile G-code (a 377-byte file can hold a 26 m line in inches)
  /// costs at most this much per segment instead of its length.
  size_t spacing_max_samples_per_segment = 1024;
  /// And a layer at most this many (2^18: 131 m of support at 0.5 mm, more than a 300 mm bed
  /// filled at a 1 mm pitch holds): beyond, every segment's count shrinks by the same factor.
  /// Real files' figures are unchanged; a 270-byte file with an arc of radius 1e94 mm (1000
  /// chords of 1e92 mm) costs 2^18 samples, not 10^6.
  size_t spacing_max_samples_per_layer = size_t(1) << 18;
  double spacing_max_mm = 10.0;          ///< no neighbour within this: the sample is not counted
  double angle_bin_deg = 10.0;           ///< histogram bin width over [0°, 90°]
  /// Support paths shorter than this are stubs: a free-standing fin that sways under the
  /// nozzle, and a travel (often a retraction) each.
  double short_path_mm = 3.0;
  /// Keep one SupportLayerFigures row per layer (SupportAnalysis::per_layer). Off, the
  /// memory of a streamed analysis no longer grows with the layer count (only the pooled
  /// samples of the totals do, a few numbers per layer).
  bool keep_per_layer = true;
  /// Called with every per-layer row as it is made (kept or not): a caller can write the
  /// rows out as they come (`curvy analyze --json` on a million layers).
  std::function<void(const SupportLayerFigures&)> on_layer;
  LayerPathsOptions paths;
};

/// Summary of a sample of lengths (mm). Percentiles interpolate linearly between the
/// order statistics (p = rank (n−1)·q); all zero when count == 0.
struct LengthSummary {
  size_t count = 0;
  double total = 0, mean = 0, min = 0, max = 0, p5 = 0, p50 = 0, p95 = 0;
};
LengthSummary summarize(std::vector<double> values);

/// Object path length over support, and how much of it is too far from a contact.
struct UnsupportedLength {
  double over_support_mm = 0;  ///< span length plus support contact length
  double unsupported_mm = 0;   ///< points of spans farther than d_max/2 from both span ends
  double fraction = 0;         ///< unsupported_mm / over_support_mm (0 if none)
};

/// Spans: pieces of an object path between points where it is supported.
struct SpanFigures {
  LengthSummary spans;
  size_t over_d_max = 0;            ///< spans longer than d_max
  double over_d_max_fraction = 0;   ///< over_d_max / count (0 if none)
  double over_d_max_length_mm = 0;  ///< total length of those spans
  double contact_length_mm = 0;     ///< object path length resting on support
  /// By length instead of by count, for perimeters (external + internal) and infill (all
  /// infill types) apart: a long span weighs by its length, so an edge that runs along
  /// the support lines without crossing them shows.
  UnsupportedLength perimeter, infill;
};

/// Crossings of object paths over support: one per connected contact piece.
struct AngleFigures {
  size_t count = 0;
  double mean_deg = 0;
  double at_least_30_fraction = 0;  ///< share of crossings at 30° or more (0 if none)
  std::vector<size_t> histogram;  ///< bin k counts angles in [k·bin, (k+1)·bin), the last bin includes 90°
};

/// A turn between two moves of a support path at least this sharp counts as a corner.
inline constexpr double kSupportCornerDeg = 45.0;

/// Support amounts and figures of one layer (or, summed and pooled, of the whole file).
struct SupportLayerFigures {
  int layer = -1;            ///< layer index (-1 for the whole file)
  double z_mm = 0;
  double support_length_mm = 0, support_filament_mm = 0;
  double interface_length_mm = 0;  ///< the part of support_length_mm that is interface
  size_t support_paths = 0;
  /// Support paths shorter than short_path_mm, and their length.
  size_t short_support_paths = 0;
  double short_support_length_mm = 0;
  /// Travel moves into support paths (each path reached by a move through the air), their
  /// XY length, and time (our estimator, with the file's machine limits): the support's
  /// own print time is support_time_s + support_travel_time_s.
  size_t support_travels = 0;
  double support_travel_mm = 0;
  double support_time_s = 0, support_travel_time_s = 0;
  /// Corners of the support paths (a turn of kSupportCornerDeg or more between two moves
  /// of one path, where a printer must slow down), and their turning summed (degrees).
  size_t support_corners = 0;
  double support_turning_deg = 0;
  double time_s = 0;  ///< estimated time of every move of the layer (or the file's layers)
  double object_length_mm = 0;
  double inside_object_mm = 0;     ///< support centreline overlapping object paths of this layer
  /// Support layers below within the carry window, over which this layer's object paths
  /// were measured (spans and angles belong to the object layer, not to the support).
  std::vector<int> carried_by;
  SpanFigures spans;    ///< of this layer's object paths
  AngleFigures angles;  ///< of this layer's object paths over the support below
  AngleFigures angles_perimeter, angles_infill;  ///< the same, perimeters (external + internal) and infill apart
  LengthSummary spacing;           ///< distance to the neighbouring support path, across
  /// Widest gap under this layer's object paths (the whole file: the widest of any layer):
  /// twice the largest distance from a point of an object path that rests on neither
  /// support nor the object below, to the nearest support centreline below it (points
  /// with none within 2·d_max are not under the support and not counted). 0: none.
  double widest_gap_mm = 0;
  /// Where it is: the object-path point at its centre (for the whole file, with the
  /// object layer it lies on in widest_gap_layer; -1 when there is no gap).
  Vec2d widest_gap_at{0, 0};
  int widest_gap_layer = -1;
};

/// The whole report.
struct SupportAnalysis {
  std::string source, slicer;
  SupportAnalysisOptions options;
  size_t layers = 0, support_layers = 0;
  double object_filament_mm = 0;
  double support_volume_mm3 = 0;  ///< support filament × filament cross-section
  /// Object layers above a support layer within carry_window_mm that the window no longer
  /// held: more layers lay within it than carry_window_mm / 0.007 mm + 1, which no FFF
  /// printer makes (0 on real files). Their figures miss that support.
  size_t layers_beyond_window = 0;
  SupportLayerFigures total;      ///< sums, pooled distributions
  std::vector<SupportLayerFigures> per_layer;  ///< layers with support or carried by support only
};

/// Analyses the parsed G-code. Definitions (all per layer, in XY, on path centrelines):
/// - a point of an object path is *supported by support* when it lies within
///   (w_support + w_object)/2 − contact_overlap_mm of a support path of a layer at most carry_window_mm below
///   (all such layers: the contact layer under a top Z gap, and support-only layers that
///   PrusaSlicer interleaves), and *rests on the object* when within (w_below + w_object)/2
///   − contact_overlap_mm of an object path of the object layer below;
/// - a *span* is a maximal unsupported piece of an object path that ends on support at
///   least at one end (or a whole path touching nothing); pieces between two object
///   contacts are the object's own bridges and are not counted; loops wrap around;
/// - *unsupported by length*: a point of a span is unsupported when its distance along the
///   path to the nearer span end that rests on something (a support crossing, or the object
///   below where the span starts from the object) exceeds d_max/2: a span of length L
///   between two such ends adds max(0, L − d_max), one open at a path end adds
///   max(0, L − d_max/2), and a whole path touching nothing adds all of it. Over support
///   = spans + support contact; reported for perimeters and for infill;
/// - a *crossing* is a connected piece of support contact; its angle is the acute angle
///   between the object segment and the support segment that touches it longest;
/// - *spacing*: from sample points on every support segment, the distance across (along
///   the segment's normal, both sides, nearer one) to another support segment of the same
///   layer, not counting the segment's neighbours on its own path;
/// - *inside the object*: length of support centreline within (w_s + w_o)/2 − tolerance
///   of an object path of the same layer.
SupportAnalysis analyze_supports(const ParsedGcode& g, const SupportAnalysisOptions& opt = {},
                                 const std::string& source = "");

/// analyze_supports streamed: reads the file layer by layer (two passes, see
/// stream_gcode_file), so memory is bounded by the largest layer and the layers within
/// the carry window, not by the file. The same figures as analyze_supports(parse_gcode_file).
/// `moves` (optional) receives the number of moves read (0: not G-code).
SupportAnalysis analyze_gcode_file(const std::filesystem::path& path, const SupportAnalysisOptions& opt = {},
                                   const std::string& source = "", size_t* moves = nullptr);
/// The same over text in memory.
SupportAnalysis analyze_gcode_text(std::string_view text, const SupportAnalysisOptions& opt = {},
                                   const std::string& source = "", size_t* moves = nullptr);

/// The analysis fed one layer at a time, in file order (what analyze_gcode_file does
/// with a LayerPathsBuilder): keeps only the layers within the carry window (at most
/// carry_window_mm / 0.007 mm + 1; SupportAnalysis::layers_beyond_window counts the rest).
class SupportAnalyzer {
 public:
  explicit SupportAnalyzer(const SupportAnalysisOptions& opt = {}, const std::string& source = "");
  ~SupportAnalyzer();
  SupportAnalyzer(const SupportAnalyzer&) = delete;
  SupportAnalyzer& operator=(const SupportAnalyzer&) = delete;
  void add_layer(LayerPaths layer);
  /// The report; `slicer` as detect_slicer, the diameter for the support volume.
  SupportAnalysis finish(const std::string& slicer, double filament_diameter_mm);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// How a file's support is broken up, from the totals: paths per support layer, mean
/// path length, the share of the length in paths under short_path_mm, and the support's
/// share of the estimated time (its extrusion and the travel into it).
struct SupportFragmentation {
  double paths_per_layer = 0, mean_path_mm = 0, short_length_fraction = 0, time_fraction = 0;
  double corners_per_mm = 0, turning_deg_per_mm = 0;  ///< support corners and turning per mm of support
};
SupportFragmentation support_fragmentation(const SupportAnalysis& a);

/// The report as JSON (schema "curvy.support_analysis/1": options, totals, per-layer rows),
/// made to be compared across slicers by a benchmark.
std::string support_analysis_json(const SupportAnalysis& a, int indent = 2);

/// The report as a human-readable table: totals, then one row per support layer.
std::string support_analysis_table(const SupportAnalysis& a, bool per_layer = true);

/// Streamed output: one row of the JSON's per_layer array, and the document with its rows
/// read from `rows` (the rows support_layer_json made, each followed by a '\0') instead
/// of a.per_layer; the same JSON as support_analysis_json.
std::string support_layer_json(const SupportLayerFigures& f, const SupportAnalysisOptions& o);
void write_support_analysis_json(std::ostream& out, const SupportAnalysis& a, std::istream& rows);
/// One row of the table's per-layer part, and its header line.
std::string support_layer_table_row(const SupportLayerFigures& f);
std::string support_layer_table_header();

}  // namespace curvy
