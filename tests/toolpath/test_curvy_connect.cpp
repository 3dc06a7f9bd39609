// Joining streamlines into toolpaths on synthetic layers (curvy.tex Sec.
// 3.4.3, connect_streamlines.hpp): connectors never cross a streamline or
// another connector, never run over another line's end, stay inside the
// domain; paths are the lines joined by the connectors; the Global method
// leaves no more paths than the paper's walk. Real layers: test_curvy_models.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "curvy_test_util.hpp"
#include "test_support.hpp"

using namespace curvy;
using namespace curvy::curvy_test;

namespace {

struct JoinCase {
  std::string name;
  geo::ExPolygons S;
  float D;
};

std::vector<JoinCase> join_cases() {
  std::vector<JoinCase> out;
  const auto holed = geo::difference_ex(rect(0, 0, 40, 30), disc(20, 15, 6, 64));
  for (float D : {0.f, 0.5f, 1.f}) {
    const std::string d = D == 0 ? "_D0" : D == 1 ? "_D1" : "_D05";
    out.push_back({"rect" + d, rect(0, 0, 40, 30), D});
    out.push_back({"disc" + d, disc(20, 20, 15), D});
    out.push_back({"lshape" + d, l_shape(), D});
    out.push_back({"holed" + d, holed, D});
  }
  return out;
}

void PrintTo(const JoinCase& c, std::ostream* os) { *os << c.name; }

}  // namespace

class CurvyConnect : public ::testing::TestWithParam<JoinCase> {};

TEST_P(CurvyConnect, ConnectorsCrossNothingAndGlobalLeavesNoMorePaths) {
  const JoinCase& c = GetParam();
  const SyntheticLayer L = make_layer(c.S, kPi / 6, [&](Vec2d) { return c.D; });
  const StreamlineOptions so = pipeline_streamline_options();
  const auto lines = trimmed(place_streamlines(L.B, L.spacing(), L.dom, {}, so), L.inner, so.min_length_mm);
  ASSERT_GT(lines.size(), 3u);
  const ConnectResult paper = connect_streamlines(lines, L.inner, pipeline_connect_options(JoinMethod::Paper));
  const ConnectResult global = connect_streamlines(lines, L.inner, pipeline_connect_options(JoinMethod::Global));
  check_connectors(lines, L.inner, paper, c.name + " paper");
  check_connectors(lines, L.inner, global, c.name + " global");
  // FAILS against 6c6606a (implementation, not test): 10 of 12 cases, e.g. rect D0 14 vs 8, rect D1 47 vs 38.
  EXPECT_LE(global.paths.size(), paper.paths.size()) << lines.size() << " lines";
  EXPECT_LT(global.paths.size(), lines.size()) << "some lines are joined";
}

INSTANTIATE_TEST_SUITE_P(Synthetic, CurvyConnect, ::testing::ValuesIn(join_cases()),
                         [](const ::testing::TestParamInfo<JoinCase>& i) { return i.param.name; });

// segments_cross: a proper crossing counts, touching ends and collinear overlap do not.
TEST(CurvyConnectPrimitives, SegmentsCross) {
  EXPECT_TRUE(segments_cross({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(segments_cross({0, 0}, {1, 1}, {1, 1}, {2, 0}));   // shared end
  EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {1, 0}, {1, 1}));   // T: end on the other
  EXPECT_FALSE(segments_cross({0, 0}, {1, 0}, {2, 1}, {3, -1}));  // apart
}

// Two ends on the domain boundary are joined along it (the shorter arc); two
// interior ends by a straight segment.
TEST(CurvyConnectPrimitives, BoundaryAndStraightConnectors) {
  const auto dom = rect(0, 0, 20, 10);
  // Two vertical lines from the bottom edge to y = 8: their bottom ends lie on
  // the boundary, their top ends inside.
  const std::vector<Polyline> lines{{{5, 0}, {5, 8}}, {{7, 0}, {7, 8}}, {{9, 0}, {9, 8}}};
  const ConnectResult r = connect_streamlines(lines, dom, pipeline_connect_options(JoinMethod::Global));
  check_connectors(lines, dom, r, "three lines");
  EXPECT_EQ(r.paths.size(), 1u);
  ASSERT_EQ(r.connectors.size(), 2u);
  EXPECT_EQ(r.straight, 1u);
  EXPECT_EQ(r.along_boundary, 1u);
  for (const auto& c : r.connectors) {
    const bool bottom = std::abs(c.front().y) < 1e-6;
    for (const auto& q : c) EXPECT_NEAR(q.y, bottom ? 0.0 : 8.0, 1e-6) << "a connector along y = 0 or straight at y = 8";
    EXPECT_NEAR(polyline_length(c), 2.0, 1e-6);
  }
}
