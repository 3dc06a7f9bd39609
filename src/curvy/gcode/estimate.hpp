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
  double accel_mm_s2 = 1000;
  double jerk_mm_s = 8;
};

/// A move to be timed: XYZ displacement, filament-only displacement, speed.
struct TimedMove {
  Vec3d delta;        ///< mm
  double e = 0;       ///< mm (for filament-only moves such as retractions)
  double feed_mm_s = 0;
};

/// Total time in seconds for the sequence of moves.
double estimate_time_s(const std::vector<TimedMove>& moves, const KinematicLimits& lim);

/// Time in seconds of one move of `length` mm from speed v0 to v1 with cruise v and accel a.
double trapezoid_time_s(double length, double v0, double v, double v1, double a);

}  // namespace curvy
