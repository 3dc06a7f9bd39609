#pragma once
// Boolean operations that skip Clipper work whose operands' bounding boxes do
// not overlap: only the polygons whose boxes overlap the other operand take
// part. The support columns of a large model are mostly far from most of its
// slice, and Clipper's cost grows with every vertex it is given. Polygons far
// from the other operand are passed through as they are (not re-unioned).
#include "curvy/geometry/polygon.hpp"

namespace curvy::geo {

/// Whether the bounding boxes of all of a and all of b overlap (a cheap test before a Clipper call).
bool boxes_overlap(const ExPolygons& a, const ExPolygons& b);

/// Splits `subject` into the polygons near `other` (box overlap) and the rest;
/// other_near gets the polygons of `other` near some subject polygon.
void split_near(const ExPolygons& subject, const ExPolygons& other, ExPolygons& near, ExPolygons& far,
                ExPolygons& other_near);

/// difference_ex(subject, clip), with only the polygons whose boxes overlap taking part.
ExPolygons difference_near(const ExPolygons& subject, const ExPolygons& clip);
/// intersection_ex(a, b), with only the polygons whose boxes overlap taking part.
ExPolygons intersection_near(const ExPolygons& a, const ExPolygons& b);
/// union_ex(a, b); a's polygons far from all of b are passed through without Clipper.
ExPolygons union_near(const ExPolygons& a, const ExPolygons& b);

/// The polygons of `es` whose boxes come within `margin_mm` of `box`.
ExPolygons near_box(const ExPolygons& es, BBox2 box, double margin_mm);

}  // namespace curvy::geo
