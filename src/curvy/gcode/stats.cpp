#include "curvy/gcode/stats.hpp"

#include <algorithm>
#include <cmath>

namespace curvy {

namespace {
/// XY lengths below this (mm) count as "not moving in XY" (pure E or Z moves).
constexpr double kMinXyMm = 1e-9;
}  // namespace

std::vector<TimedMove> timed_moves(const std::vector<GcodeMove>& moves) {
  std::vector<TimedMove> out;
  out.reserve(moves.size());
  for (const GcodeMove& m : moves) out.push_back({m.to - m.from, m.e, m.feed_mm_s});
  return out;
}

GcodeStats stats_from_moves(const std::vector<GcodeMove>& moves, size_t layers,
                            double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  GcodeStats s;
  s.layers = layers;
  bool prev_retracting = false;
  double net_e = 0;
  for (const GcodeMove& m : moves) {
    net_e += m.e;
    s.filament_mm = std::max(s.filament_mm, net_e);
    const double xy = m.xy_length();
    if (m.extrudes() && xy > kMinXyMm) {
      s.extrusion_mm_by_type[m.type] += xy;
      s.filament_mm_by_type[m.type] += m.e;
    } else if (!m.extrudes()) {
      s.travel_mm += xy;
    }
    const bool retracting = m.e < -1e-9;
    if (retracting && !prev_retracting) ++s.retractions;
    prev_retracting = retracting;
  }
  const double area_mm2 = kPi * filament_diameter_mm * filament_diameter_mm / 4;
  s.filament_cm3 = s.filament_mm * area_mm2 / 1000.0;
  s.filament_g = s.filament_cm3 * density_g_cm3;
  s.print_time_s = estimate_time_s(timed_moves(moves), lim);
  return s;
}

GcodeStats stats_from_parsed(const ParsedGcode& g, double filament_diameter_mm, double density_g_cm3,
                             const KinematicLimits& lim) {
  return stats_from_moves(g.moves, g.layer_z.size(), filament_diameter_mm, density_g_cm3, lim);
}

}  // namespace curvy
