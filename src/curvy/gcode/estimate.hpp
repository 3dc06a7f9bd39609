#pragma once
// Print-time estimate with a kinematic model: each move accelerates and
// decelerates with a constant acceleration (trapezoid or triangle profile);
// the speed at a junction is limited by the classic jerk rule, then made
// reachable in both directions by forward/backward passes (as Marlin's planner
// does). Retractions and Z moves are timed at their own speeds.
#include <vector>

#include "curvy/core/vec.hpp"

namespace curvy {

struct KinematicLimits {
  double accel_mm_s2 = 1000;       ///< extruding moves (Marlin M204 P)
  double jerk_mm_s = 8;            ///< classic jerk, X and Y (M205 X Y)
  double travel_accel_mm_s2 = 0;   ///< moves that do not extrude (M204 T); 0: accel_mm_s2
  double retract_accel_mm_s2 = 0;  ///< filament-only moves (M204 R); 0: accel_mm_s2
  double max_feedrate_mm_s = 0;    ///< cap on X/Y speed (M203 X Y); 0: none
  double axis_accel_mm_s2 = 0;     ///< cap on every acceleration but retraction's (M201 X Y); 0: none
};

/// A move to be timed: XYZ displacement, filament-only displacement, speed.
struct TimedMove {
  Vec3d delta;        ///< mm
  double e = 0;       ///< mm (for filament-only moves such as retractions)
  double feed_mm_s = 0;
};

/// Total time in seconds for the sequence of moves.
double estimate_time_s(const std::vector<TimedMove>& moves, const KinematicLimits& lim);

/// The time of each move in seconds, as estimate_time_s plans them (the same sum):
/// what a feature's share of the print time is made of.
std::vector<double> estimate_move_times_s(const std::vector<TimedMove>& moves, const KinematicLimits& lim);

/// Whether `m` is a filament-only move (a retraction or its undoing) that stops the
/// head: the planner's chain of connected moves ends with it, so the moves after it
/// are timed the same whether or not the moves before it are in the sequence.
bool ends_chain(const TimedMove& m);

/// Time in seconds of one move of `length` mm from speed v0 to v1 with cruise v and accel a.
double trapezoid_time_s(double length, double v0, double v, double v1, double a);

}  // namespace curvy
