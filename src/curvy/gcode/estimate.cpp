#include "curvy/gcode/estimate.hpp"

#include <algorithm>
#include <cmath>

namespace curvy {

namespace {

/// Moves shorter than this (mm) have no direction; they are timed as filament-only moves.
constexpr double kMinMoveMm = 1e-9;

/// One move prepared for planning: length, unit direction and cruise speed.
struct PlannedMove {
  double length = 0;
  Vec3d dir;
  double cruise = 0;
  double accel = 0;
  size_t index = 0;  ///< position in the input sequence
};

/// Classic (Marlin 1.x) jerk rule: the highest speed at which the step from
/// direction a to direction b changes no axis velocity by more than `jerk`.
double jerk_junction_speed(const PlannedMove& a, const PlannedMove& b, double jerk) {
  const double v = std::min(a.cruise, b.cruise);
  const Vec3d dv = b.dir - a.dir;
  const double max_component = std::max({std::abs(dv.x), std::abs(dv.y), std::abs(dv.z)});
  if (max_component * v <= jerk) return v;
  return jerk / max_component;
}

/// Times one chain of connected moves (from rest to rest); each move's time goes to
/// times[move.index] when `times` is given.
double chain_time_s(const std::vector<PlannedMove>& chain, double jerk, double* times) {
  const size_t n = chain.size();
  if (n == 0) return 0;
  // v[i] is the speed at the start of move i; v[n] the speed at the end of the chain.
  std::vector<double> v(n + 1, 0.0);
  for (size_t i = 1; i < n; ++i) v[i] = jerk_junction_speed(chain[i - 1], chain[i], jerk);
  // Backward pass: every move must be able to decelerate to its exit speed.
  for (size_t i = n; i-- > 0;)
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * chain[i].accel * chain[i].length));
  // Forward pass: every move must be able to accelerate to its exit speed.
  for (size_t i = 0; i < n; ++i)
    v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2 * chain[i].accel * chain[i].length));
  double t = 0;
  for (size_t i = 0; i < n; ++i) {
    const double ti = trapezoid_time_s(chain[i].length, v[i], chain[i].cruise, v[i + 1], chain[i].accel);
    if (times) times[chain[i].index] = ti;
    t += ti;
  }
  return t;
}

}  // namespace

double trapezoid_time_s(double length, double v0, double v, double v1, double a) {
  if (length <= 0 || v <= 0) return 0;
  if (!(a > 0) || !std::isfinite(a)) return length / v;
  v0 = std::clamp(v0, 0.0, v);
  v1 = std::clamp(v1, 0.0, v);
  const double d_accel = (v * v - v0 * v0) / (2 * a);
  const double d_decel = (v * v - v1 * v1) / (2 * a);
  if (d_accel + d_decel <= length)
    return (v - v0) / a + (v - v1) / a + (length - d_accel - d_decel) / v;
  // Triangle: the peak speed where the acceleration and deceleration ramps meet.
  const double peak = std::sqrt((2 * a * length + v0 * v0 + v1 * v1) / 2);
  if (peak < std::max(v0, v1)) {
    // The end speeds are inconsistent with the length (the planner should not
    // produce this); assume a constant change of speed over the move.
    return 2 * length / (v0 + v1);
  }
  return (peak - v0) / a + (peak - v1) / a;
}

bool ends_chain(const TimedMove& m) {
  return m.feed_mm_s > 0 && std::isfinite(m.feed_mm_s) && !(norm(m.delta) > kMinMoveMm) &&
         std::abs(m.e) > kMinMoveMm;
}

namespace {

/// Plans and times `moves`; with `times` (one slot per move), each move's share.
double plan(const std::vector<TimedMove>& moves, const KinematicLimits& lim, double* times) {
  const double cap = lim.axis_accel_mm_s2 > 0 ? lim.axis_accel_mm_s2 : 1e300;
  const double accel = std::min(lim.accel_mm_s2, cap);
  const double travel_accel = std::min(lim.travel_accel_mm_s2 > 0 ? lim.travel_accel_mm_s2 : lim.accel_mm_s2, cap);
  const double retract_accel = lim.retract_accel_mm_s2 > 0 ? lim.retract_accel_mm_s2 : lim.accel_mm_s2;
  std::vector<PlannedMove> chain;
  chain.reserve(std::min<size_t>(moves.size(), 1 << 16));
  double total = 0;
  for (size_t k = 0; k < moves.size(); ++k) {
    const TimedMove& m = moves[k];
    if (!(m.feed_mm_s > 0) || !std::isfinite(m.feed_mm_s)) continue;  // cannot be timed
    const double len = norm(m.delta);
    if (len > kMinMoveMm) {
      const bool xy = std::hypot(m.delta.x, m.delta.y) > kMinMoveMm;
      const double cruise = xy && lim.max_feedrate_mm_s > 0 ? std::min(m.feed_mm_s, lim.max_feedrate_mm_s) : m.feed_mm_s;
      chain.push_back({len, m.delta / len, cruise, m.e > kMinMoveMm ? accel : travel_accel, k});
      continue;
    }
    if (std::abs(m.e) <= kMinMoveMm) continue;
    // A filament-only move stops the head: the chain before it ends at rest.
    total += chain_time_s(chain, lim.jerk_mm_s, times);
    chain.clear();
    const double t = trapezoid_time_s(std::abs(m.e), 0, m.feed_mm_s, 0, retract_accel);
    if (times) times[k] = t;
    total += t;
  }
  total += chain_time_s(chain, lim.jerk_mm_s, times);
  return total;
}

}  // namespace

double estimate_time_s(const std::vector<TimedMove>& moves, const KinematicLimits& lim) {
  return plan(moves, lim, nullptr);
}

std::vector<double> estimate_move_times_s(const std::vector<TimedMove>& moves, const KinematicLimits& lim) {
  std::vector<double> times(moves.size(), 0.0);
  plan(moves, lim, times.data());
  return times;
}

}  // namespace curvy
