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
// by 2π per d_sep across the lines of B^i (the stripe patterns of Knöppel, Crane, Pinkall
// and Schröder, "Stripe Patterns on Surfaces", 2015, on a grid; B^i is a line field, so
// the phase flips sign across the seams of its angle, their "branched covering"). The
// lines are the level set phase = 0. The spacing follows D^i (eq. for d_sep); where lines
// must be born (the spacing or the field's turning asks for more lines than fit), psi has
// a zero and lines end there, as the streamlines end at d_test.
//
// The carry-over (Sec. 3.4): in C^i the nodes keep the phase of S^{i+1}, so the lines there
// are those of the layer above, and the free nodes (E^i, and S^i new below S^{i+1}) are
// solved with those as boundary values: lines carried from above continue into E^i without
// a junction (no Laplacian smoothing of junctions is needed, none are made).
#include <complex>
#include <memory>
#include <vector>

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

/// The lattice spacing for lines at least `d_sep_min` apart: three nodes per period, within
/// [0.1, 0.4] mm. (The phase is read off an edge from the angle between its two values, exact
/// for a wave of up to half a turn per edge: three nodes per period are enough. Five, at
/// Q = 1 painted somewhere, made a Studio stroke on the bunny 1.05 s and the cache 1.1 GB;
/// three: 0.66 s and 620 MB, every test and the Q = 0 goldens unchanged.)
double phase_lattice_mm(double d_sep_min);

/// The phase field of support layer i: nodes of `above` outside E^i keep its values, the
/// others are solved over S^i's line domain (grown by a node, so lines reach its rim).
std::shared_ptr<PhaseField> solve_phase(const Setup& su, const Prep& pr, const PhaseField* above, double h);

/// The level set phase = 0 as polylines (mm), open where they leave the domain or meet a
/// zero of psi, closed loops repeating their first point.
Lines phase_lines(const PhaseField& ph);

}  // namespace curvy::curvy_phase
