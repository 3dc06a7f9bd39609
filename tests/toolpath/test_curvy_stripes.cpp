// The stripes placement's level set (toolpath/curvy/stripes.hpp) on hand-made phase
// fields: where the lines go, that they run from rim to rim, and that the sign flips of a
// line field (the node's sheet) make no line of their own.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "curvy/toolpath/curvy/stripes.hpp"

using namespace curvy;
using namespace curvy::curvy_phase;

namespace {

// A lattice of nx x ny nodes, h apart, from the origin, every node set, psi from `phase`.
template <class F>
PhaseField field(int nx, int ny, double h, F phase, float ang = float(std::numbers::pi / 2)) {
  PhaseField ph;
  ph.h = h;
  ph.nx = nx;
  ph.ny = ny;
  ph.psi.resize(ph.size());
  ph.amp.assign(ph.size(), 1.0f);
  ph.ang.assign(ph.size(), ang);
  ph.set.assign(ph.size(), 1);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const double t = phase(ph.at(x, y));
      ph.psi[ph.index(x, y)] = {float(std::cos(t)), float(std::sin(t))};
    }
  return ph;
}

double length(const std::vector<Vec2d>& l) {
  double s = 0;
  for (size_t k = 1; k < l.size(); ++k) s += norm(l[k] - l[k - 1]);
  return s;
}

}  // namespace

// A plane wave of period d across y: one straight line per period, at phase 0, each from
// the left rim of the lattice to the right one.
TEST(CurvyStripes, PlaneWaveGivesParallelLinesFromRimToRim) {
  const double h = 0.4, d = 2.0;
  const int nx = 51, ny = 41;  // 20 x 16 mm
  const PhaseField ph = field(nx, ny, h, [&](Vec2d p) { return 2 * std::numbers::pi * (p.y - 0.5) / d; });
  const Lines lines = phase_lines(ph);
  // Phase 0 at y = 0.5 + k·2 inside [0, 16]: 0.5, 2.5, ..., 14.5.
  ASSERT_EQ(lines.size(), 8u);
  std::vector<double> ys;
  for (const auto& l : lines) {
    EXPECT_NEAR(length(l), 20.0, 1e-6) << "a line spans the lattice";
    double lo = 1e9, hi = -1e9;
    for (const Vec2d& p : l) { lo = std::min(lo, p.y); hi = std::max(hi, p.y); }
    EXPECT_LT(hi - lo, 1e-3) << "straight along x";
    ys.push_back(lo);
  }
  std::sort(ys.begin(), ys.end());
  for (size_t k = 0; k < ys.size(); ++k) EXPECT_NEAR(ys[k], 0.5 + 2.0 * double(k), 1e-3);
}

// The same wave, with the right half of the nodes in the opposite sheet (psi conjugated:
// the phase counts the other way): the same lines, and none along the seam.
TEST(CurvyStripes, OppositeSheetMakesNoSeamLine) {
  const double h = 0.4, d = 2.0;
  const auto wave = [&](Vec2d p) { return 2 * std::numbers::pi * (p.y - 0.5) / d; };
  PhaseField ph = field(51, 41, h, wave);
  // The sheets as stored angles (mod π): 0.77 on the left, 2.37 on the right, more than a
  // quarter turn apart, so the right half is read conjugated, as it is stored.
  for (int y = 0; y < ph.ny; ++y)
    for (int x = 0; x < ph.nx; ++x) {
      const size_t k = ph.index(x, y);
      ph.ang[k] = x < 26 ? 0.77f : 2.37f;
      if (x >= 26) ph.psi[k] = std::conj(ph.psi[k]);
    }
  const Lines lines = phase_lines(ph);
  double total = 0;
  for (const auto& l : lines) {
    total += length(l);
    double lo = 1e9, hi = -1e9;
    for (const Vec2d& p : l) { lo = std::min(lo, p.y); hi = std::max(hi, p.y); }
    EXPECT_LT(hi - lo, 1e-3) << "no line runs along the seam (x = 10.4)";
  }
  EXPECT_NEAR(total, 8 * 20.0, 1e-3) << "the eight lines, unbroken by the seam";
}

// Where psi is near zero (its amplitude below the threshold), no line is drawn: lines end
// there, as at a zero of the field.
TEST(CurvyStripes, NoLineThroughAZero) {
  PhaseField ph = field(51, 41, 0.4, [](Vec2d p) { return 2 * std::numbers::pi * (p.y - 0.5) / 2.0; });
  for (int y = 0; y < ph.ny; ++y)
    for (int x = 20; x <= 30; ++x) ph.amp[ph.index(x, y)] = 0.0f;
  for (const auto& l : phase_lines(ph))
    for (const Vec2d& p : l) EXPECT_FALSE(p.x > 8.0 + 1e-6 && p.x < 12.0 - 1e-6) << "a line through the zero at x " << p.x;
}

TEST(CurvyStripes, LatticeFollowsTheSmallestSpacing) {
  EXPECT_DOUBLE_EQ(phase_lattice_mm(2.0), 0.4);   // d_max 2 at Q = 0: five nodes per period (the cap)
  EXPECT_DOUBLE_EQ(phase_lattice_mm(0.6), 0.2);   // d_min 0.6 at Q = 1: three nodes per period
  EXPECT_DOUBLE_EQ(phase_lattice_mm(0.2), 0.1);   // never finer than 0.1 mm
  EXPECT_DOUBLE_EQ(phase_lattice_mm(5.0), 0.4);   // never coarser than 0.4 mm
}
