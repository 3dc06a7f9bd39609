#pragma once
// 2D polygon work in integer coordinates (Clipper 1). Slicing converts mesh
// coordinates (double, mm) to integers once, here; everything after works on
// these types. 1 unit = 1 micrometre (CuraEngine's choice): 0.001 mm is far
// below what a 0.4 mm nozzle resolves, and leaves headroom for products of
// coordinates in 64 bits (a 1 m bed is 1e6 units).
#include <polyclipping/clipper.hpp>

#include <cstdint>
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy::geo {

using Coord = ClipperLib::cInt;
using Point = ClipperLib::IntPoint;
using Path = ClipperLib::Path;    ///< a closed polygon (implicitly closed) or an open polyline
using Paths = ClipperLib::Paths;

inline constexpr double kUnitsPerMm = 1000.0;

inline Coord scaled(double mm) { return static_cast<Coord>(std::llround(mm * kUnitsPerMm)); }
inline double unscaled(Coord c) { return static_cast<double>(c) / kUnitsPerMm; }
inline Point to_point(const Vec2d& p) { return {scaled(p.x), scaled(p.y)}; }
inline Vec2d to_vec(const Point& p) { return {unscaled(p.X), unscaled(p.Y)}; }

/// A polygon with holes: contour counter-clockwise, holes clockwise.
struct ExPolygon {
  Path contour;
  Paths holes;
};
using ExPolygons = std::vector<ExPolygon>;

/// Integer axis-aligned box.
struct BBox2 {
  Coord min_x = INT64_MAX, min_y = INT64_MAX, max_x = INT64_MIN, max_y = INT64_MIN;
  void add(const Point& p) {
    min_x = std::min(min_x, p.X); min_y = std::min(min_y, p.Y);
    max_x = std::max(max_x, p.X); max_y = std::max(max_y, p.Y);
  }
  bool empty() const { return min_x > max_x; }
  bool overlaps(const BBox2& o) const {
    return !(o.min_x > max_x || o.max_x < min_x || o.min_y > max_y || o.max_y < min_y);
  }
};

// ---- measures --------------------------------------------------------------
/// Signed area in mm^2 (positive for counter-clockwise).
double area_mm2(const Path& p);
/// Area of contour minus holes in mm^2.
double area_mm2(const ExPolygon& e);
double area_mm2(const ExPolygons& es);
/// Length in mm of an open polyline (closed = also the closing segment).
double length_mm(const Path& p, bool closed);
/// Squared distance in units^2 (double: products of coordinates may exceed 2^53 only on absurd beds).
inline double dist2(const Point& a, const Point& b) {
  const double dx = double(a.X - b.X), dy = double(a.Y - b.Y);
  return dx * dx + dy * dy;
}
BBox2 bbox(const Path& p);
BBox2 bbox(const ExPolygon& e);
BBox2 bbox(const ExPolygons& es);

// ---- conversion ------------------------------------------------------------
/// All rings (contours and holes) as one list, for Clipper input.
Paths to_paths(const ExPolygons& es);
Paths to_paths(const ExPolygon& e);
/// Nest a PolyTree into polygons with holes (each outer ring with its direct holes).
ExPolygons to_expolygons(const ClipperLib::PolyTree& tree);
/// Union with the non-zero rule, then nest: the canonical way to turn rings into ExPolygons.
ExPolygons union_ex(const Paths& rings, ClipperLib::PolyFillType fill = ClipperLib::pftNonZero);

// ---- boolean operations (results nested and oriented) ----------------------
ExPolygons union_ex(const ExPolygons& a);
ExPolygons union_ex(const ExPolygons& a, const ExPolygons& b);
ExPolygons difference_ex(const ExPolygons& subject, const ExPolygons& clip);
ExPolygons intersection_ex(const ExPolygons& subject, const ExPolygons& clip);
/// Open polylines clipped to the inside of `clip`.
Paths intersection_polylines(const Paths& lines, const ExPolygons& clip);
/// Open polylines with the inside of `clip` removed.
Paths difference_polylines(const Paths& lines, const ExPolygons& clip);

// ---- offsets ---------------------------------------------------------------
/// Offset by delta_mm (negative shrinks), miter joins with limit 3 (as slicers
/// use for perimeters: corners stay sharp but spikes are cut). Round joins follow
/// the arc to within arc_tolerance_mm (Clipper's ArcTolerance; the chords lie inside
/// it). The default, 5 um, is invisible in a 0.4 mm bead and keeps vertex counts small
/// (Clipper's default 0.25 units would be 0.25 um).
constexpr double kArcToleranceMm = 0.005;
ExPolygons offset_ex(const ExPolygons& es, double delta_mm, ClipperLib::JoinType join = ClipperLib::jtMiter,
                     double miter_limit = 3.0, double arc_tolerance_mm = kArcToleranceMm);
/// Shrink then grow by the same amount: removes parts thinner than 2*delta_mm.
ExPolygons opening_ex(const ExPolygons& es, double delta_mm);
/// Grow then shrink: closes gaps narrower than 2*delta_mm.
ExPolygons closing_ex(const ExPolygons& es, double delta_mm);

/// Drop polygons (and holes) whose area is below min_area_mm2.
ExPolygons remove_small(const ExPolygons& es, double min_area_mm2);
/// Point in polygon with holes (boundary counts as inside).
bool contains(const ExPolygon& e, const Point& p);
bool contains(const ExPolygons& es, const Point& p);
/// Douglas-Peucker style simplification of closed rings to a tolerance (mm).
Paths simplify_rings(const Paths& rings, double tolerance_mm);
ExPolygons simplify(const ExPolygons& es, double tolerance_mm);
/// Douglas-Peucker simplification of an open polyline to a tolerance (mm); keeps both ends.
Path simplify_polyline(const Path& line, double tolerance_mm);

}  // namespace curvy::geo
