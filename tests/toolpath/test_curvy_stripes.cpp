// The stripes placement's lines (toolpath/curvy/stripes.hpp), the zero set of Re psi, on
// hand-made phase fields: where the lines go, that they run from rim to rim, that the sign
// flips of a line field (the node's sheet) make no line of their own, and that where psi
// has a zero, two lines meet in a hairpin instead of ending.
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

// The phase of a plane wave whose lines (phase π/2 + kπ) lie at y = 0.5 + k·d.
double wave_phase(Vec2d p, double d) { return std::numbers::pi * (p.y - 0.5) / d + std::numbers::pi / 2; }

// A plane wave turning by π per d across y: one straight line per d, each from the left
// rim of the lattice to the right one.
TEST(CurvyStripes, PlaneWaveGivesParallelLinesFromRimToRim) {
  const double h = 0.4, d = 2.0;
  const int nx = 51, ny = 41;  // 20 x 16 mm
  const PhaseField ph = field(nx, ny, h, [&](Vec2d p) { return wave_phase(p, d); });
  const Lines lines = phase_lines(ph);
  // Lines at y = 0.5 + k·2 inside [0, 16]: 0.5, 2.5, ..., 14.5.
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
  const auto wave = [&](Vec2d p) { return wave_phase(p, d); };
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

// A zero of psi (a dislocation: the wave with a phase that winds once around (10.2, 8.1)):
// one side has two lines more than the other, and they meet in a hairpin whose tip is at
// the zero. No line ends inside the lattice.
TEST(CurvyStripes, ZeroOfPsiMakesAHairpinNotTwoEnds) {
  const double h = 0.4, d = 2.0;
  const Vec2d z{10.2, 8.1};
  const PhaseField ph = field(51, 41, h, [&](Vec2d p) { return wave_phase(p, d) + std::atan2(p.y - z.y, p.x - z.x); });
  const Lines lines = phase_lines(ph);
  auto on_rim = [](const Vec2d& p) { return p.x < 1e-6 || p.x > 20 - 1e-6 || p.y < 1e-6 || p.y > 16 - 1e-6; };
  int hairpins = 0;
  for (const auto& l : lines) {
    ASSERT_GE(l.size(), 2u);
    const bool closed = norm(l.front() - l.back()) < 1e-9;
    if (!closed) {
      EXPECT_TRUE(on_rim(l.front())) << "a line ends inside at " << l.front().x << ", " << l.front().y;
      EXPECT_TRUE(on_rim(l.back())) << "a line ends inside at " << l.back().x << ", " << l.back().y;
    }
    // A hairpin: both ends on the same side rim, and it reaches round the zero.
    if (!closed && std::abs(l.front().x - l.back().x) < 1e-6) {
      double reach = l.front().x < 10 ? -1e9 : 1e9;
      for (const Vec2d& p : l) reach = l.front().x < 10 ? std::max(reach, p.x) : std::min(reach, p.x);
      if (std::abs(reach - z.x) < 2.0) ++hairpins;
    }
  }
  EXPECT_EQ(hairpins, 1) << "the two extra lines of one side meet around the zero";
}

TEST(CurvyStripes, LatticeFollowsTheSmallestSpacing) {
  EXPECT_DOUBLE_EQ(phase_lattice_mm(2.0), 0.4);   // d_max 2 at Q = 0: five nodes per period (the cap)
  EXPECT_DOUBLE_EQ(phase_lattice_mm(0.6), 0.2);   // d_min 0.6 at Q = 1: three nodes per period
  EXPECT_DOUBLE_EQ(phase_lattice_mm(0.2), 0.1);   // never finer than 0.1 mm
  EXPECT_DOUBLE_EQ(phase_lattice_mm(5.0), 0.4);   // never coarser than 0.4 mm
}
