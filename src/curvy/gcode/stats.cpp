#include "curvy/gcode/stats.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace curvy {

namespace {
/// XY lengths below this (mm) count as "not moving in XY" (pure E or Z moves).
constexpr double kMinXyMm = 1e-9;

template <class Move>
std::vector<TimedMove> timed_moves_of(const Move* moves, size_t n) {
  std::vector<TimedMove> out;
  out.reserve(n);
  for (size_t k = 0; k < n; ++k) out.push_back({moves[k].to - moves[k].from, moves[k].e, moves[k].feed_mm_s});
  return out;
}

bool extrudes(double e) { return e > 1e-9; }

/// The running totals of accumulate, carried from one piece of the moves to the next.
struct Running {
  GcodeStats s;
  bool prev_retracting = false;
  double net_e = 0, pending = 0;
};

// The one definition of the totals, over one piece of the moves; add_type(m, xy)
// books an extruding XY move under its feature type. add_time(m, t) books t
// seconds under the feature type of extruding move m: its own time and that of
// the moves since the last extrusion (the travel into it). A piece must end
// where the estimator's chain does (after a filament-only move, see
// estimate.hpp) or at the last move: then the pieces give every move the time
// the whole sequence would, and the sums are the same additions in the same order.
template <class Move, class AddType, class AddTime>
void accumulate_piece(Running& r, const Move* moves, size_t n, const KinematicLimits& lim, AddType add_type,
                      AddTime add_time) {
  GcodeStats& s = r.s;
  for (size_t k = 0; k < n; ++k) {
    const Move& m = moves[k];
    r.net_e += m.e;
    s.filament_mm = std::max(s.filament_mm, r.net_e);
    const double xy = std::hypot(m.to.x - m.from.x, m.to.y - m.from.y);
    if (extrudes(m.e) && xy > kMinXyMm) {
      add_type(m, xy);
    } else if (!extrudes(m.e)) {
      s.travel_mm += xy;
    }
    const bool retracting = m.e < -1e-9;
    if (retracting && !r.prev_retracting) ++s.retractions;
    r.prev_retracting = retracting;
  }
  const std::vector<double> times = estimate_move_times_s(timed_moves_of(moves, n), lim);
  for (size_t k = 0; k < n; ++k) {
    s.print_time_s += times[k];
    r.pending += times[k];
    const Move& m = moves[k];
    if (extrudes(m.e) && std::hypot(m.to.x - m.from.x, m.to.y - m.from.y) > kMinXyMm) {
      add_time(m, r.pending);
      r.pending = 0;
    }
  }
}

GcodeStats finish_totals(Running& r, size_t layers, double filament_diameter_mm, double density_g_cm3) {
  GcodeStats s = std::move(r.s);
  s.layers = layers;
  const double area_mm2 = kPi * filament_diameter_mm * filament_diameter_mm / 4;
  s.filament_cm3 = s.filament_mm * area_mm2 / 1000.0;
  s.filament_g = s.filament_cm3 * density_g_cm3;
  return s;
}

}  // namespace

std::vector<TimedMove> timed_moves(const std::vector<GcodeMove>& moves) {
  return timed_moves_of(moves.data(), moves.size());
}

GcodeStats stats_from_moves(const std::vector<GcodeMove>& moves, size_t layers,
                            double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  std::map<std::string, double> ext, fil, tim;
  std::map<std::string, BBox3d> box;
  Running r;
  accumulate_piece(
      r, moves.data(), moves.size(), lim,
      [&](const GcodeMove& m, double xy) {
        ext[m.type] += xy;
        fil[m.type] += m.e;
        box[m.type].add(m.from);
        box[m.type].add(m.to);
      },
      [&](const GcodeMove& m, double t) { tim[m.type] += t; });
  GcodeStats s = finish_totals(r, layers, filament_diameter_mm, density_g_cm3);
  s.extrusion_mm_by_type = std::move(ext);
  s.filament_mm_by_type = std::move(fil);
  s.time_s_by_type = std::move(tim);
  s.extent_by_type = std::move(box);
  return s;
}

struct CompactMoveStats::State {
  double filament_diameter_mm, density_g_cm3;
  KinematicLimits lim;
  Running r;
  std::vector<CompactMove> open;  ///< the moves since the last chain break
  std::vector<double> ext, fil, tim;
  std::vector<char> seen;
  std::vector<BBox3d> box;

  void fold() {  // the open piece into the totals
    accumulate_piece(
        r, open.data(), open.size(), lim,
        [&](const CompactMove& m, double xy) {
          grow(m.type);
          ext[m.type] += xy;
          fil[m.type] += m.e;
          seen[m.type] = 1;
          box[m.type].add(m.from);
          box[m.type].add(m.to);
        },
        [&](const CompactMove& m, double t) {
          grow(m.type);
          tim[m.type] += t;
        });
    open.clear();
  }
  void grow(std::uint32_t t) {
    if (t < ext.size()) return;
    ext.resize(t + 1, 0), fil.resize(t + 1, 0), tim.resize(t + 1, 0), seen.resize(t + 1, 0), box.resize(t + 1);
  }
};

CompactMoveStats::CompactMoveStats(double filament_diameter_mm, double density_g_cm3, const KinematicLimits& lim)
    : st_(std::make_unique<State>(State{filament_diameter_mm, density_g_cm3, lim, {}, {}, {}, {}, {}, {}, {}})) {}
CompactMoveStats::~CompactMoveStats() = default;

void CompactMoveStats::add(const CompactMove* moves, size_t n) {
  for (size_t k = 0; k < n; ++k) {
    const CompactMove& m = moves[k];
    st_->open.push_back(m);
    if (ends_chain(TimedMove{m.to - m.from, m.e, m.feed_mm_s})) st_->fold();
  }
}

GcodeStats CompactMoveStats::finish(const std::vector<std::string>& type_names, size_t layers) {
  State& z = *st_;
  z.fold();
  z.grow(type_names.empty() ? 0 : std::uint32_t(type_names.size() - 1));
  GcodeStats s = finish_totals(z.r, layers, z.filament_diameter_mm, z.density_g_cm3);
  // The writer interns names, so each appears once in the table and the sums
  // are the same additions in the same order as in the GcodeMove version.
  for (size_t t = 0; t < type_names.size(); ++t) {
    if (!z.seen[t]) continue;
    s.extrusion_mm_by_type[type_names[t]] += z.ext[t];
    s.filament_mm_by_type[type_names[t]] += z.fil[t];
    s.time_s_by_type[type_names[t]] += z.tim[t];
    BBox3d& b = s.extent_by_type[type_names[t]];
    b.add(z.box[t].min);
    b.add(z.box[t].max);
  }
  return s;
}

GcodeStats stats_from_moves(const std::vector<CompactMove>& moves, const std::vector<std::string>& type_names,
                            size_t layers, double filament_diameter_mm, double density_g_cm3,
                            const KinematicLimits& lim) {
  CompactMoveStats acc(filament_diameter_mm, density_g_cm3, lim);
  acc.add(moves.data(), moves.size());
  return acc.finish(type_names, layers);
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
