// B^i on synthetic support polygons with S = E (Ulu et al., arXiv:2102.10013, Sec. 3.4.1): the
// field's line is the boundary normal on ∂E and d ⊥ f inside O (E offset
// inwards by the transition width), in both representations.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "curvy_test_util.hpp"
#include "test_support.hpp"

using namespace curvy;
using namespace curvy::curvy_test;

namespace {

struct FieldCase {
  std::string name;
  geo::ExPolygons S;
  FieldRepresentation rep;
};

std::vector<FieldCase> field_cases() {
  std::vector<FieldCase> out;
  for (auto rep : {FieldRepresentation::Paper, FieldRepresentation::DoubledAngle}) {
    const std::string r = rep == FieldRepresentation::Paper ? "_paper" : "_doubled";
    out.push_back({"rect" + r, rect(0, 0, 30, 20), rep});
    out.push_back({"disc" + r, disc(15, 15, 12), rep});
    out.push_back({"lshape" + r, l_shape(), rep});
  }
  return out;
}

// f = 30°, so neither f nor d is along an edge of the rectangle or the L.
constexpr double kF = kPi / 6;

void PrintTo(const FieldCase& c, std::ostream* os) { *os << c.name; }

}  // namespace

class CurvyField : public ::testing::TestWithParam<FieldCase> {};

// Just inside ∂E the line is the boundary normal. Sampled δ = 0.15 mm inside,
// away from corners (1 mm: there the nearest edge is ambiguous). The field is
// built with a 10 mm transition here so that the linear blend towards d over
// δ plus a cell (at most 0.35/10 of the angle between normal and d, ≤ 3.2°)
// stays inside the 5° allowed; the boundary condition must hold for any width.
// The paper's representation stores θ from Γ = f and jumps where θ wraps (lines
// along Γ, documented in the header): boundary points whose normal is within 10°
// of f are not checked for it (only the disc has such points).
TEST_P(CurvyField, PerpendicularToTheBoundaryJustInside) {
  const FieldCase& c = GetParam();
  const SyntheticLayer L = make_layer(c.S, kF, [](Vec2d) { return 0.f; }, c.rep, 10.0);
  const double delta = 0.15, corner_skip = 1.0, tol_deg = 5.0;
  const auto corners = corners_of(c.S, 10.0);
  size_t checked = 0, bad = 0;
  double worst = 0;
  Vec2d worst_at{};
  for (const auto& ring : rings_of(c.S)) {
    for (size_t k = 0; k + 1 < ring.size(); ++k) {
      const Vec2d a = ring[k], b = ring[k + 1];
      const double len = norm(b - a);
      if (len < 1e-9) continue;
      const Vec2d t = (b - a) * (1 / len);
      Vec2d n{-t.y, t.x};
      for (double s = 0; s <= len; s += 0.25) {
        const Vec2d p = a + t * s;
        bool near_corner = false;
        for (const auto& q : corners) near_corner |= norm(q - p) < corner_skip;
        if (near_corner) continue;
        Vec2d in = p + n * delta;
        if (!geo::contains(c.S, geo::to_point(in))) in = p - n * delta;
        ASSERT_TRUE(geo::contains(c.S, geo::to_point(in)));
        if (c.rep == FieldRepresentation::Paper && line_angle_deg(n, dir(kF)) < 10) continue;
        const double err = line_angle_deg(L.B.direction(in), n);
        ++checked;
        if (err > tol_deg) ++bad;
        if (err > worst) { worst = err; worst_at = in; }
      }
    }
  }
  ASSERT_GT(checked, 50u);
  // FAILS against 6c6606a (implementation, not test): disc_paper, 6 of 342 points, worst 5.18° (marginal;
  // the paper form blends θ linearly, plus the 0.1 mm ring simplification of the disc).
  EXPECT_EQ(bad, 0u) << bad << " of " << checked << " points just inside ∂E deviate more than " << tol_deg
                     << "° from the normal; worst " << worst << "° at (" << worst_at.x << ", " << worst_at.y << ")";
}

// Inside O (E shrunk by the transition width) the line is d ⊥ f. Checked at the
// cell centres of E shrunk by the width plus 0.1 mm (the field's 0.1 mm ring
// simplification) plus two cells (the bilinear read's neighbours), round joins
// (a mitred inward offset comes closer than the width to a reflex corner).
TEST_P(CurvyField, AlongDInsideTheEffectiveInfillRegion) {
  const FieldCase& c = GetParam();
  const double tw = 2.0;
  const SyntheticLayer L = make_layer(c.S, kF, [](Vec2d) { return 0.f; }, c.rep, tw);
  const auto O = geo::offset_ex(c.S, -(tw + 0.1 + 2 * kCell), ClipperLib::jtRound);
  ASSERT_FALSE(O.empty());
  const Vec2d d = dir(kF + kPi / 2);
  size_t checked = 0, bad = 0;
  double worst = 0;
  for (size_t i = 0; i < L.g.size(); ++i) {
    const Vec2d p = L.g.center(i);
    if (!geo::contains(O, geo::to_point(p))) continue;
    double strength = 0;
    const double err = line_angle_deg(L.B.direction(p, &strength), d);
    ++checked;
    worst = std::max(worst, err);
    if (err > 1.0) ++bad;
    EXPECT_GT(strength, 0.99) << "inside O the field is d alone, not a weak blend";
  }
  ASSERT_GT(checked, 100u);
  EXPECT_EQ(bad, 0u) << bad << " of " << checked << " cells of O off d by more than 1°; worst " << worst << "°";
}

INSTANTIATE_TEST_SUITE_P(Synthetic, CurvyField, ::testing::ValuesIn(field_cases()),
                         [](const ::testing::TestParamInfo<FieldCase>& i) { return i.param.name; });
