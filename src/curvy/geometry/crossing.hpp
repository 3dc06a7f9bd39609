#pragma once
// How a support line meets an object's perimeter: the contacts one is made of, and the
// angle each one crosses at. One rule for the two places that judge it: the grazing cut
// of the curvy pattern (toolpath/detail/grazing_cut.cpp), which cuts the contacts that run
// along a perimeter, and `curvy analyze` (analysis/support_analysis.cpp), which counts the
// steep crossings in the G-code. Were they to differ, the pattern would leave grazes the
// analyser counts, or cut crossings it would have passed.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace curvy::geo {

/// One touch of a support line and a perimeter: where it lies on the axis the contacts are
/// grouped along ([s0, s1], mm), how far along the perimeter segment it touches it reaches
/// ([p0, p1], mm) and the acute angle between the two segments.
struct CrossingTouch {
  double s0 = 0, s1 = 0;
  double p0 = 0, p1 = 0;
  double angle_deg = 0;
};

/// One contact: the touches [first, last) of a sorted run whose pieces overlap along the
/// axis, the extent [s0, s1] they cover, and the contact's angle.
struct Crossing {
  size_t first = 0, last = 0;
  double s0 = 0, s1 = 0;
  double angle_deg = 0;
};

/// Pieces this close along the axis are one contact.
inline constexpr double kCrossingMergeTolMm = 1e-6;

/// The contacts of `touches` (sorted by s0): runs of touches whose pieces overlap (within
/// kCrossingMergeTolMm). A contact's angle is that of its touch reaching farthest along
/// the perimeter ([p0, p1]): measured along the perimeter, not along the line, so that a
/// line ending on a small jag of a perimeter takes the angle of the side it runs along,
/// not that of the jag its end cap overlaps. Appends to `out`.
void group_crossings(const std::vector<CrossingTouch>& touches, std::vector<Crossing>& out);

}  // namespace curvy::geo
