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
// add_time(m, t) books t seconds under the feature type of extruding move m: its own
// time and that of the moves since the last extrusion (the travel into it).
template <class Move, class AddType, class AddTime>
GcodeStats accumulate(const std::vector<Move>& moves, size_t layers, double filament_diameter_mm,
                      double density_g_cm3, const KinematicLimits& lim, AddType add_type, AddTime add_time) {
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
  const std::vector<double> times = estimate_move_times_s(timed_moves_of(moves), lim);
  double pending = 0;
  for (size_t k = 0; k < moves.size(); ++k) {
    s.print_time_s += times[k];
    pending += times[k];
    const Move& m = moves[k];
    if (extrudes(m.e) && std::hypot(m.to.x - m.from.x, m.to.y - m.from.y) > kMinXyMm) {
      add_time(m, pending);
      pending = 0;
    }
  }
  return s;
}

}  // namespace

std::vector<TimedMove> timed_moves(const std::vector<GcodeMove>& moves) { return timed_moves_of(moves); }

GcodeStats stats_from_moves(const std::vector<GcodeMove>& moves, size_t layers,
                            double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  std::map<std::string, double> ext, fil, tim;
  std::map<std::string, BBox3d> box;
  GcodeStats s = accumulate(
      moves, layers, filament_diameter_mm, density_g_cm3, lim,
      [&](const GcodeMove& m, double xy) {
        ext[m.type] += xy;
        fil[m.type] += m.e;
        box[m.type].add(m.from);
        box[m.type].add(m.to);
      },
      [&](const GcodeMove& m, double t) { tim[m.type] += t; });
  s.extrusion_mm_by_type = std::move(ext);
  s.filament_mm_by_type = std::move(fil);
  s.time_s_by_type = std::move(tim);
  s.extent_by_type = std::move(box);
  return s;
}

GcodeStats stats_from_moves(const std::vector<CompactMove>& moves, const std::vector<std::string>& type_names,
                            size_t layers, double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  std::vector<double> ext(type_names.size(), 0), fil(type_names.size(), 0), tim(type_names.size(), 0);
  std::vector<char> seen(type_names.size(), 0);
  std::vector<BBox3d> box(type_names.size());
  GcodeStats s = accumulate(
      moves, layers, filament_diameter_mm, density_g_cm3, lim,
      [&](const CompactMove& m, double xy) {
        ext[m.type] += xy;
        fil[m.type] += m.e;
        seen[m.type] = 1;
        box[m.type].add(m.from);
        box[m.type].add(m.to);
      },
      [&](const CompactMove& m, double t) { tim[m.type] += t; });
  // The writer interns names, so each appears once in the table and the sums
  // are the same additions in the same order as in the GcodeMove version.
  for (size_t t = 0; t < type_names.size(); ++t) {
    if (!seen[t]) continue;
    s.extrusion_mm_by_type[type_names[t]] += ext[t];
    s.filament_mm_by_type[type_names[t]] += fil[t];
    s.time_s_by_type[type_names[t]] += tim[t];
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

void apply_machine_limits(const GcodeCommand& c, KinematicLimits& lim) {
  auto param = [&](char letter, double& out) {
    for (const auto& [l, v] : c.params)
      if (l == letter && v > 0 && std::isfinite(v)) { out = v; return true; }
    return false;
  };
  if (c.code == "M201") {
    // Per-axis caps: the planner's acceleration is the lower of the move's and the axes'.
    double x = 0, y = 0;
    const bool hx = param('X', x), hy = param('Y', y);
    if (hx || hy) lim.axis_accel_mm_s2 = std::min(hx ? x : y, hy ? y : x);
  } else if (c.code == "M203") {
    double x = 0, y = 0;
    const bool hx = param('X', x), hy = param('Y', y);
    if (hx || hy) lim.max_feedrate_mm_s = std::min(hx ? x : y, hy ? y : x);
  } else if (c.code == "M204") {
    double v = 0;
    if (param('S', v)) lim.accel_mm_s2 = lim.travel_accel_mm_s2 = v;  // S sets both (Marlin)
    if (param('P', v)) lim.accel_mm_s2 = v;
    if (param('T', v)) lim.travel_accel_mm_s2 = v;
    if (param('R', v)) lim.retract_accel_mm_s2 = v;
  } else if (c.code == "M205") {
    double x = 0, y = 0;
    const bool hx = param('X', x), hy = param('Y', y);
    if (hx || hy) lim.jerk_mm_s = std::min(hx ? x : y, hy ? y : x);
  }
}

KinematicLimits machine_limits_of(const ParsedGcode& g, KinematicLimits lim) {
  for (const GcodeCommand& c : g.commands) apply_machine_limits(c, lim);
  return lim;
}

}  // namespace curvy
