#include "curvy/gcode/stats.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace curvy {

namespace {
/// XY lengths below this (mm) count as "not moving in XY" (pure E or Z moves).
constexpr double kMinXyMm = 1e-9;

template <class Move>
std::vector<TimedMove> timed_moves_of(const std::vector<Move>& moves) {
  std::vector<TimedMove> out;
  out.reserve(moves.size());
  for (const Move& m : moves) out.push_back({m.to - m.from, m.e, m.feed_mm_s});
  return out;
}

bool extrudes(double e) { return e > 1e-9; }

// The one definition of the totals; add_type(m, xy) books an extruding XY
// move under its feature type.
template <class Move, class AddType>
GcodeStats accumulate(const std::vector<Move>& moves, size_t layers, double filament_diameter_mm,
                      double density_g_cm3, const KinematicLimits& lim, AddType add_type) {
  GcodeStats s;
  s.layers = layers;
  bool prev_retracting = false;
  double net_e = 0;
  for (const Move& m : moves) {
    net_e += m.e;
    s.filament_mm = std::max(s.filament_mm, net_e);
    const double xy = std::hypot(m.to.x - m.from.x, m.to.y - m.from.y);
    if (extrudes(m.e) && xy > kMinXyMm) {
      add_type(m, xy);
    } else if (!extrudes(m.e)) {
      s.travel_mm += xy;
    }
    const bool retracting = m.e < -1e-9;
    if (retracting && !prev_retracting) ++s.retractions;
    prev_retracting = retracting;
  }
  const double area_mm2 = kPi * filament_diameter_mm * filament_diameter_mm / 4;
  s.filament_cm3 = s.filament_mm * area_mm2 / 1000.0;
  s.filament_g = s.filament_cm3 * density_g_cm3;
  s.print_time_s = estimate_time_s(timed_moves_of(moves), lim);
  return s;
}

}  // namespace

std::vector<TimedMove> timed_moves(const std::vector<GcodeMove>& moves) { return timed_moves_of(moves); }

GcodeStats stats_from_moves(const std::vector<GcodeMove>& moves, size_t layers,
                            double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  std::map<std::string, double> ext, fil;
  std::map<std::string, BBox3d> box;
  GcodeStats s = accumulate(moves, layers, filament_diameter_mm, density_g_cm3, lim, [&](const GcodeMove& m, double xy) {
    ext[m.type] += xy;
    fil[m.type] += m.e;
    box[m.type].add(m.from);
    box[m.type].add(m.to);
  });
  s.extrusion_mm_by_type = std::move(ext);
  s.filament_mm_by_type = std::move(fil);
  s.extent_by_type = std::move(box);
  return s;
}

GcodeStats stats_from_moves(const std::vector<CompactMove>& moves, const std::vector<std::string>& type_names,
                            size_t layers, double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  std::vector<double> ext(type_names.size(), 0), fil(type_names.size(), 0);
  std::vector<char> seen(type_names.size(), 0);
  std::vector<BBox3d> box(type_names.size());
  GcodeStats s = accumulate(moves, layers, filament_diameter_mm, density_g_cm3, lim, [&](const CompactMove& m, double xy) {
    ext[m.type] += xy;
    fil[m.type] += m.e;
    seen[m.type] = 1;
    box[m.type].add(m.from);
    box[m.type].add(m.to);
  });
  // The writer interns names, so each appears once in the table and the sums
  // are the same additions in the same order as in the GcodeMove version.
  for (size_t t = 0; t < type_names.size(); ++t) {
    if (!seen[t]) continue;
    s.extrusion_mm_by_type[type_names[t]] += ext[t];
    s.filament_mm_by_type[type_names[t]] += fil[t];
    BBox3d& b = s.extent_by_type[type_names[t]];
    b.add(box[t].min);
    b.add(box[t].max);
  }
  return s;
}

GcodeStats stats_from_parsed(const ParsedGcode& g, double filament_diameter_mm, double density_g_cm3,
                             const KinematicLimits& lim) {
  return stats_from_moves(g.moves, g.layer_z.size(), filament_diameter_mm, density_g_cm3, lim);
}

}  // namespace curvy
