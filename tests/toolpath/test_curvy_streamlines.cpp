// Streamline placement on synthetic domains with a constant density D
// (Ulu et al., arXiv:2102.10013, Sec. 3.4.2, streamlines.hpp): the d_test separation, the spacing
// d_sep = d_min + (1 − D)(d_max − d_min), and no gap wider than d_max.
// Distances are measured to the lines' segments, independently of the
// implementation's point index and grids.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "curvy_test_util.hpp"
#include "test_support.hpp"

using namespace curvy;
using namespace curvy::curvy_test;

namespace {

struct LineCase {
  std::string name;
  geo::ExPolygons S;
  float D;  // constant density
};

std::vector<LineCase> line_cases() {
  std::vector<LineCase> out;
  for (float D : {0.f, 0.5f, 1.f}) {
    const std::string d = D == 0 ? "_D0" : D == 1 ? "_D1" : "_D05";
    out.push_back({"rect" + d, rect(0, 0, 40, 30), D});
    out.push_back({"disc" + d, disc(20, 20, 15), D});
    out.push_back({"lshape" + d, l_shape(), D});
  }
  return out;
}

constexpr double kF = kPi / 6;  // f = 30°

struct Placed {
  SyntheticLayer L;
  std::vector<Streamline> lines;
  StreamlineStats stats;
  StreamlineOptions opt;
};

Placed place(const LineCase& c) {
  Placed p{make_layer(c.S, kF, [&](Vec2d) { return c.D; }), {}, {}, pipeline_streamline_options()};
  p.lines = place_streamlines(p.L.B, p.L.spacing(), p.L.dom, {}, p.opt, &p.stats);
  return p;
}

void PrintTo(const LineCase& c, std::ostream* os) { *os << c.name; }

}  // namespace

class CurvyStreamlines : public ::testing::TestWithParam<LineCase> {};

// Every point of every line is at least d_test = test_ratio · d_sep from every
// other line, where test_ratio is that of the later of the two lines (a line
// keeps its own ratio from the lines already there: a gap-filling line, ratio
// 0.45, may come that close to an earlier line of ratio 0.7). One Euler step h
// of tolerance (the implementation tests points, the step overshoots the boundary by h).
TEST_P(CurvyStreamlines, KeepsDTestFromOtherLines) {
  const Placed p = place(GetParam());
  ASSERT_GT(p.lines.size(), 3u);
  const auto pts = points_of(p.lines);
  const LineIndex idx(pts, 1.0);
  const SpacingField sp = p.L.spacing();
  size_t checked = 0, bad = 0;
  double worst = 1e9;  // smallest distance / required
  std::string worst_at;
  for (size_t a = 0; a < pts.size(); ++a)
    for (const Vec2d& q : pts[a]) {
      ++checked;
      idx.each_within(q, 0.7 * p.opt.d_max_mm + 0.5, int(a), [&](int b, double d, Vec2d at) {
        const Streamline& later = p.lines[size_t(b)].order > p.lines[a].order ? p.lines[size_t(b)] : p.lines[a];
        const double need = double(later.test_ratio) * std::min(sp.d_sep(q), sp.d_sep(at)) - p.opt.step_mm;
        if (d < need) {
          ++bad;
          if (d / need < worst) {
            worst = d / need;
            std::ostringstream os;
            os << "line " << a << " at (" << q.x << ", " << q.y << ") is " << d << " mm from line " << b << ", needs " << need;
            worst_at = os.str();
          }
        }
      });
    }
  EXPECT_EQ(bad, 0u) << bad << " (point, segment) pairs closer than d_test - h, of " << checked << " points; worst: " << worst_at;
}

// The spacing: samples every 0.5 mm along the lines, more than d_max from the
// domain boundary (where lines end at an angle), distance to the nearest other
// line; the median is d_sep within ±15% (D ≡ 1: d_min, D ≡ 0: d_max). With D ≡ 0
// the spacing also stays at or below d_max: the 95th percentile ≤ 1.05 d_max.
TEST_P(CurvyStreamlines, SpacingFollowsTheDensity) {
  const LineCase& c = GetParam();
  const Placed p = place(c);
  const auto pts = points_of(p.lines);
  const LineIndex idx(pts, 1.0);
  const LineIndex boundary(rings_of(p.L.inner), 1.0);
  const double target = p.L.d_sep(c.D), far = 3 * p.opt.d_max_mm;
  std::vector<double> gaps;
  for (size_t a = 0; a < pts.size(); ++a)
    for (const Vec2d& q : resample(pts[a], 0.5)) {
      if (!geo::contains(p.L.inner, geo::to_point(q))) continue;
      if (boundary.nearest(q, p.opt.d_max_mm) < p.opt.d_max_mm) continue;
      gaps.push_back(std::min(far, idx.nearest(q, far, int(a))));
    }
  ASSERT_GT(gaps.size(), 50u);
  const double median = quantile(gaps, 0.5), q95 = quantile(gaps, 0.95);
  // The rectangle's field is parallel flow (d inside, the normals of parallel
  // edges at the rim): the spacing is d_sep within ±15%. The disc's and the L's
  // fields have singular points (a field normal to a closed outline cannot
  // turn into a constant d without them, Poincaré–Hopf), and lines diverge
  // around them; since d_max is a hard limit, every wedge wider than 1.1 d_sep
  // gets a gap-filling line down its middle, so the spacing there runs from
  // about d_sep/2 to d_sep: the median stays within [0.5, 1.15] of d_sep and
  // the 95th percentile at most 1.1 d_sep.
  const bool parallel_flow = c.name.rfind("rect", 0) == 0;
  if (parallel_flow) {
    EXPECT_NEAR(median / target, 1.0, 0.15) << "median spacing " << median << " mm, d_sep " << target << " mm (q95 " << q95
                                            << ", " << p.lines.size() << " lines, " << p.stats.gap_fill_lines << " gap-filling)";
  } else {
    EXPECT_GE(median / target, 0.5) << "median spacing " << median << " mm, d_sep " << target;
    EXPECT_LE(median / target, 1.15) << "median spacing " << median << " mm, d_sep " << target;
  }
  EXPECT_LE(q95, 1.1 * target + 0.2) << "95th percentile of the spacing " << q95 << " mm, d_sep " << target;
  if (c.D == 0) {
    EXPECT_LE(q95, 1.05 * p.opt.d_max_mm) << "95th percentile of the spacing with D ≡ 0";
  }
}

// No gap wider than d_max: every cell of the line domain has a line within
// d_max/2 + one cell. Excluded: the rim one line width wide (see below) and cells within d_max/2 + one cell of a corner of
// the domain (a vertex where the boundary turns by 20° or more). Why: at a
// corner the field is normal to one edge on one side of the bisector and to
// the other on the other side, so a line there runs from one edge to the
// bisector and stops (sharp turn); the line at distance a from the corner is
// about a long and is dropped when a < min_length (1 mm). The corner point is
// then about min_length = d_max/2 from the nearest kept line, and the cells
// beside it as close as d_max/2 to the corner are the ones "no line long enough
// fits" (streamlines.hpp). The header promises more, d_sep/2 rather than
// d_max/2 (with constant D), which is checked as well.
TEST_P(CurvyStreamlines, NoGapWiderThanDMax) {
  const LineCase& c = GetParam();
  const Placed p = place(c);
  const LineIndex idx(points_of(p.lines), 1.0);
  const auto corners = corners_of(p.L.inner, 20.0);
  const LineIndex rim(rings_of(p.L.inner), 1.0);
  constexpr double kRim = 0.4;
  const double d_max = p.opt.d_max_mm, excl = d_max / 2 + kCell;
  const double d_sep = p.L.d_sep(c.D);
  size_t cells = 0, excluded = 0, over_dmax = 0, over_dsep = 0;
  double worst = 0;
  Vec2d worst_at{};
  for (size_t i = 0; i < p.L.g.size(); ++i) {
    if (!p.L.dom[i]) continue;
    const Vec2d q = p.L.g.center(i);
    bool near_corner = false;
    for (const auto& k : corners) near_corner |= norm(k - q) < excl;
    // The rim (one line width): lines end on the boundary, at an angle, and the
    // boundary-following connectors run along it between their ends.
    near_corner |= rim.nearest(q, kRim) < kRim;
    if (near_corner) { ++excluded; continue; }
    ++cells;
    const double d = std::min(2 * d_max, idx.nearest(q, 2 * d_max));
    if (d > worst) { worst = d; worst_at = q; }
    if (d > d_max / 2 + kCell) ++over_dmax;
    if (d > d_sep / 2 + kCell) ++over_dsep;
  }
  ASSERT_GT(cells, 1000u);
  EXPECT_EQ(over_dmax, 0u) << over_dmax << " of " << cells << " cells farther than d_max/2 + cell from every line ("
                           << double(over_dmax) * kCell * kCell << " mm^2); largest gap 2 x " << worst << " mm at (" << worst_at.x
                           << ", " << worst_at.y << "); " << excluded << " corner cells not checked";
  // d_sep/2 (tighter than d_max/2 where D > 0) holds up to where no line of
  // min_length fits beside the boundary or a singular point: at most 0.5% of the cells.
  EXPECT_LE(over_dsep, cells / 200) << over_dsep << " of " << cells << " cells farther than d_sep/2 + cell (d_sep " << d_sep
                           << ") from every line (" << double(over_dsep) * kCell * kCell << " mm^2)";
}

// Lines start inside the domain and leave it by at most one step (the
// overshoot the trim to S^i cuts) plus half a cell diagonal (the domain is a
// mask of cells whose centres are inside the polygon), and none is shorter
// than min_length.
TEST_P(CurvyStreamlines, LinesStayInTheDomainAndAreLongEnough) {
  const Placed p = place(GetParam());
  const auto grown = geo::offset_ex(p.L.inner, p.opt.step_mm + kCell * std::sqrt(0.5) + 0.01);
  for (const auto& l : p.lines) {
    EXPECT_GE(l.length_mm(), p.opt.min_length_mm - 1e-9);
    for (const auto& q : l.pts) EXPECT_TRUE(geo::contains(grown, geo::to_point(q))) << q.x << ", " << q.y;
  }
}

INSTANTIATE_TEST_SUITE_P(Synthetic, CurvyStreamlines, ::testing::ValuesIn(line_cases()),
                         [](const ::testing::TestParamInfo<LineCase>& i) { return i.param.name; });
