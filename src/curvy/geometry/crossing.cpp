#include "curvy/geometry/crossing.hpp"

#include <algorithm>

namespace curvy::geo {

void group_crossings(const std::vector<CrossingTouch>& ts, std::vector<Crossing>& out) {
  for (size_t a = 0; a < ts.size();) {
    double e = ts[a].s1;
    size_t b = a, longest = a;
    for (; b < ts.size() && ts[b].s0 <= e + kCrossingMergeTolMm; ++b) {
      e = std::max(e, ts[b].s1);
      if (ts[b].p1 - ts[b].p0 > ts[longest].p1 - ts[longest].p0) longest = b;
    }
    out.push_back({a, b, ts[a].s0, e, ts[longest].angle_deg});
    a = b;
  }
}

}  // namespace curvy::geo
