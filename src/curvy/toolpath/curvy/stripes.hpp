#pragma once
// Phase 2, stripes placement: one layer's curvy lines as the level sets of a
// phase field instead of traced streamlines.
//
// Why: streamlines placed as Jobard & Lefer do (Sec. 3.4.2) stop wherever they come within
// d_test of another line, and the carry-over keeps every contact layer's lines in C^i. In
// the layers below the object the lines are then a mosaic of short pieces, and their ends
// lie inside S^i, where no boundary connector can reach them: the pattern printed as
// 2-26x the zigzag's paths. A level set of a smooth function never ends inside its
// domain (only at a zero of the function), so every line runs from boundary to boundary
// like the zigzag's, and neighbouring lines are joined along the boundary as the zigzag's
// are.
//
// The field: a unit complex value psi per node of a lattice on the bed, whose phase grows
// by π per d_sep across the lines of B^i (the stripe patterns of Knöppel, Crane, Pinkall
// and Schröder, "Stripe Patterns on Surfaces", 2015, on a grid; B^i is a line field, so
// the phase flips sign across the seams of its angle, their "branched covering"). The
// lines are the zero set of Re psi: two per period, d_sep apart. Where lines must be born
// (the spacing or the field's turning asks for more lines than fit), psi has a zero; the
// zero set of Re psi passes through it, and the two lines that one side has more than the
// other meet there in a hairpin. So no line ends inside S^i, not even where lines are born:
// the pattern is the paper's zigzag of continuous curves (Fig. 1, 9), with U-turns where
// it fans out. (The level set phase = 0, one line per period, ends at each zero of psi:
// measured at Q = 0 on the shared models, 1.2-10x the zigzag's paths per layer.)
//
// The carry-over (Sec. 3.4): in C^i the nodes keep the phase of S^{i+1}, so the lines there
// are those of the layer above, and the free nodes (E^i, and S^i new below S^{i+1}) are
// solved with those as boundary values: lines carried from above continue into E^i without
// a junction (no Laplacian smoothing of junctions is needed, none are made). Two things
// keep the layer-by-layer solve from fanning the lines apart where S grows a sliver per
// layer (under a slope or an arch): the free nodes are solved with the nodes the next
// layers below will add (StackOwners, the lookahead), and by inverse iteration rather than
// as a boundary-value problem alone, whose solution in a turning field decays to 0 a few
// mm from its boundary (no lines there).
#include <complex>
#include <memory>
#include <mutex>
#include <vector>

#include "curvy/geometry/polygon.hpp"

#include "curvy/toolpath/curvy/layer_state.hpp"

namespace curvy::curvy_phase {

struct PhaseField {
  double h = 0;                          ///< node spacing, mm
  int ix0 = 0, iy0 = 0, nx = 0, ny = 0;  ///< node (x, y) lies at ((ix0 + x)·h, (iy0 + y)·h)
  std::vector<std::complex<float>> psi;  ///< unit where set, else 0
  std::vector<float> amp;                ///< |psi| as solved, relative (lines end where it is small)
  std::vector<float> ang;                ///< the node's sheet: the across-lines angle, [0, π)
  std::vector<uint8_t> set;              ///< the node is in the layer's domain
  /// The layer's lines that are not level sets (placed as streamlines into what the level
  /// set leaves uncovered: where psi is near zero): the layer below carries them in C^i.
  Lines extras;
  size_t index(int x, int y) const { return size_t(y) * size_t(nx) + size_t(x); }
  size_t size() const { return size_t(nx) * size_t(ny); }
  Vec2d at(int x, int y) const { return {(ix0 + x) * h, (iy0 + y) * h}; }
  bool operator==(const PhaseField&) const = default;
};

/// A layer's line domain: where the stripes lattice has nodes, its inner region (S^i shrunk
/// by w/2) grown by a node, so lines reach its rim.
geo::ExPolygons line_domain(const geo::ExPolygons& inner, double h);

/// Which layer first holds each node of the stack, top down (its owner), with that layer's
/// B there: the lookahead of the layer-by-layer solve. A layer's free nodes are solved
/// together with the nodes the next `layers` layers below will add within `reach_mm` of its
/// domain, so that where S grows a sliver per layer, lines are born where the region will
/// need them instead of only once the gap is wide (a sliver alone never pays for a new
/// line: the phase stretches instead, and the lines fan out). The lookahead nodes take their
/// owner's B and this layer's d_sep (D^i extended): the stack reads no Q, so a stroke in
/// the Studio reaches the same layers as without it, and a cache keeps the stack. (Their
/// owner's B, not B^i continued outward from the rim: measured at Q = 0 on the shared
/// models, the continued field made up to 1.6x the paths per layer, gazebo and mushroom.)
///
/// The depth and the reach: measured at Q = 0 on seven of the shared models (anchor,
/// armadillo, bunny, gazebo, mushroom, spot, umbrella), 10 layers or 2 mm fan out under the
/// gazebo's arches and the mushroom's cap (5.7x and 2.5x the zigzag's paths per layer,
/// against 4.5x and 1.9x at 50 layers and 4 mm); 6 mm gave nothing more.
inline constexpr size_t kLookaheadLayers = 50;
inline double lookahead_mm(const Setup& su) { return std::min(2.0 * su.d_max, 10.0 * su.phase_h); }

class StackOwners {
 public:
  StackOwners(const geo::BBox2& bb, double h, size_t layers, double reach_mm);
  /// First pass: support layer i's line domain (as its lattice has it, from S^i and the
  /// support line width w). Thread-safe.
  /// `line_dom`: layer i's line domain (line_domain of its inner region).
  void add_domain(const geo::ExPolygons& line_dom, size_t i);
  /// After every add_domain: each layer's owned nodes, for owns_any and add_field.
  void index_owners(size_t n_layers);
  /// Whether layer i owns a node.
  bool owns_any(size_t i) const;
  /// Second pass: B's across angle at the nodes layer f.i owns. Thread-safe across layers.
  void add_field(const LayerFields& f) { add_field(f.i, f.B); }
  void add_field(size_t i, const BidirectionalField& B);
  int ix0 = 0, iy0 = 0, nx = 0, ny = 0;
  std::vector<int32_t> owner;  ///< per node, -1: none
  std::vector<float> ang;      ///< per node, the owner's across angle
  size_t layers = 0;
  double reach_mm = 0;

 private:
  geo::RasterGrid grid() const;
  double h_ = 0;
  std::vector<uint32_t> first_, nodes_;  // layer i owns nodes_[first_[i], first_[i + 1])
  std::mutex m_;
};

/// The lattice spacing for lines at least `d_sep_min` apart: three nodes per period, within
/// [0.1, 0.4] mm. (The phase is read off an edge from the angle between its two values, exact
/// for a wave of up to half a turn per edge: three nodes per period are enough. Five, at
/// Q = 1 painted somewhere, made a Studio stroke on the bunny 1.05 s and the cache 1.1 GB;
/// three: 0.66 s and 620 MB, every test and the Q = 0 goldens unchanged.)
double phase_lattice_mm(double d_sep_min);

/// The phase field of support layer i on the run's lattice (su.phase_h): nodes of `above`
/// outside E^i keep its values, the others are solved over S^i's line domain (grown by a
/// node, so lines reach its rim).
std::shared_ptr<PhaseField> solve_phase(const Setup& su, const Prep& pr, const PhaseField* above,
                                        const StackOwners* stack);

/// The level set phase = 0 as polylines (mm), open where they leave the domain or meet a
/// zero of psi, closed loops repeating their first point.
Lines phase_lines(const PhaseField& ph);

}  // namespace curvy::curvy_phase
