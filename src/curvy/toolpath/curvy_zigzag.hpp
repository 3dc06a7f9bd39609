#pragma once
// The curvy zigzag (Ulu et al., arXiv:2102.10013, Sec. 3.4): every support polygon filled with
// connected streamlines of a bidirectional field that crosses the object's
// perimeter and infill above near 90°, spaced by a density field from the
// quality field Q, so that high-quality surfaces get dense support and the
// rest d_max. Per layer i, from the top down:
//   1. Q^i, D^i from the slab of Q above (density.hpp);
//   2. B^i from ∂E^i, d ⊥ f and ∂S^i (bidirectional_field.hpp); f is the
//      direction of the object's own lines printed on the layer it carries;
//   3. the streamlines of S^{i+1} carried into C^i and trimmed, elongated from
//      their ends, then new evenly spaced lines, then gap filling (streamlines.hpp);
//   4. trimmed to S^i and joined end to end (connect_streamlines.hpp).
// Fields are built in parallel and ahead; the streamlines run top-down in
// order (carry-over); joining and toolpaths run in parallel again.
//
// Incremental runs (generate_curvy_support with a CurvyCache): after a change
// of Q alone, D^i changes only on the layers whose slab holds a face with a
// changed vertex. A layer is recomputed when its D^i changed or the lines
// carried into it from layer i+1 changed; the run starts at the topmost
// affected layer and stops as soon as a recomputed layer's lines equal the
// cached ones and no layer further down is affected. The carry-over is the
// only link between layers, so the result equals a run from scratch.
#include <memory>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/geometry/segment_grid.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/path/toolpaths.hpp"
#include "curvy/support/support_regions.hpp"
#include "curvy/toolpath/bidirectional_field.hpp"
#include "curvy/toolpath/connect_streamlines.hpp"
#include "curvy/toolpath/streamlines.hpp"
#include "curvy/toolpath/zigzag.hpp"

namespace curvy {

/// How the curvy lines of a layer are made (Sec. 3.4.2). Stripes: the level sets of one
/// phase field per layer, carried in C^i (toolpath/curvy/stripes.hpp; the default: lines
/// run boundary to boundary and join as a zigzag's). Streamlines: the paper's evenly spaced
/// streamlines, traced, the lines carried in C^i.
enum class CurvyPlacement { Stripes, Streamlines };

struct CurvyOptions {
  ZigzagOptions print;               ///< d_max, width, speeds, interface (shared with the zigzag)
  double d_min_ratio = 0.3;          ///< d_min = ratio · d_max (paper: 0.3)
  double transition_width_mm = 3.0;  ///< ∂E^i to O^i (support.transition_width)
  double min_length_mm = 1.0;        ///< shorter streamlines are dropped
  double step_mm = 0.2;              ///< Euler step h
  double cell_mm = 0.2;              ///< grid of the fields
  double d_test_ratio = 0.7;
  double infill_angle_deg = 90;      ///< f where no object line is above (alternates by 90° per layer)
  FieldRepresentation representation = FieldRepresentation::DoubledAngle;
  JoinMethod join = JoinMethod::Global;
  CurvyPlacement placement = CurvyPlacement::Stripes;
  bool gap_fill = true;
  bool gap_teeth = true;     ///< add_gap_teeth on the joined paths (gap_teeth.hpp)
  bool drop_lone_stubs = true;  ///< drop the stubs that carry nothing (lone_stubs.hpp)
  /// Under the object, a second gap-filling pass over the layer's final lines wherever E^i
  /// is farther than d_max/2 from them (place_layer.cpp, cover_gaps): d_max a hard limit
  /// there, for more material and paths (gap_teeth does it without new paths).
  bool strict_d_max = false;
  /// No connector runs along a perimeter of the object layers this layer carries
  /// (ConnectInput::keep_clear): the perimeters then cross support at steep angles only.
  bool connectors_clear_perimeters = true;
  double perimeter_width_mm = 0.45;  ///< the object's perimeter width (for the contact distance)
  /// Pieces of lines and connectors that touch a perimeter of the object layers this
  /// layer carries at less than this angle are cut out (a parallel contact, not a
  /// crossing; toolpath/detail/grazing_cut.hpp), before and after joining. 0: never.
  double grazing_min_angle_deg = geo::kSteepCrossingDeg;
  /// A connector away from the object above joins two lines only when it is at most this
  /// many times as long as the shorter of them (ConnectOptions::carry_only_max_ratio). 0: always.
  double connector_max_ratio_outside = 0;
  std::vector<size_t> debug_layers;  ///< layers whose fields and lines are kept for pictures
  bool operator==(const CurvyOptions&) const = default;
};

/// The curvy pattern's d_min (d_min_ratio · d_max, the ratio clamped to [0.01, 1]), and the
/// options its streamlines and its joining run with (the one place they are derived).
double curvy_d_min(const CurvyOptions& opt);
StreamlineOptions curvy_streamline_options(const CurvyOptions& opt);
ConnectOptions curvy_connect_options(const CurvyOptions& opt);

/// Figures of one layer.
struct CurvyLayerReport {
  size_t index = 0;
  size_t lines = 0, carried = 0, gap_fill_lines = 0, dropped_short = 0, paths = 0;
  size_t connectors_straight = 0, connectors_boundary = 0;
  size_t connectors_kept_clear = 0;  ///< candidates refused along a crossed perimeter (clear_perimeters)
  size_t paths_joined = 0;     ///< paths as the joining made them (`paths`: as printed, after the grazing cut)
  size_t grazing_cut = 0;      ///< pieces cut out as grazing a perimeter (before and after joining)
  size_t zigzag_islands = 0;   ///< islands too small for a streamline, filled with the baseline zigzag
  double line_length_mm = 0, dropped_length_mm = 0;
  double e_area_mm2 = 0;       ///< E^i inside the line domain
  /// The widest gap, on the paths as printed (join_layer): over E^i_free (E^i but what
  /// rests on the object's slice below), the distance to the nearer of a support path and
  /// that slice. uncovered: the area farther than d_max/2 (a tenth of a cell of slack: a gap
  /// wider than d_max; detail::kGapSlackCells); max:
  /// twice the largest distance, capped at d_max + 4 cells (`curvy analyze`'s widest gap).
  double uncovered_mm2 = 0;
  double max_gap_mm = 0;
  size_t healed = 0;           ///< lines joined head-on into one (streamlines.cpp, heal_tracks)
  size_t gap_teeth = 0;        ///< teeth grown into gaps wider than d_max (gap_teeth.hpp)
  size_t lone_stubs = 0;       ///< stubs that carried nothing, dropped (lone_stubs.hpp; not in `paths`)
  size_t stops[kStopReasons] = {};
};

struct CurvyReport {
  std::vector<CurvyLayerReport> layers;  ///< layers with support only
  double fields_s = 0, streamlines_s = 0, connect_s = 0;  ///< CPU seconds summed over threads
  CurvyLayerReport total() const;
};

/// What a debug picture of one layer shows (the paper's Fig. 5, 8, 9).
struct CurvyLayerDebug {
  size_t index = 0;
  geo::RasterGrid grid;
  std::vector<float> D;
  std::vector<float> angle;      ///< B^i's line angle per cell (radians)
  geo::ExPolygons S, T, C, E, O;
  std::vector<Streamline> lines; ///< in creation order (before the trim to S^i)
  std::vector<std::vector<Vec2d>> keep_clear;     ///< the perimeters the connectors kept clear of
  double keep_clear_radius_mm = 0;
  std::vector<std::vector<Vec2d>> printed_lines;  ///< the lines as joined: trimmed, short ones dropped
  std::vector<std::vector<Vec2d>> connectors;
  std::vector<std::vector<Vec2d>> teeth;          ///< base → tip → base (gap_teeth.hpp)
};

/// The support of every layer from one run of the curvy pattern.
struct CurvySupport {
  /// Per layer index (support.layers): the support's path groups; null where there is no support.
  std::vector<std::shared_ptr<const std::vector<PathGroup>>> groups;
  CurvyReport report;
  std::vector<CurvyLayerDebug> debug;  ///< the layers of opt.debug_layers that have support, ascending
  size_t layers_placed = 0;  ///< layers whose streamlines were placed by this run
  size_t layers_joined = 0;  ///< layers joined into paths by this run
};

/// What one run of the curvy pattern keeps for the next: per layer the lines,
/// paths and figures, the Q it used, and the Q-independent fields (grid,
/// domain, B^i, seeds). Valid only for the same object layers, support, mesh
/// geometry and options: whoever holds it clears it when any of those changes
/// (the pipeline session does). Copies share the immutable state.
struct CurvyCache {
  struct State;
  std::shared_ptr<const State> state;  ///< null: nothing cached
  void clear() { state.reset(); }
};

/// The curvy zigzag of every support layer of `support`, with f from the
/// object's lines in `object` (the same schedule, without support). With a
/// non-empty `cache` from an earlier run on the same inputs except Q, only the
/// layers a change of Q reaches are recomputed (see the top of this file); the
/// cache is replaced by this run's state when the run completes (a cancelled
/// run leaves it as it was).
CurvySupport generate_curvy_support(const std::vector<LayerToolpaths>& object, const SupportResult& support,
                                    const TriangleMesh& mesh, const std::vector<float>& quality,
                                    const CurvyOptions& opt, const Progress& progress = {},
                                    CurvyCache* cache = nullptr);

/// Fills every support layer with curvy zigzags and adds them to the layer of
/// the same index (after a skirt, before the object). `mesh` is the placed mesh
/// that was sliced and `quality` its per-vertex Q (empty: Q = 0 everywhere).
CurvyReport add_curvy_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                              const TriangleMesh& mesh, const std::vector<float>& quality, const CurvyOptions& opt,
                              const Progress& progress = {}, std::vector<CurvyLayerDebug>* debug = nullptr);

/// The object's lines on a layer that f is taken from (infill, solid, bridge: not perimeters).
std::vector<geo::Path> object_fill_lines(const LayerToolpaths& layer);

}  // namespace curvy
