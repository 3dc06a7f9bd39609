#pragma once
// Evenly spaced streamlines of B^i with local spacing (Ulu et al., arXiv:2102.10013, Sec. 3.4.2
// "Streamline Spacing", after Jobard & Lefer 1997), plus farthest-point gap
// filling (after Mebarki et al. 2005) so that d_max holds as a hard limit.
//
// - Spacing: d_sep(x, y) = d_min + (1 − D(x, y))(d_max − d_min) (paper, eq. 3),
//   d_test = 0.7·d_sep.
// - Integration: fixed-step Euler p_{k+1} = p_k + h·b̄(p_k) (eq. 4), b̄ the one of
//   ±b closest to the previous step (eq. 5).
// - A line stops, and records why (as VTK's vtkEvenlySpacedStreamlines2D does):
//   it left the domain, the field is near-singular, it came closer than d_test
//   to another line, it would turn by more than π/3, or it grew too long.
// - Seeds, in order: the end points of the lines carried over from the layer
//   above (they are elongated first, Sec. 3.4.2), a point on the boundary of
//   E^i, points offset by d_sep on both sides of every line (Jobard–Lefer), then
//   a regular grid over S^i so no component is skipped.
// - Plain Jobard–Lefer leaves gaps of up to 2·d_sep where lines diverge (a seed
//   must be d_sep from every line). The paper calls d_max "the maximum distance
//   for successful bridging", so we then seed farthest-point first into every
//   cell farther than d_sep/2 from all lines (a gap wider than d_sep); such a
//   gap-filling line keeps fill_test_ratio·d_sep (default 0.45) from the others,
//   so it runs into the wedge until the gap left beside its end is below d_sep.
//   After that no point of the domain is farther than d_sep/2 ≤ d_max/2 from a
//   line, up to the grid cell, except in corners no line long enough fits.
// - Lines shorter than min_length are dropped; what that leaves uncovered is reported.
#include <cstdint>
#include <vector>

#include "curvy/toolpath/bidirectional_field.hpp"
#include "curvy/geometry/raster_grid.hpp"

namespace curvy {

/// Why one end of a streamline stopped.
enum class StopReason : uint8_t { Boundary, Singular, TooClose, SharpTurn, MaxLength };
inline constexpr int kStopReasons = 5;

/// How a streamline was started.
enum class SeedKind : uint8_t { Carried, BoundarySeed, Offset, GridSeed, GapFill };

struct Streamline {
  std::vector<Vec2d> pts;  ///< mm
  StopReason stop_front = StopReason::Boundary, stop_back = StopReason::Boundary;
  SeedKind seed = SeedKind::Offset;
  float test_ratio = 0.7f;   ///< d_test / d_sep this line keeps from the others
  size_t carried_points = 0; ///< for a carried line: its points [front_new, front_new + carried) came from above
  size_t front_new = 0;      ///< points prepended at the front by elongation
  int order = 0;             ///< creation order
  uint8_t tag = 0;           ///< the caller's mark on a carried line, kept (new lines: 0)
  double length_mm() const;
};

struct StreamlineOptions {
  double d_max_mm = 2.0;
  double d_min_mm = 0.6;
  double d_test_ratio = 0.7;
  double fill_test_ratio = 0.45;
  double step_mm = 0.2;                 ///< h
  double max_turn_rad = kPi / 3;
  double singular_strength = 0.15;      ///< doubled-angle |v| below this is singular
  double min_length_mm = 1.0;
  /// Gap-filling lines may be shorter than min_length_mm, down to this: where a
  /// thin band of the object overhangs the rim of the support (the canopy's rim
  /// over a column), no line of min_length_mm fits between the lines already
  /// there, and the perimeter above would span the gap unsupported.
  double min_fill_length_mm = 1.0;  ///< in StreamlineInput::short_fill_cells only
  double max_length_mm = 2000.0;
  bool gap_fill = true;
  /// Carried lines seed new lines d_sep beside them (Jobard–Lefer); the stripes placement
  /// turns this off: its level sets are already spaced, and only their gaps want lines.
  bool seed_beside_carried = true;
  bool grid_seeds = true;  ///< seeds on a regular grid over S^i (the paper's, so no component is skipped)
  /// Lines that stopped head-on at another line are joined to it (heal_tracks). The
  /// stripes placement turns it off: it keeps track of which points are its level sets.
  bool heal_tracks = true;
  /// Carried lines with this tag (non-zero) are kept as they are, not elongated (the
  /// stripes placement's level sets: the layer below makes them again from its phase).
  uint8_t fixed_tag = 0;
  /// Gap filling seeds into gaps wider than min(fill_gap_ratio·d_sep, fill_gap_max_ratio·d_max).
  double fill_gap_ratio = 1.1, fill_gap_max_ratio = 1.0;
  /// False: gap filling seeds only in StreamlineInput::short_fill_cells (under the object).
  bool fill_everywhere = true;
  /// Laplacian smoothing at the junction of a carried line and its elongation:
  /// this many new points next to the junction, a few passes.
  int junction_smooth_points = 4;
};

struct StreamlineStats {
  size_t lines = 0, carried = 0, gap_fill_lines = 0, dropped_short = 0;
  size_t healed = 0;  ///< lines joined head-on to the line they stopped at (heal_tracks)
  double dropped_length_mm = 0;
  size_t stops[kStopReasons] = {};  ///< by StopReason, over both ends of every line
};

/// Eq. 3: d_sep = d_min + (1 − D)(d_max − d_min).
inline double d_sep_of(double D, double d_min, double d_max) { return d_min + (1 - D) * (d_max - d_min); }

/// The spacing field: d_sep from D on the grid.
struct SpacingField {
  const geo::RasterGrid* grid = nullptr;
  const std::vector<float>* D = nullptr;
  double d_min = 0.6, d_max = 2.0;
  double d_sep(const Vec2d& p) const;
};

/// Places the streamlines of one layer. `domain` is the mask where line centres
/// may go (S^i shrunk by half a line width); `carried` are the lines of the
/// layer above trimmed to C^i (they keep their points and are elongated).
std::vector<Streamline> place_streamlines(const BidirectionalField& B, const SpacingField& spacing,
                                          const std::vector<uint8_t>& domain, std::vector<Streamline> carried,
                                          const StreamlineOptions& opt, StreamlineStats* stats = nullptr);

/// What one layer's placement reads besides the field, the spacing and the domain.
struct StreamlineInput {
  std::vector<Streamline> carried;    ///< the lines of the layer above trimmed to C^i
  /// Seed points on the boundary of E^i, tried (in order) after the carried lines and their
  /// offsets and before the grid (the paper's first seed).
  std::vector<Vec2d> boundary_seeds;
  /// Cells (of the field's grid) where a gap-filling line may be as short as
  /// StreamlineOptions::min_fill_length_mm: under the object, away from the domain's rim.
  /// Null: nowhere.
  const std::vector<uint8_t>* short_fill_cells = nullptr;
};

/// The same, with the carried lines, the boundary seeds and the short-fill cells of `in`.
std::vector<Streamline> place_streamlines_seeded(const BidirectionalField& B, const SpacingField& spacing,
                                                 const std::vector<uint8_t>& domain, StreamlineInput in,
                                                 const StreamlineOptions& opt, StreamlineStats* stats = nullptr);

/// Distance (mm) from every grid cell centre to the nearest streamline point,
/// exact up to `radius_mm` (infinity beyond).
std::vector<float> distance_to_lines(const geo::RasterGrid& g, const std::vector<Streamline>& lines, double radius_mm);

}  // namespace curvy
