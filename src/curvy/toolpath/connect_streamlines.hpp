#pragma once
// Joining streamlines into toolpaths (Ulu et al., arXiv:2102.10013, Sec. 3.4.3 "Toolpath
// Generation"): neighbouring lines are connected end to end when (i) the ends
// are close, (ii) the connector crosses no streamline and no other connector,
// and (iii) it stays inside S^i. Between two interior ends the connector is
// straight; between two ends on the boundary of S^i it follows the boundary
// (the shorter arc, never over another line's end).
//
// Methods:
// - Paper: "starting from the shortest streamline, our algorithm visits each
//   streamline in order and connects it to another unvisited streamline in
//   close proximity ... extension continues from the opposite end" (the
//   closest-end walk the paper names as its limitation). We also extend the
//   walk from the first line's other end once the first direction is done.
// - Global (default): every valid connector is a candidate edge between line
//   ends; each end is used at most once and no cycle is closed (union-find on
//   the lines), with the non-crossing test against connectors already taken.
//   Candidates are taken ends-with-fewest-options first, then shortest (the
//   greedy-matching order; shortest-first alone joined fewer lines than the
//   walk on the bunny), and the result is compared with the paper's walk on
//   the same candidates: the one with more joins (fewer paths) is kept, so
//   Global is never worse than Paper (measured in the README).
// After either method, augmenting swaps (connect_selection.cpp, Selection::augment) join
// one more pair of ends each where the selection left two free (so Paper is the paper's
// walk, then the swaps).
#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/polygon.hpp"
#include "curvy/geometry/polyline_segments.hpp"
#include "curvy/geometry/raster_grid.hpp"

namespace curvy {

enum class JoinMethod { Paper, Global };

/// What a user could tune about the joining (the pipeline derives it from CurvyOptions).
struct ConnectOptions {
  JoinMethod method = JoinMethod::Global;
  double straight_max_mm = 3.0;   ///< a straight connector is at most this long
  double boundary_max_mm = 6.0;   ///< a boundary-following connector is at most this long
  /// An end this close to the domain boundary lies on it. A quarter of a bead: the lines as
  /// trimmed to the domain end a few hundredths of a millimetre off its boundary, and
  /// with a tighter tolerance such ends take straight connectors only, which the
  /// boundary's turns refuse, and stay unjoined (docs/benchmarks.md).
  double on_boundary_mm = 0.1;
  /// ConnectInput::keep_clear: a connector piece within keep_clear_radius_mm of one of its
  /// paths, for more than keep_clear_contact_mm and at less than keep_clear_min_angle_deg
  /// to it, is no candidate.
  double keep_clear_radius_mm = 0.45;
  double keep_clear_contact_mm = 0.25;
  double keep_clear_min_angle_deg = geo::kSteepCrossingDeg;
  /// ConnectInput::rim: a boundary-following connector with a point closer than this to
  /// the rim is no candidate.
  double rim_clearance_mm = 0.19;
  /// ConnectInput::under_object: a connector that carries nothing of the object is a
  /// candidate only when it is at most this many times as long as the shorter of the lines
  /// it joins (0: no limit).
  double carry_only_max_ratio = 0;
  /// Such a connector is still taken, after all others, when one of the paths it joins is
  /// shorter than this (a stub: a fin printed alone, and a travel of its own).
  double stub_mm = 3.0;
  double stub_connector_max_mm = 3.0;  ///< and the connector is at most this long
  bool operator==(const ConnectOptions&) const = default;
};

/// What one call reads besides the lines and the domain (each optional: null, none).
struct ConnectInput {
  /// Object paths the connectors must not run along (the perimeters of the object layers
  /// this support layer carries). Along the outline a zigzag's connectors lie right under
  /// the perimeters above and print a long parallel contact (a scar on the surface and a
  /// bond that is hard to break), where the paper wants crossings near 90 degrees (Sec.
  /// 3.4: "perpendicular to both perimeter and infill toolpaths"). Such line ends stay
  /// open. A connector is refused here even where one of its lines stops short of the path
  /// under the object (as what carries it there): refusing those too gave steeper crossings
  /// for a little more perimeter unsupported (docs/benchmarks.md). Closed loops repeat
  /// their first point at the end.
  const geo::PolylineSegments* keep_clear = nullptr;
  /// The region the domain was shrunk from (S^i): Clipper's shrunk rings keep the tip of a
  /// needle of S^i as a spike out to its rim, which a connector must not follow.
  const geo::ExPolygons* rim = nullptr;
  /// Cells of `grid` under the object the layer carries (E^i). A connector with no point
  /// within a cell of them carries nothing of the object: it only joins two lines into one
  /// path, which saves a travel move but costs its length in material (in the narrow bands
  /// of C^i, where the lines carried down are short, connectors about d_sep long each came
  /// to a third of the support's material).
  const geo::RasterGrid* grid = nullptr;
  const std::vector<uint8_t>* under_object = nullptr;
};

struct ConnectResult {
  std::vector<std::vector<Vec2d>> paths;       ///< open toolpaths (lines and connectors), mm
  std::vector<std::vector<Vec2d>> connectors;  ///< the connectors alone, for pictures and tests
  size_t straight = 0, along_boundary = 0;
  size_t kept_clear = 0;  ///< candidates refused because they ran along a keep_clear path
};

/// Connects `lines` (open polylines inside `domain`, mm).
ConnectResult connect_streamlines(const std::vector<std::vector<Vec2d>>& lines, const geo::ExPolygons& domain,
                                  const ConnectOptions& opt, const ConnectInput& in = {});

/// Whether segments ab and cd cross at a point interior to both (touching ends do not count).
bool segments_cross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d);

}  // namespace curvy
