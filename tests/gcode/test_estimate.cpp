// Time estimate against hand-computed kinematics.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/gcode/estimate.hpp"

namespace curvy {
namespace {

TEST(Estimate, SingleMoveFromRestIsLengthOverSpeedPlusSpeedOverAccel) {
  // Accelerate 0 -> 50 over 1.25 mm, cruise 97.5 mm, decelerate: 0.05 + 1.95 + 0.05 s.
  const double t = estimate_time_s({{{100, 0, 0}, 0, 50}}, {1000, 8});
  EXPECT_NEAR(t, 100.0 / 50 + 50.0 / 1000, 1e-9);
  EXPECT_NEAR(trapezoid_time_s(100, 0, 50, 0, 1000), 2.05, 1e-12);
}

TEST(Estimate, ShortMoveIsATriangle) {
  // 1 mm at a = 1000 never reaches 100 mm/s: half the length accelerating, half braking.
  EXPECT_NEAR(trapezoid_time_s(1, 0, 100, 0, 1000), 2 * std::sqrt(1.0 / 1000), 1e-12);
  EXPECT_NEAR(estimate_time_s({{{0, 1, 0}, 0, 100}}, {1000, 8}), 2 * std::sqrt(1.0 / 1000), 1e-12);
}

TEST(Estimate, TrapezoidWithEntryAndExitSpeeds) {
  // Entering at 10 and leaving at rest: ramps of 0.4 mm (10 -> 30) and 0.45 mm (30 -> 0), cruise between.
  const double a = 1000, v0 = 10, v = 30, v1 = 0, L = 10;
  const double d_up = (v * v - v0 * v0) / (2 * a), d_down = v * v / (2 * a);
  EXPECT_NEAR(trapezoid_time_s(L, v0, v, v1, a), (v - v0) / a + v / a + (L - d_up - d_down) / v, 1e-12);
  EXPECT_GT(trapezoid_time_s(1e-3, 40, 50, 0, 1000), 0);  // inconsistent ends stay finite and positive
  EXPECT_TRUE(std::isfinite(trapezoid_time_s(1e-3, 40, 50, 0, 1000)));
}

TEST(Estimate, CollinearSegmentsTakeTheSameTimeAsOneMove) {
  std::vector<TimedMove> split;
  for (int i = 0; i < 10; ++i) split.push_back({{7, 7, 0}, 0.1, 60});
  const double one = estimate_time_s({{{70, 70, 0}, 1.0, 60}}, {1500, 10});
  EXPECT_NEAR(estimate_time_s(split, {1500, 10}), one, 1e-9);
}

TEST(Estimate, RightAngleWithZeroJerkStops) {
  const std::vector<TimedMove> corner = {{{10, 0, 0}, 0, 50}, {{0, 10, 0}, 0, 50}};
  const double leg = trapezoid_time_s(10, 0, 50, 0, 1000);
  EXPECT_NEAR(estimate_time_s(corner, {1000, 0}), 2 * leg, 1e-12);
  // With jerk >= 50 the corner is taken at full speed: one 20 mm trapezoid.
  EXPECT_NEAR(estimate_time_s(corner, {1000, 60}), trapezoid_time_s(20, 0, 50, 0, 1000), 1e-12);
  // Jerk 8: the X velocity drops 8 -> 0 and Y rises 0 -> 8, so the junction speed is 8.
  const double j = 8;
  const double expect = 2 * trapezoid_time_s(10, 0, 50, j, 1000);
  EXPECT_NEAR(estimate_time_s(corner, {1000, j}), expect, 1e-12);
}

TEST(Estimate, ReversalIsSlowerThanAContinuingLine) {
  const std::vector<TimedMove> back = {{{10, 0, 0}, 0, 50}, {{-10, 0, 0}, 0, 50}};
  const std::vector<TimedMove> on = {{{10, 0, 0}, 0, 50}, {{10, 0, 0}, 0, 50}};
  // A reversal changes X velocity by 2v: the junction speed is jerk / 2.
  EXPECT_NEAR(estimate_time_s(back, {1000, 8}), 2 * trapezoid_time_s(10, 0, 50, 4, 1000), 1e-12);
  EXPECT_LT(estimate_time_s(on, {1000, 8}), estimate_time_s(back, {1000, 8}));
}

TEST(Estimate, ShortMovesBetweenLongOnesCannotReachFullSpeed) {
  // 0.5 mm between two long collinear moves at the same speed: no slowdown needed.
  const std::vector<TimedMove> line = {{{50, 0, 0}, 0, 50}, {{0.5, 0, 0}, 0, 50}, {{50, 0, 0}, 0, 50}};
  EXPECT_NEAR(estimate_time_s(line, {1000, 8}), trapezoid_time_s(100.5, 0, 50, 0, 1000), 1e-12);
  // A final 0.1 mm move must end at rest: its entry speed is at most sqrt(2 a L).
  const std::vector<TimedMove> tail = {{{50, 0, 0}, 0, 50}, {{0.1, 0, 0}, 0, 50}};
  const double v = std::sqrt(2 * 1000 * 0.1);
  EXPECT_NEAR(estimate_time_s(tail, {1000, 8}),
              trapezoid_time_s(50, 0, 50, v, 1000) + trapezoid_time_s(0.1, v, 50, 0, 1000), 1e-12);
}

TEST(Estimate, RetractionAndZMovesAreTimedAtTheirFeed) {
  // 0.8 mm of filament at 35 mm/s: 2 * 0.6125 mm of ramps > 0.8 mm, so a triangle.
  const double retract = estimate_time_s({{{0, 0, 0}, -0.8, 35}}, {1000, 8});
  EXPECT_NEAR(retract, 2 * std::sqrt(0.8 / 1000), 1e-12);
  // A retraction between two collinear moves stops the head.
  const std::vector<TimedMove> with = {{{10, 0, 0}, 0, 50}, {{0, 0, 0}, -0.8, 35}, {{10, 0, 0}, 0, 50}};
  EXPECT_NEAR(estimate_time_s(with, {1000, 8}), 2 * trapezoid_time_s(10, 0, 50, 0, 1000) + retract, 1e-12);
  EXPECT_NEAR(estimate_time_s({{{0, 0, 5}, 0, 10}}, {1000, 8}), trapezoid_time_s(5, 0, 10, 0, 1000), 1e-12);
  // Moves without a feed cannot be timed and add nothing.
  EXPECT_EQ(estimate_time_s({{{10, 0, 0}, 0, 0}}, {1000, 8}), 0);
}

// Per-move times are the planner's own split: they sum to the total, and a move's share
// follows its kinematics (the travel between two extrusions at its own acceleration).
TEST(Estimate, MoveTimesSumToTheTotalAndTravelsUseTheirAcceleration) {
  const std::vector<TimedMove> moves = {{{10, 0, 0}, 0.5, 50}, {{0, 0, 0}, -0.8, 35}, {{0, 20, 0}, 0, 150},
                                        {{0, 0, 0}, 0.8, 35},  {{10, 0, 0}, 0.5, 50}};
  KinematicLimits lim{1000, 8};
  lim.travel_accel_mm_s2 = 2000;
  const std::vector<double> t = estimate_move_times_s(moves, lim);
  ASSERT_EQ(t.size(), moves.size());
  double sum = 0;
  for (double x : t) sum += x;
  EXPECT_NEAR(sum, estimate_time_s(moves, lim), 1e-12);
  // Each move here is its own chain (retractions stop the head): from rest to rest.
  EXPECT_NEAR(t[0], trapezoid_time_s(10, 0, 50, 0, 1000), 1e-12);
  EXPECT_NEAR(t[2], trapezoid_time_s(20, 0, 150, 0, 2000), 1e-12);
  EXPECT_NEAR(t[4], t[0], 1e-12);
  // The X/Y feedrate cap and the axes' acceleration cap slow the travel down.
  lim.max_feedrate_mm_s = 100;
  lim.axis_accel_mm_s2 = 500;
  EXPECT_NEAR(estimate_move_times_s(moves, lim)[2], trapezoid_time_s(20, 0, 100, 0, 500), 1e-12);
  EXPECT_NEAR(estimate_move_times_s(moves, lim)[0], trapezoid_time_s(10, 0, 50, 0, 500), 1e-12);
}

}  // namespace
}  // namespace curvy
