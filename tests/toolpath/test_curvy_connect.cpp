// Joining streamlines into toolpaths on synthetic layers (Ulu et al., arXiv:2102.10013, Sec.
// 3.4.3, connect_streamlines.hpp): connectors never cross a streamline or
// another connector, never run over another line's end, stay inside the
// domain; paths are the lines joined by the connectors; the Global method
// leaves no more paths than the paper's walk. Real layers: test_curvy_models.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "curvy/toolpath/curvy/chains.hpp"
#include "curvy/toolpath/curvy/lone_stubs.hpp"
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

// Connectors keep clear of the perimeters above (ConnectOptions::keep_clear): a
// perimeter 0.2 mm inside the bottom edge, which the lines cross at 90 degrees,
// gets no connector along it (a pair of those ends joins through a V instead), nor
// where a line meets it at a shallow angle (a parallel contact either way; the
// pattern's grazing cut takes such a line's piece too).
TEST(CurvyConnectPrimitives, ConnectorsKeepClearOfCrossedPerimeters) {
  const auto dom = rect(0, 0, 20, 10);
  ConnectOptions opt = pipeline_connect_options(JoinMethod::Global);
  const std::vector<std::vector<Vec2d>> perimeter{{{0, 0.2}, {20, 0.2}}};
  const geo::PolylineSegments perimeter_index(perimeter);
  ConnectInput in;
  in.keep_clear = &perimeter_index;
  opt.keep_clear_radius_mm = 0.45;
  auto along_bottom = [](const ConnectResult& r) {
    size_t n = 0;
    for (const auto& c : r.connectors) {
      bool bottom = true;
      for (const auto& q : c) bottom = bottom && q.y < 0.5;
      n += bottom;
    }
    return n;
  };
  const std::vector<Polyline> crossing{{{5, 0}, {5, 8}}, {{7, 0}, {7, 8}}, {{9, 0}, {9, 8}}, {{11, 0}, {11, 8}}};
  const ConnectResult free = connect_streamlines(crossing, dom, pipeline_connect_options(JoinMethod::Global));
  const ConnectResult clear = connect_streamlines(crossing, dom, opt, in);
  check_connectors(crossing, dom, clear, "keep clear");
  EXPECT_GT(along_bottom(free), 0u) << "without keep_clear the bottom ends join along the edge";
  EXPECT_EQ(along_bottom(clear), 0u) << "no connector runs along the crossed perimeter";
  EXPECT_GT(clear.kept_clear, 0u);
  // The top ends join straight, away from the perimeter; a pair of bottom ends joins through
  // a V whose halves leave the perimeter at 45° (its apex 1 mm up, between the lines): a
  // zigzag of all four lines, and nothing runs along the perimeter.
  ASSERT_EQ(clear.connectors.size(), 3u);
  size_t top = 0, vee = 0;
  for (const auto& c : clear.connectors) {
    bool at_top = true;
    for (const auto& q : c) at_top = at_top && std::abs(q.y - 8.0) < 1e-6;
    top += at_top;
    if (at_top) continue;
    ASSERT_EQ(c.size(), 3u) << "the bottom connector is a V";
    EXPECT_NEAR(c.front().y, 0.0, 1e-6);
    EXPECT_NEAR(c.back().y, 0.0, 1e-6);
    EXPECT_NEAR(c[1].y, 1.0, 1e-6) << "its apex 1 mm back along the lines";
    for (size_t k = 1; k < c.size(); ++k)
      EXPECT_GE(geo::acute_angle_deg(c[k] - c[k - 1], Vec2d{1, 0}), 30.0) << "a half leaves the perimeter steeply";
    ++vee;
  }
  EXPECT_EQ(top, 2u);
  EXPECT_EQ(vee, 1u);
  // The same lines ending 0.05 mm outside the edge (within on_boundary_mm: on it, as the
  // trim leaves ends): the V's halves start outside, and still make the V.
  std::vector<Polyline> outside = crossing;
  for (auto& l : outside) l.front().y = -0.05;
  const ConnectResult out_clear = connect_streamlines(outside, dom, opt, in);
  EXPECT_EQ(out_clear.paths.size(), 1u) << "a zigzag of all four lines, through a V at the bottom";
  EXPECT_EQ(along_bottom(out_clear), 0u) << "and nothing runs along the perimeter";
  // A perimeter that runs along the edge where one line bends along it (meets it at a
  // shallow angle): the connector along it is refused too.
  // (Their other ends lie 10 mm apart on the top edge, too far to join: the bottom
  // connector is the only one possible at all.)
  const std::vector<Polyline> shallow{{{5, 0}, {5.1, 0.1}, {6, 0.15}, {6, 10}}, {{8, 0}, {8, 5}, {16, 5}, {16, 10}}};
  const ConnectResult shallow_free = connect_streamlines(shallow, dom, pipeline_connect_options(JoinMethod::Global));
  EXPECT_GT(along_bottom(shallow_free), 0u) << "without keep_clear the bottom ends join along the edge";
  const ConnectResult refused = connect_streamlines(shallow, dom, opt, in);
  check_connectors(shallow, dom, refused, "shallow");
  EXPECT_GT(refused.kept_clear, 0u);
  EXPECT_EQ(along_bottom(refused), 0u);
  // Nor where a line stops short of the perimeter (which the connector would then be
  // all that carries): a parallel contact is refused there too.
  // (As above, only the bottom connector is possible.)
  const std::vector<Polyline> short_of{{{5, 0.3}, {5, 10}}, {{6.5, 0}, {6.5, 5}, {15, 5}, {15, 10}}};
  const ConnectResult short_free = connect_streamlines(short_of, dom, pipeline_connect_options(JoinMethod::Global));
  EXPECT_GT(along_bottom(short_free), 0u) << "without keep_clear the ends at the bottom join";
  const ConnectResult short_clear = connect_streamlines(short_of, dom, opt, in);
  check_connectors(short_of, dom, short_clear, "stops short");
  EXPECT_EQ(along_bottom(short_clear), 0u);
  EXPECT_GT(short_clear.kept_clear, 0u);
}

// Connectors away from the object that are long for the lines they join are held back
// (ConnectOptions::carry_only_max_ratio), but a path shorter than stub_mm still joins a
// neighbour through one: a stub is never left printed alone when a connector could join it.
TEST(CurvyConnectPrimitives, StubsJoinThroughHeldBackConnectors) {
  const auto dom = rect(0, 0, 30, 20);
  ConnectOptions opt = pipeline_connect_options(JoinMethod::Global);
  opt.carry_only_max_ratio = 0.5;
  opt.stub_mm = 3.0;
  opt.stub_connector_max_mm = 3.0;
  // The object is nowhere above: every connector carries nothing.
  const geo::RasterGrid grid = geo::RasterGrid::covering(geo::bbox(dom), 0.5, 1.0);
  const std::vector<uint8_t> nothing(grid.size(), 0);
  ConnectInput in;
  in.grid = &grid;
  in.under_object = &nothing;
  // A 10 mm line and a 2 mm stub in line with it, 1.5 mm apart (interior ends): the
  // connector is more than half the stub, held back, and taken for the stub.
  const std::vector<Polyline> stub{{{5, 10}, {15, 10}}, {{16.5, 10}, {18.5, 10}}};
  const ConnectResult joined = connect_streamlines(stub, dom, opt, in);
  check_connectors(stub, dom, joined, "stub");
  EXPECT_EQ(joined.paths.size(), 1u) << "the stub joins the long line";
  // Two 4 mm lines 2.5 mm apart: held back (2.5 > 0.5 · 4), and neither is a stub.
  const std::vector<Polyline> pair{{{5, 10}, {9, 10}}, {{11.5, 10}, {15.5, 10}}};
  const ConnectResult apart = connect_streamlines(pair, dom, opt, in);
  EXPECT_EQ(apart.paths.size(), 2u) << "two lines longer than a stub stay apart: the connector costs more than it saves";
  // Without the ratio the same pair joins.
  opt.carry_only_max_ratio = 0;
  EXPECT_EQ(connect_streamlines(pair, dom, opt, in).paths.size(), 1u);
  // The stub pass joins nothing farther than stub_connector_max_mm.
  opt.carry_only_max_ratio = 0.5;
  opt.stub_connector_max_mm = 1.0;
  EXPECT_EQ(connect_streamlines(stub, dom, opt, in).paths.size(), 2u);
}

// A closed line (a loop of the level set) is opened where it passes nearest to an end of
// an open line, so the two print as one path; the loop is printed whole.
TEST(CurvyConnectPrimitives, LoopOpensToJoinANearEnd) {
  const auto dom = rect(0, 0, 30, 20);
  // A square loop around (15, 10), 4 mm a side, and a line from the left edge that stops
  // 1.5 mm short of its left side (an interior end).
  const Polyline loop{{13, 8}, {17, 8}, {17, 12}, {13, 12}, {13, 8}};
  const std::vector<Polyline> lines{{{0, 10}, {11.5, 10}}, loop};
  const ConnectResult r = connect_streamlines(lines, dom, pipeline_connect_options(JoinMethod::Global));
  check_connectors(lines, dom, r, "loop");
  ASSERT_EQ(r.paths.size(), 1u) << "the line and the loop: one path";
  ASSERT_EQ(r.connectors.size(), 1u);
  EXPECT_NEAR(polyline_length(r.connectors[0]), 1.5, 1e-6) << "straight to the loop's nearest point (13, 10)";
  EXPECT_NEAR(polyline_length(r.paths[0]), 11.5 + 1.5 + 16.0, 1e-6) << "the whole loop is printed";
  // Farther than a straight connector reaches, the loop stays a path of its own.
  const std::vector<Polyline> far{{{0, 10}, {9, 10}}, loop};
  EXPECT_EQ(connect_streamlines(far, dom, pipeline_connect_options(JoinMethod::Global)).paths.size(), 2u);
}

// The chain assembly that the joining and the healing of tracks share: lines in the order
// their ends are joined, each entered by the end its predecessor joined.
TEST(CurvyConnectPrimitives, ChainsOfJoinedEnds) {
  // Line 0's back joins line 1's front; line 1's back joins line 2's back; line 3 alone.
  std::vector<long> next(8, -1);
  next[1] = 2, next[2] = 1;
  next[3] = 5, next[5] = 3;
  const auto chains = detail::chains_of(4, next);
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0], (std::vector<size_t>{0, 2, 5})) << "line 0 forward, line 1 forward, line 2 reversed";
  EXPECT_EQ(chains[1], (std::vector<size_t>{6}));
  // Started from the middle line, the walk first goes back to the chain's end.
  std::vector<long> mid(6, -1);
  mid[0] = 3, mid[3] = 0;  // line 1's back (3) joins line 0's front (0)
  mid[1] = 4, mid[4] = 1;  // line 0's back (1) joins line 2's front (4)
  const auto c2 = detail::chains_of(3, mid);
  ASSERT_EQ(c2.size(), 1u);
  EXPECT_EQ(c2[0], (std::vector<size_t>{2, 0, 4})) << "line 1, line 0, line 2, each forward";
}

// Lone stubs (lone_stubs.hpp): top down, a support path shorter than a stub goes when it
// carries neither the object (E^i) nor a path of the layer above, unless it is all its
// island has.
TEST(CurvyLoneStubs, DropOnlyWhatCarriesNothing) {
  auto path = [](std::vector<Vec2d> pts) {
    ExtrusionPath e;
    e.role = ExtrusionRole::SupportMaterial;
    for (const auto& p : pts) e.points.push_back(geo::to_point(p));
    return e;
  };
  SupportResult sr;
  sr.layers.resize(2);
  sr.layers[1].E = rect(0, 0, 10, 10);  // the object rests on layer 1 over [0, 10]²
  using Groups = std::vector<std::shared_ptr<const std::vector<PathGroup>>>;
  Groups groups(2);
  // Layer 1: a long line, a stub under the object, a stub far from it; and an island of
  // one stub far from the object.
  PathGroup top;
  top.paths = {path({{0, 20}, {30, 20}}), path({{5, 5}, {7, 5}}), path({{20, 30}, {22, 30}})};
  PathGroup lone_island;
  lone_island.paths = {path({{50, 50}, {52, 50}})};
  groups[1] = std::make_shared<const std::vector<PathGroup>>(std::vector<PathGroup>{top, lone_island});
  // Layer 0: a long line; a stub under layer 1's kept stub, one under its dropped stub.
  PathGroup below;
  below.paths = {path({{0, 20}, {30, 20}}), path({{5, 5}, {7, 5}}), path({{20, 30}, {22, 30}})};
  groups[0] = std::make_shared<const std::vector<PathGroup>>(std::vector<PathGroup>{below});
  const std::vector<size_t> dropped = curvy_phase::drop_lone_stubs(sr, {3.0, 0.4}, groups);
  ASSERT_EQ(dropped.size(), 2u);
  EXPECT_EQ(dropped[1], 1u) << "only the stub that carries nothing";
  EXPECT_EQ(dropped[0], 1u) << "the stub under the dropped one goes too; the one under the kept one stays";
  ASSERT_EQ(groups[1]->size(), 2u) << "the lone island keeps its only path";
  EXPECT_EQ((*groups[1])[0].paths.size(), 2u);
  EXPECT_EQ((*groups[1])[1].paths.size(), 1u);
  ASSERT_EQ(groups[0]->size(), 1u);
  ASSERT_EQ((*groups[0])[0].paths.size(), 2u);
  EXPECT_NEAR(geo::to_vec((*groups[0])[0].paths[1].points.front()).x, 5.0, 1e-6) << "the stub at x = 5 stays";
  // A straight stub of two points across a thin strip of E^i, both ends outside it, carries
  // the strip: it stays.
  SupportResult strip;
  strip.layers.resize(1);
  strip.layers[0].E = rect(20, 0, 20.3, 10);
  PathGroup across;
  across.paths = {path({{0, 5}, {15, 5}}), path({{19, 5}, {21.5, 5}})};
  Groups one{std::make_shared<const std::vector<PathGroup>>(std::vector<PathGroup>{across})};
  EXPECT_EQ(curvy_phase::drop_lone_stubs(strip, {3.0, 0.4}, one)[0], 0u) << "a stub across a thin part of E^i";
}
