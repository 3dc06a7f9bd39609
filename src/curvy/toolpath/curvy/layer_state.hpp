#pragma once
// What the phases of the curvy pattern (curvy_zigzag.hpp) hand each other, per support
// layer i, top down:
//   layer_fields   the Q-independent fields of S^i (Sec. 3.4.1): domain, B^i, seeds;
//   place_layer    the streamlines: carried from S^{i+1}, elongated, new, gap filling,
//                  trimmed to S^i (Sec. 3.4.2);
//   join_layer     the lines joined into paths (Sec. 3.4.3), ordered per island;
//   incremental    which layers a change of Q reaches (the cache of an earlier run);
//   pipeline       the run: fields in parallel, streamlines in order, joining in parallel.
// Internal to toolpath/: nothing outside it includes this header.
#include <memory>
#include <vector>

#include "curvy/geometry/polyline_segments.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"
#include "curvy/toolpath/detail/grazing_cut.hpp"

namespace curvy::curvy_phase {

using Lines = std::vector<std::vector<Vec2d>>;
struct PhaseField;  // stripes.hpp
class StackOwners;   // stripes.hpp

// Shortest gap-filling line kept (see StreamlineOptions::min_fill_length_mm) and
// shortest piece under the object kept after trimming: longer than a bead is
// wide, so it prints as a stroke, and joined into a path it costs no travel.
inline constexpr double kMinFillMm = 0.5;
// Carried pieces shorter than this are dropped after all (below a line width
// they are dots, not lines).
inline constexpr double kMinCarriedMm = 0.4;
// Tolerance of the printed support paths to the lines and connectors they follow.
inline constexpr double kPrintToleranceMm = 0.01;

geo::Paths to_paths(const Lines& lines);
Lines to_lines(const geo::Paths& paths);

/// The perimeters of an object layer as polylines (mm); loops repeat their first point.
Lines object_perimeters(const LayerToolpaths& layer);

// The Q-independent part of one support layer's fields (paper Sec. 3.4.1):
// where line centres go, B^i, the seeds. Kept between runs by the cache.
struct LayerFields {
  size_t i = 0;
  geo::ExPolygons inner;      // S^i shrunk by w/2: where line centres go
  geo::ExPolygons line_dom;   // the stripes lattice's domain (line_domain); empty: not made
  geo::ExPolygons C_inner;    // C^i ∩ inner: where lines from above are carried
  geo::RasterGrid g;
  std::vector<uint8_t> dom, in_e;
  std::vector<uint8_t> in_free;  // E^i_free (SupportLayer::E_free) in the domain: where the widest gap is measured
  BidirectionalField B;
  std::vector<Vec2d> seeds;
  double e_area = 0;
  // Per island of S^i: its part of `inner`, and the one-line paths of its parts too thin
  // for a line (append_thin_support), which read nothing that depends on Q.
  std::vector<geo::ExPolygons> inner_of;
  std::vector<std::vector<ExtrusionPath>> thin_of;
};

// One layer's fields with its D^i, in flight from the field stage to the streamlines.
struct Prep {
  std::shared_ptr<const LayerFields> f;
  /// D^i on f's grid (empty when the layer has no inner region); shared with the cache,
  /// which keeps it while the layer's slab of Q does not change.
  std::shared_ptr<const std::vector<float>> D = std::make_shared<const std::vector<float>>();
  /// The perimeters of the object layers i+1 .. t_layer(i), indexed: what cut_grazing cuts
  /// at and the connectors keep clear of (made once, read by both stages).
  geo::PolylineSegments perimeters;
  bool run = true;  // false: the layer keeps its cached result (incremental runs)
  /// The stack's owners (stripes placement's lookahead), shared by every layer of the run.
  std::shared_ptr<const StackOwners> stack;
};

// One layer's result, as kept in the cache.
struct LayerState {
  std::shared_ptr<const Lines> lines;  // trimmed to S^i: what the layer joined
  std::shared_ptr<const Lines> carry;  // what the layer below carries: those lines and the thin parts' centrelines
  std::shared_ptr<const Lines> above;  // the carry of layer i+1 the paths were cut against (join_layer's grazing cut)
  std::shared_ptr<const std::vector<PathGroup>> groups;
  std::shared_ptr<const PhaseField> phase;  // what the layer below carries (stripes placement)
  CurvyLayerReport rep;
  std::shared_ptr<const CurvyLayerDebug> debug;
};

// In flight from the streamlines to the joining.
struct Placed {
  std::shared_ptr<const Prep> prep;
  size_t i = 0;
  Lines lines;                         // trimmed to S^i (place_layer's output)
  std::shared_ptr<const Lines> shared; // the same, shared with the carry-over and the cache
  // `shared` and the centrelines of the thin parts: what the layer below carries. (Pieces the
  // grazing cut after joining takes out of this layer's paths are still carried: the layer
  // below then holds up a little more than this one prints, never less.)
  std::shared_ptr<const Lines> carry;
  std::shared_ptr<const Lines> above;  // the carry of S^{i+1} (what the grazing cut must leave resting on this layer)
  std::shared_ptr<const PhaseField> phase;  // the layer's phase field (stripes placement)
  std::vector<Streamline> streamlines; // before trimming (debug)
  CurvyLayerReport rep;
  bool join = false;                   // false: keep the cached paths
  std::shared_ptr<const LayerState> cached;
};

// Everything one layer's phases read, set up once per run.
/// Per support layer, its inner region and line domain, made once for the run (the stack's
/// owners and the fields both read them).
struct LayerDomains {
  std::vector<geo::ExPolygons> inner, line;
};

struct Setup {
  const SupportResult& support;
  const CurvyOptions& opt;
  double w = 0, d_max = 0, d_min = 0;
  /// The stripes placement's lattice (phase_lattice_mm of the smallest d_sep the run's Q asks for).
  double phase_h = 0;
  /// Centreline distance at which a support bead touches a perimeter bead (and a little
  /// more): the grazing cut's and the keep-clear test's contact radius.
  double contact_r = 0;
  int gap = 0;
  FieldOptions fopt;
  StreamlineOptions sopt;
  ConnectOptions copt;
  detail::GrazingCutOptions gopt;
  /// The run's layer domains when it made them (stripes placement); null: each made per layer.
  const LayerDomains* domains = nullptr;
  size_t t_layer(size_t i) const { return i + 1 + size_t(gap); }
};

/// `max_q`: the largest Q of the run (what the smallest d_sep, and so the lattice, follows).
/// The centrelines of f's one-line paths of the parts too thin for a line: carried to the
/// layer below as the lines are (the support below must hold them up too).
Lines thin_centrelines(const LayerFields& f);

Setup make_setup(const SupportResult& support, const CurvyOptions& opt, double max_q = 1.0);

/// Phase 1: the Q-independent fields of support layer i; f from `fill_lines`, the object's
/// lines on the layer it carries.
std::shared_ptr<const LayerFields> layer_fields(const Setup& su, size_t i, const std::vector<geo::Path>& fill_lines);
/// B^i alone, as layer_fields makes it, for a layer whose line domain is not empty (one
/// that owns a node of the stack: StackOwners::add_domain sets owners from that domain):
/// what the stripes placement's lookahead reads of the layers below (StackOwners::add_field).
BidirectionalField layer_field_only(const Setup& su, size_t i, const std::vector<geo::Path>& fill_lines);

/// Phase 2: the streamlines of one layer. `carry` holds the lines of S^{i+1} (null when
/// layer i+1 has no support); they are carried into C^i, elongated, then new lines and
/// gap filling follow; all trimmed to S^i into out.lines.
/// Stripes placement: `above_phase` is the phase field of S^{i+1} (null: none), and the
/// lines are the level set of this layer's (stripes.hpp) instead.
void place_layer(const Setup& su, const Prep& pr, const Lines* carry, const PhaseField* above_phase, bool want_debug,
                 Placed& out);

/// Phase 3: the lines minus the interface, joined, one group per island in
/// nearest-neighbour order, interface and thin parts appended. The state keeps the lines
/// (for a cache's later runs) only with `keep_lines`.
std::shared_ptr<const LayerState> join_layer(const Setup& su, Placed& r, bool want_debug, bool keep_lines);

}  // namespace curvy::curvy_phase
