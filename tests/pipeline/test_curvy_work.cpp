// The curvy pattern's work estimated before it runs, and its budget: the figures
// follow the definition (area / pitch / step), the estimate from the mesh sees
// the columns under the overhangs, and a job over support.max_work is refused
// with the figures and the settings to change.
#include <gtest/gtest.h>

#include "curvy/core/error.hpp"
#include "curvy/pipeline/curvy_work.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

geo::ExPolygons square(double side) {
  geo::ExPolygon e;
  for (const Vec2d& p : {Vec2d{0, 0}, Vec2d{side, 0}, Vec2d{side, side}, Vec2d{0, side}})
    e.contour.push_back(geo::to_point(p));
  return {e};
}

TEST(CurvyWork, FromTheRegionsIsAreaOverPitchOverStep) {
  SupportResult support;
  support.layers.resize(5);
  for (size_t i : {1u, 2u, 4u}) support.layers[i].S = square(10);  // 3 layers of 100 mm^2
  Settings s;                                                       // d_max 2, d_min_ratio 0.3: d_min 0.6
  const CurvyWorkEstimate dense = estimate_curvy_work(support, s, std::vector<float>(4, 1.f));
  EXPECT_EQ(dense.layers, 3u);
  EXPECT_NEAR(dense.area_mm2, 300, 1e-6);
  EXPECT_NEAR(dense.d_sep_mm, 0.6, 1e-12);
  EXPECT_NEAR(dense.points, 300 / 0.6 / 0.15, 1e-6);  // step min(0.2, 0.6 / 4)
  // Q at most 0.5: the pitch cannot fall below 0.6 + 0.5 * 1.4 = 1.3 mm.
  const CurvyWorkEstimate half = estimate_curvy_work(support, s, {0.f, 0.5f, 0.25f});
  EXPECT_NEAR(half.d_sep_mm, 1.3, 1e-12);
  EXPECT_NEAR(half.points, 300 / 1.3 / 0.15, 1e-6);
  s.support.d_max = 0.3;
  s.support.d_min_ratio = 0.05;  // d_min 0.015, step 0.00375: 900 times the points
  EXPECT_NEAR(estimate_curvy_work(support, s, {1.f}).points, 300 / 0.015 / 0.00375, 1e-3);
}

// A plate at z 10..12 half over a base at z 0..2: the half over the base carries
// an 8 mm column, the other half a 10 mm one down to the bed.
TEST(CurvyWork, FromTheMeshIsTheColumnsUnderTheOverhangs) {
  const TriangleMesh m = test::merge({test::make_box(10, 10, 2), test::make_box(10, 10, 2, {5, 0, 10})});
  Settings s;
  const CurvyWorkEstimate w = estimate_curvy_work(m, s, std::vector<float>(m.vertices.size(), 1.f));
  EXPECT_NEAR(w.area_mm2, (50 * 8 + 50 * 10) / 0.2, 1e-6);
  EXPECT_EQ(w.layers, 60u);
  EXPECT_NEAR(w.points, 4500 / 0.6 / 0.15, 1e-6);
  EXPECT_EQ(estimate_curvy_work(test::make_box(10, 10, 2), s, {}).points, 0.0);
}

TEST(CurvyWork, OverTheBudgetIsRefusedNamingTheFiguresAndTheSettings) {
  Settings s;
  CurvyWorkEstimate w;
  w.points = 3.6e8;
  w.area_mm2 = 20240;
  w.d_sep_mm = 0.015;
  w.layers = 250;
  try {
    check_curvy_work(w, s);
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadSettings));
    const std::string m = e.what();
    for (const char* piece : {"the curvy pattern would trace about 360 million points", "support area 2.024e+04 mm^2",
                              "down to 0.015 mm over 250 layers", "more than support.max_work = 5e+07",
                              "raise support.max_work", "support.d_max / support.d_min_ratio", "print.layer_height"})
      EXPECT_NE(m.find(piece), std::string::npos) << piece << " not in: " << m;
  }
  s.support.max_work = 4e8;
  EXPECT_NO_THROW(check_curvy_work(w, s));
}

}  // namespace
