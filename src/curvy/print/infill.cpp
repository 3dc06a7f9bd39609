#include "curvy/print/infill.hpp"

#include <algorithm>
#include <cmath>

#include "curvy/path/path_helpers.hpp"
#include "curvy/print/detail/geom.hpp"

namespace curvy {

double best_bridge_angle(const geo::ExPolygons& bridge, const geo::ExPolygons& anchors,
                         double spacing_mm, double anchor_tolerance_mm) {
  constexpr double kStepDeg = 15;
  constexpr double kTieFraction = 0.01;
  const double tol = anchor_tolerance_mm * geo::kUnitsPerMm;
  double best_angle = 0, best_score = -1, best_span = 1e300;
  for (double ang = 0; ang < 180 - 1e-9; ang += kStepDeg) {
    const auto lines = rectilinear_lines(bridge, ang, spacing_mm);
    if (lines.empty()) continue;
    double total = 0, anchored = 0, span = 0;
    for (const auto& l : lines) {
      const double len = std::sqrt(geo::dist2(l.a, l.b));
      total += len;
      span = std::max(span, len);
      if (print_detail::inside_or_near(anchors, l.a, tol) &&
          print_detail::inside_or_near(anchors, l.b, tol))
        anchored += len;
    }
    const double score = total > 0 ? anchored / total : 0;
    const bool better = score > best_score + kTieFraction ||
                        (score > best_score - kTieFraction && span < best_span);
    if (better) {
      best_angle = ang;
      best_score = std::max(score, best_score);
      best_span = span;
    }
  }
  return best_angle;
}

}  // namespace curvy
