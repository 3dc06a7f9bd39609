// Support figures on constructed G-code whose answers are worked out by hand, then on
// PrusaSlicer's and CuraEngine's output.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "curvy/analysis/support_analysis.hpp"
#include "gcode_builder.hpp"

namespace curvy {
namespace {
using test::GcodeBuilder;

constexpr double kTol = 1e-6;

SupportAnalysis analyze(const GcodeBuilder& b, const SupportAnalysisOptions& opt = {}) {
  return analyze_supports(parse_gcode_text(b.str()), opt, "test");
}

/// Vertical support lines x = x0, x0 + pitch, ... (n of them), y in [y0, y1], width w.
void support_lines(GcodeBuilder& b, double x0, double pitch, int n, double y0, double y1, double w) {
  b.type("Support material").width(w);
  for (int i = 0; i < n; ++i) b.path(x0 + i * pitch, y0, x0 + i * pitch, y1);
}

TEST(SupportAnalysis, PerpendicularLinesAtPitchTwo) {
  // Ten support lines (w 0.4) at x = 1, 3, ..., 19 under an object line (w 0.45) from x = 1
  // to 19: contact within (0.4 + 0.45)/2 = 0.425 of each line, so 9 spans of 2 − 0.85.
  GcodeBuilder b;
  b.layer(0.2);
  support_lines(b, 1, 2, 10, -5, 5, 0.4);
  b.layer(0.4).type("Internal infill").width(0.45).path(1, 0, 19, 0);
  const SupportAnalysis a = analyze(b);
  const SupportLayerFigures& t = a.total;
  EXPECT_NEAR(t.support_length_mm, 100, kTol);
  EXPECT_EQ(t.support_paths, 10u);
  EXPECT_NEAR(t.support_filament_mm, 1.0, kTol);
  ASSERT_EQ(t.spans.spans.count, 9u);
  EXPECT_NEAR(t.spans.spans.min, 1.15, kTol);
  EXPECT_NEAR(t.spans.spans.max, 1.15, kTol);
  EXPECT_NEAR(t.spans.spans.p95, 1.15, kTol);
  EXPECT_EQ(t.spans.over_d_max, 0u);
  // Contact: 8 full pieces of 0.85 and the two end pieces of 0.425.
  EXPECT_NEAR(t.spans.contact_length_mm, 8 * 0.85 + 2 * 0.425, kTol);
  ASSERT_EQ(t.angles.count, 10u);
  EXPECT_NEAR(t.angles.mean_deg, 90, kTol);
  EXPECT_EQ(t.angles.histogram.back(), 10u);
  // Each line's neighbour is 2 mm across; 20 samples per 10 mm line at 0.5 mm.
  EXPECT_EQ(t.spacing.count, 200u);
  EXPECT_NEAR(t.spacing.mean, 2, kTol);
  EXPECT_NEAR(t.spacing.p5, 2, kTol);
  EXPECT_NEAR(t.spacing.p95, 2, kTol);
  EXPECT_NEAR(t.inside_object_mm, 0, kTol);
  // Rows: the support layer, and the object layer measured over it.
  ASSERT_EQ(a.per_layer.size(), 2u);
  EXPECT_EQ(a.per_layer[0].layer, 0);
  EXPECT_NEAR(a.per_layer[0].support_length_mm, 100, kTol);
  EXPECT_EQ(a.per_layer[1].layer, 1);
  EXPECT_EQ(a.per_layer[1].carried_by, std::vector<int>{0});
  EXPECT_EQ(a.per_layer[1].spans.spans.count, 9u);
  EXPECT_EQ(a.support_layers, 1u);
}

TEST(SupportAnalysis, ZigzagSpacingIgnoresItsOwnConnectors) {
  // One zigzag path: lines at x = 0, 2, 4 joined at the ends; across each line the next
  // line is 2 mm away, and the connectors (parallel to the rays) are no neighbours.
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).travel(0, 0);
  b.line(0, 10).line(2, 10).line(2, 0).line(4, 0).line(4, 10);
  b.layer(0.4).type("Perimeter").width(0.4).path(-1, 5, 5, 5);
  const SupportAnalysis a = analyze(b);
  EXPECT_EQ(a.total.support_paths, 1u);
  // The lines' 3 × 20 samples all see 2 mm; rays from the connectors run along the gaps
  // between lines and meet nothing within 10 mm, so they are not counted.
  EXPECT_EQ(a.total.spacing.count, 60u);
  EXPECT_NEAR(a.total.spacing.mean, 2, kTol);
  EXPECT_NEAR(a.total.spacing.p5, 2, kTol);
  EXPECT_NEAR(a.total.spacing.p50, 2, kTol);
  EXPECT_EQ(a.total.angles.count, 3u);
  EXPECT_NEAR(a.total.angles.mean_deg, 90, kTol);
}

TEST(SupportAnalysis, ParallelSupportCrossesAtZeroDegrees) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(0, 0, 20, 0);
  b.layer(0.4).type("External perimeter").width(0.4).path(0, 0, 20, 0);
  const SupportAnalysis a = analyze(b);
  ASSERT_EQ(a.total.angles.count, 1u);
  EXPECT_NEAR(a.total.angles.mean_deg, 0, kTol);
  EXPECT_EQ(a.total.angles.histogram.front(), 1u);
  EXPECT_EQ(a.total.spans.spans.count, 0u);  // supported all along
  EXPECT_NEAR(a.total.spans.contact_length_mm, 20, kTol);
}

// Crossings are split by the object path's part: a perimeter along a support line
// (0 degrees) and an infill line across one (90 degrees).
TEST(SupportAnalysis, CrossingAnglesByPart) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(0, 0, 20, 0).path(30, -5, 30, 5);
  b.layer(0.4).type("External perimeter").width(0.4).path(0, 0, 20, 0);
  b.type("Internal infill").width(0.45).path(25, 0, 35, 0);
  const SupportAnalysis a = analyze(b);
  ASSERT_EQ(a.total.angles.count, 2u);
  EXPECT_NEAR(a.total.angles.at_least_30_fraction, 0.5, kTol);
  ASSERT_EQ(a.total.angles_perimeter.count, 1u);
  EXPECT_NEAR(a.total.angles_perimeter.mean_deg, 0, kTol);
  EXPECT_NEAR(a.total.angles_perimeter.at_least_30_fraction, 0, kTol);
  ASSERT_EQ(a.total.angles_infill.count, 1u);
  EXPECT_NEAR(a.total.angles_infill.mean_deg, 90, kTol);
  EXPECT_NEAR(a.total.angles_infill.at_least_30_fraction, 1, kTol);
}

// contact_overlap_mm: beads that overlap by 0.05 mm in XY (centrelines (w1 + w2)/2 − 0.05
// apart) are in contact by default; asking for 0.1 mm of overlap, they carry nothing.
TEST(SupportAnalysis, ContactOverlapLeavesOutBeadsSideBySide) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(0, 0.35, 20, 0.35);
  b.layer(0.4).type("External perimeter").width(0.4).path(0, 0, 20, 0);
  EXPECT_NEAR(analyze(b).total.spans.contact_length_mm, 20, kTol);
  SupportAnalysisOptions strict;
  strict.contact_overlap_mm = 0.1;
  const SupportAnalysis a = analyze(b, strict);
  EXPECT_NEAR(a.total.spans.contact_length_mm, 0, kTol);
  EXPECT_EQ(a.total.angles.count, 0u);
}

TEST(SupportAnalysis, NoContactIsOneSpanOfTheWholePath) {
  // Support 5 mm to the side: the object line touches nothing, one 20 mm span.
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(0, 5, 20, 5);
  b.layer(0.4).type("External perimeter").width(0.4).path(0, 0, 20, 0);
  const SupportAnalysis a = analyze(b);
  ASSERT_EQ(a.total.spans.spans.count, 1u);
  EXPECT_NEAR(a.total.spans.spans.max, 20, kTol);
  EXPECT_EQ(a.total.spans.over_d_max, 1u);
  EXPECT_NEAR(a.total.spans.over_d_max_fraction, 1, kTol);
  EXPECT_EQ(a.total.angles.count, 0u);
}

TEST(SupportAnalysis, DiagonalCrossingAt45Degrees) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(5, -5, 15, 5);
  b.layer(0.4).type("Solid infill").width(0.4).path(0, 0, 20, 0);
  const SupportAnalysis a = analyze(b);
  ASSERT_EQ(a.total.angles.count, 1u);
  EXPECT_NEAR(a.total.angles.mean_deg, 45, 1e-9);
  EXPECT_EQ(a.total.angles.histogram[4], 1u);  // [40°, 50°)
  // Contact where |y| ≤ 0.4·√2 along the 45° line's distance: half-length 0.4/sin45.
  EXPECT_NEAR(a.total.spans.contact_length_mm, 2 * 0.4 * std::sqrt(2.0), 1e-9);
}

TEST(SupportAnalysis, SpanPercentilesAndFractionOverDmax) {
  // Supports (w 0.4) at x = 0, 1, 3, 6, 10 under an object line (w 0.4) from 0 to 10:
  // contact radius 0.4, so spans 1−0.8, 2−0.8, 3−0.8, 4−0.8 = 0.2, 1.2, 2.2, 3.2.
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  for (double x : {0.0, 1.0, 3.0, 6.0, 10.0}) b.path(x, -3, x, 3);
  b.layer(0.4).type("Internal infill").width(0.4).path(0, 0, 10, 0);
  const SupportAnalysis a = analyze(b);
  const SpanFigures& s = a.total.spans;
  ASSERT_EQ(s.spans.count, 4u);
  EXPECT_NEAR(s.spans.min, 0.2, kTol);
  EXPECT_NEAR(s.spans.max, 3.2, kTol);
  EXPECT_NEAR(s.spans.mean, 1.7, kTol);
  EXPECT_NEAR(s.spans.p50, 1.7, kTol);           // halfway between 1.2 and 2.2
  EXPECT_NEAR(s.spans.p95, 2.2 + 0.85 * 1.0, kTol);  // rank 0.95·3 = 2.85
  EXPECT_EQ(s.over_d_max, 2u);
  EXPECT_NEAR(s.over_d_max_fraction, 0.5, kTol);
  EXPECT_NEAR(s.over_d_max_length_mm, 5.4, kTol);
  // d_max is a parameter.
  SupportAnalysisOptions o;
  o.d_max_mm = 1.0;
  EXPECT_EQ(analyze(b, o).total.spans.over_d_max, 3u);
}

TEST(SupportAnalysis, SummarizeInterpolatesPercentiles) {
  const LengthSummary s = summarize({5, 1, 4, 2, 3});
  EXPECT_EQ(s.count, 5u);
  EXPECT_NEAR(s.mean, 3, kTol);
  EXPECT_NEAR(s.p5, 1.2, kTol);
  EXPECT_NEAR(s.p50, 3, kTol);
  EXPECT_NEAR(s.p95, 4.8, kTol);
  EXPECT_NEAR(s.total, 15, kTol);
  EXPECT_EQ(summarize({}).count, 0u);
}

TEST(SupportAnalysis, SpanFromTheObjectEdgeCountsBridgesOverTheObjectDoNot) {
  // Layer 0: a wall from x = 0 to 10 and support lines at x = 12..20; layer 1: one line
  // from 0 to 20 (all w 0.45, contact radius 0.45). It rests on the wall up to 10.45, then
  // bridges to the first support at 11.55 (1.1), then 4 spans of 2 − 0.9.
  GcodeBuilder b;
  b.layer(0.2).type("Perimeter").width(0.45).path(0, 0, 10, 0);
  support_lines(b, 12, 2, 5, -3, 3, 0.45);
  b.layer(0.4).type("Perimeter").width(0.45).path(0, 0, 20, 0);
  const SupportAnalysis a = analyze(b);
  ASSERT_EQ(a.total.spans.spans.count, 5u);
  EXPECT_NEAR(a.total.spans.spans.min, 1.1, kTol);
  EXPECT_NEAR(a.total.spans.spans.max, 1.1, kTol);
  EXPECT_EQ(a.total.angles.count, 5u);

  // A bridge between two pieces of the object below is the object's own: no span.
  GcodeBuilder c;
  c.layer(0.2).type("Perimeter").width(0.45).path(0, 0, 5, 0).path(10, 0, 15, 0);
  c.type("Support material").width(0.45).path(0, 50, 15, 50);
  c.layer(0.4).type("Bridge infill").width(0.45).path(0, 0, 15, 0);
  EXPECT_EQ(analyze(c).total.spans.spans.count, 0u);
}

TEST(SupportAnalysis, LoopsWrapAround) {
  // A 10 × 10 loop over vertical supports at x = 1, 3, ..., 9 (w 0.4; loop w 0.45,
  // contact 0.425): bottom and top edges cross 5 lines each (4 spans of 1.15 between);
  // the side edges run parallel 1 mm from the outer lines without touching, so each side
  // is one span 0.575 + 10 + 0.575, the left one wrapping past the loop's start.
  GcodeBuilder b;
  b.layer(0.2);
  support_lines(b, 1, 2, 5, -2, 12, 0.4);
  b.layer(0.4).type("External perimeter").width(0.45).travel(0, 0);
  b.line(10, 0).line(10, 10).line(0, 10).line(0, 0);
  const SupportAnalysis a = analyze(b);
  const SpanFigures& s = a.total.spans;
  ASSERT_EQ(s.spans.count, 10u);
  EXPECT_NEAR(s.spans.max, 11.15, kTol);
  EXPECT_NEAR(s.spans.min, 1.15, kTol);
  EXPECT_EQ(s.over_d_max, 2u);
  EXPECT_NEAR(s.spans.total, 8 * 1.15 + 2 * 11.15, kTol);
  EXPECT_EQ(a.total.angles.count, 10u);
  EXPECT_NEAR(a.total.angles.mean_deg, 90, kTol);
}

TEST(SupportAnalysis, ByLengthALongEdgeAlongTheSupportWithNoCrossingCountsInFull) {
  // Support lines along X at y = 0, 2, 4 (w 0.4). Above: a perimeter edge along X at y = 1,
  // 20 mm long, 1 mm from the lines on both sides (contact needs 0.4): no crossing, nothing
  // below, so all 20 mm are unsupported. An infill line across at x = 10 crosses all three:
  // contacts 0.4 + 0.8 + 0.4, spans 1.2 and 1.2 (< d_max): over support 4.0, none unsupported.
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  for (double y : {0.0, 2.0, 4.0}) b.path(0, y, 20, y);
  b.layer(0.4).type("External perimeter").width(0.4).path(0, 1, 20, 1);
  b.type("Internal infill").width(0.4).path(10, 0, 10, 4);
  const SpanFigures& s = analyze(b).total.spans;
  // By count one span in three is too long...
  EXPECT_EQ(s.spans.count, 3u);
  EXPECT_EQ(s.over_d_max, 1u);
  // ...by length the whole perimeter edge is.
  EXPECT_NEAR(s.perimeter.over_support_mm, 20, kTol);
  EXPECT_NEAR(s.perimeter.unsupported_mm, 20, kTol);
  EXPECT_NEAR(s.perimeter.fraction, 1, kTol);
  EXPECT_NEAR(s.infill.over_support_mm, 4.0, kTol);
  EXPECT_NEAR(s.infill.unsupported_mm, 0, kTol);
  EXPECT_NEAR(s.infill.fraction, 0, kTol);
}

TEST(SupportAnalysis, ByLengthFarFromBothEndsOfASpan) {
  // The spans of SpanPercentilesAndFractionOverDmax (0.2, 1.2, 2.2, 3.2 between crossings;
  // contacts 0.4 + 3·0.8 + 0.4): the whole 10 mm line is over support, and the points more
  // than d_max/2 from both ends of a span are L − d_max of each: 0.2 + 1.2 = 1.4.
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  for (double x : {0.0, 1.0, 3.0, 6.0, 10.0}) b.path(x, -3, x, 3);
  b.layer(0.4).type("Solid infill").width(0.4).path(0, 0, 10, 0);
  const SpanFigures& s = analyze(b).total.spans;
  EXPECT_NEAR(s.infill.over_support_mm, 10, kTol);
  EXPECT_NEAR(s.infill.unsupported_mm, 1.4, kTol);
  EXPECT_NEAR(s.infill.fraction, 0.14, kTol);
  EXPECT_NEAR(s.perimeter.over_support_mm, 0, kTol);  // no perimeter here
  EXPECT_NEAR(s.perimeter.fraction, 0, kTol);
  SupportAnalysisOptions o;
  o.d_max_mm = 1.0;  // 0 + 0.2 + 1.2 + 2.2
  EXPECT_NEAR(analyze(b, o).total.spans.infill.unsupported_mm, 3.6, kTol);

  // A line running on past its last crossing: that end span (2.4 .. 6) rests on one end only.
  GcodeBuilder c;
  c.layer(0.2).type("Support material").width(0.4).path(0, -3, 0, 3).path(2, -3, 2, 3);
  c.layer(0.4).type("Internal infill").width(0.4).path(0, 0, 6, 0);
  const SpanFigures& t = analyze(c).total.spans;
  EXPECT_NEAR(t.infill.over_support_mm, 6, kTol);
  EXPECT_NEAR(t.infill.unsupported_mm, 3.6 - 1.0, kTol);
}

TEST(SupportAnalysis, ByLengthLeavesOutWhatRestsOnTheObject) {
  // SpanFromTheObjectEdge...: the perimeter rests on the wall below up to 10.45; the rest
  // (9.55 mm) is over support, in spans of 1.1 between contacts: nothing unsupported.
  GcodeBuilder b;
  b.layer(0.2).type("Perimeter").width(0.45).path(0, 0, 10, 0);
  support_lines(b, 12, 2, 5, -3, 3, 0.45);
  b.layer(0.4).type("Perimeter").width(0.45).path(0, 0, 20, 0);
  const SpanFigures& s = analyze(b).total.spans;
  EXPECT_NEAR(s.perimeter.over_support_mm, 20 - 10.45, kTol);
  EXPECT_NEAR(s.perimeter.unsupported_mm, 0, kTol);
  // The loop of LoopsWrapAround: its two sides run along the lines, spans of 11.15 between
  // the crossings of the top and bottom edges, so 2·(11.15 − 2) of its 40 mm are unsupported.
  GcodeBuilder c;
  c.layer(0.2);
  support_lines(c, 1, 2, 5, -2, 12, 0.4);
  c.layer(0.4).type("External perimeter").width(0.45).travel(0, 0);
  c.line(10, 0).line(10, 10).line(0, 10).line(0, 0);
  const SupportAnalysis a = analyze(c);
  EXPECT_NEAR(a.total.spans.perimeter.over_support_mm, 40, kTol);
  EXPECT_NEAR(a.total.spans.perimeter.unsupported_mm, 2 * 9.15, kTol);
  EXPECT_NEAR(a.total.spans.over_d_max_fraction, 0.2, kTol);  // by count: 2 of 10 spans
  // The per-layer row holds the same (one carried layer).
  ASSERT_EQ(a.per_layer.size(), 2u);
  EXPECT_NEAR(a.per_layer[1].spans.perimeter.fraction, 18.3 / 40, kTol);
  const auto j = nlohmann::json::parse(support_analysis_json(a));
  EXPECT_NEAR(j["total"]["spans"]["perimeter_unsupported_fraction_by_length"].get<double>(), 0.4575, 1e-4);
  EXPECT_NEAR(j["total"]["spans"]["perimeter_unsupported_length_mm"].get<double>(), 18.3, 1e-4);
  EXPECT_NEAR(j["total"]["spans"]["perimeter_over_support_length_mm"].get<double>(), 40, 1e-4);
  EXPECT_NEAR(j["per_layer"][1]["spans"]["infill_unsupported_fraction_by_length"].get<double>(), 0, 1e-4);
  const std::string table = support_analysis_table(a);
  EXPECT_NE(table.find("by length      perimeter 45."), std::string::npos) << table;
  EXPECT_NE(table.find("(18.3 of 40.0 mm)"), std::string::npos) << table;
}

TEST(SupportAnalysis, ObjectPartsByFeatureType) {
  for (const char* t : {"External perimeter", "Perimeter", "Overhang perimeter"})
    EXPECT_EQ(classify_object_part(t), ObjectPart::Perimeter) << t;
  for (const char* t : {"Internal infill", "Solid infill", "Top solid infill", "Bridge infill"})
    EXPECT_EQ(classify_object_part(t), ObjectPart::Infill) << t;
  for (const char* t : {"Gap fill", "Support material", "Skirt/Brim", ""})
    EXPECT_EQ(classify_object_part(t), ObjectPart::Other) << t;
  // CuraEngine's names arrive normalised by the reader.
  EXPECT_EQ(classify_object_part(normalise_feature_type("WALL-INNER")), ObjectPart::Perimeter);
  EXPECT_EQ(classify_object_part(normalise_feature_type("SKIN")), ObjectPart::Infill);
}

TEST(SupportAnalysis, CarriedAcrossTheTopGapNotBeyond) {
  // Support at z 0.2, a one-layer gap (z 0.4 holds only a wall standing on the same wall
  // at 0.2), object at 0.6: carried (0.4 mm above, within the 0.45 mm window); at 0.8 not.
  for (const double z_obj : {0.6, 0.8}) {
    GcodeBuilder b;
    b.layer(0.2).type("Perimeter").width(0.4).path(50, 50, 60, 50);
    support_lines(b, 1, 2, 3, -3, 3, 0.4);
    b.layer(0.4).type("Perimeter").width(0.4).path(50, 50, 60, 50);
    b.layer(z_obj).type("Perimeter").width(0.4).path(1, 0, 5, 0);
    const SupportAnalysis a = analyze(b);
    if (z_obj < 0.7) {
      EXPECT_EQ(a.total.spans.spans.count, 2u);
      // Rows: the support layer and the part (the wall at 0.4 rests on the wall: no row).
      ASSERT_EQ(a.per_layer.size(), 2u);
      EXPECT_EQ(a.per_layer[1].layer, 2);
      EXPECT_EQ(a.per_layer[1].carried_by, std::vector<int>{0});
    } else {
      EXPECT_EQ(a.total.spans.spans.count, 0u);
      EXPECT_EQ(a.total.angles.count, 0u);
    }
  }
}

TEST(SupportAnalysis, EverySupportLayerInTheWindowCarries) {
  // Support for something higher continues beside the part at z 0.4 (far away), while the
  // part at 0.6 rests, over the top gap, on the support at 0.2: both layers are searched.
  GcodeBuilder b;
  b.layer(0.2);
  support_lines(b, 1, 2, 3, -3, 3, 0.4);
  b.layer(0.4);
  support_lines(b, 30, 2, 3, -3, 3, 0.4);
  b.layer(0.6).type("Perimeter").width(0.4).path(1, 0, 5, 0);
  const SupportAnalysis a = analyze(b);
  EXPECT_EQ(a.total.angles.count, 3u);
  EXPECT_EQ(a.total.spans.spans.count, 2u);
  ASSERT_EQ(a.per_layer.size(), 3u);
  EXPECT_EQ(a.per_layer[2].carried_by, (std::vector<int>{1, 0}));
}

// The carry window keeps ceil(carry_window_mm / 0.007 mm) + 1 layers (66 at 0.45 mm). Layers of
// 0.01 mm, the thinnest any printer is sold for and then some: all 45 support layers under
// the object layer carry it. At 0.004 mm more layers lie in the window than it keeps: the
// lowest are not measured, and the report counts the object layer.
TEST(SupportAnalysis, TheCarryWindowKeepsEveryLayerOfRealThicknessAndCountsTheRest) {
  for (const double h : {0.01, 0.004}) {
    GcodeBuilder b;
    const int n = int(std::lround(0.44 / h));  // support layers within the window
    for (int l = 0; l < n; ++l) {
      b.layer(0.2 + h * l, h);
      support_lines(b, 1 + 2 * l, 2, 1, -3, 3, 0.4);  // one line a layer, each at its own x
    }
    b.layer(0.2 + h * n, h).type("Perimeter").width(0.4).path(0, 0, 2.0 * n + 2, 0);
    const SupportAnalysis a = analyze(b);
    const SupportAnalysis s = analyze_gcode_text(b.str());
    ASSERT_FALSE(a.per_layer.empty());
    const size_t kept = std::min<size_t>(size_t(n), 66);  // ceil(0.45 / 0.007) + 1
    EXPECT_EQ(a.per_layer.back().carried_by.size(), kept) << h;
    EXPECT_EQ(a.total.angles.count, kept) << h;  // one crossing per measured support line
    EXPECT_EQ(a.layers_beyond_window, size_t(n) > kept ? 1u : 0u) << h;
    EXPECT_EQ(s.layers_beyond_window, a.layers_beyond_window) << h;
    EXPECT_EQ(s.total.angles.count, a.total.angles.count) << h;
  }
}

TEST(SupportAnalysis, SupportInsideTheObject) {
  // Object line y = 0 (w 0.45), support (w 0.4) 0.2 mm beside it over x ∈ [5, 15]:
  // closer than (0.4 + 0.45)/2 − 0.1 = 0.325, so all 10 mm are inside.
  GcodeBuilder b;
  b.layer(0.2).type("Perimeter").width(0.45).path(0, 0, 20, 0);
  b.type("Support material").width(0.4).path(5, 0.2, 15, 0.2);
  EXPECT_NEAR(analyze(b).total.inside_object_mm, 10, kTol);
  // 1 mm beside it: touching nothing.
  GcodeBuilder c;
  c.layer(0.2).type("Perimeter").width(0.45).path(0, 0, 20, 0);
  c.type("Support material").width(0.4).path(5, 1.0, 15, 1.0);
  EXPECT_NEAR(analyze(c).total.inside_object_mm, 0, kTol);
  // Crossing it: 2 × 0.325 of the support line is inside.
  GcodeBuilder d;
  d.layer(0.2).type("Perimeter").width(0.45).path(0, 0, 20, 0);
  d.type("Support material interface").width(0.4).path(10, -3, 10, 3);
  const SupportAnalysis a = analyze(d);
  EXPECT_NEAR(a.total.inside_object_mm, 0.65, kTol);
  EXPECT_NEAR(a.total.interface_length_mm, 6, kTol);
}

TEST(SupportAnalysis, WidthFromExtrusionWhenNoWidthComment) {
  // CuraEngine writes no ;WIDTH:. 10 mm at h 0.2 with E = 10·0.4·0.2/(π·1.75²/4) is 0.4 wide.
  const double e = 10 * 0.4 * 0.2 / (kPi * 1.75 * 1.75 / 4);
  std::string g = ";FLAVOR:Marlin\nM83\n;LAYER:0\nG0 X0 Y0 Z0.2\n;TYPE:SUPPORT\nG1 X10 Y0 E" + std::to_string(e) + "\n";
  const auto layers = extract_layer_paths(parse_gcode_text(g));
  ASSERT_EQ(layers.size(), 1u);
  ASSERT_EQ(layers[0].segments.size(), 1u);
  EXPECT_NEAR(layers[0].segments[0].width_mm, 0.4, 1e-5);
  EXPECT_EQ(layers[0].paths[0].role, PathRole::Support);
}

TEST(SupportAnalysis, JsonHasTheFigures) {
  GcodeBuilder b;
  b.layer(0.2);
  support_lines(b, 1, 2, 10, -5, 5, 0.4);
  b.layer(0.4).type("Internal infill").width(0.45).path(1, 0, 19, 0);
  const auto j = nlohmann::json::parse(support_analysis_json(analyze(b)));
  EXPECT_EQ(j["schema"], "curvy.support_analysis/1");
  EXPECT_NEAR(j["total"]["support"]["length_mm"].get<double>(), 100, 1e-3);
  EXPECT_EQ(j["total"]["spans"]["count"].get<int>(), 9);
  EXPECT_NEAR(j["total"]["crossing_angles"]["mean_deg"].get<double>(), 90, 1e-3);
  EXPECT_NEAR(j["total"]["spacing"]["p50_mm"].get<double>(), 2, 1e-3);
  ASSERT_EQ(j["per_layer"].size(), 2u);
  EXPECT_EQ(j["per_layer"][1]["carried_by"][0].get<int>(), 0);
  EXPECT_NE(support_analysis_table(analyze(b)).find("spans"), std::string::npos);
}

/// The peers' output for u_overhang (sliced at a 2 mm pitch; tests/analysis/data/README.md),
/// with the spacing across seen in their previews: PrusaSlicer's lines lie 2 mm apart;
/// CuraEngine's zigzag adds a line 0.8 mm inside each outer line, so most of its 7 lines
/// there (4 of 7) have a neighbour at 0.8 mm.
struct PeerCase {
  const char* file;
  double typical_spacing_mm;
};
class PeerFixture : public ::testing::TestWithParam<PeerCase> {};

TEST_P(PeerFixture, FindsSupportAndMeasuresIt) {
  const auto path = std::filesystem::path(CURVY_ANALYSIS_TEST_DATA) / GetParam().file;
  const SupportAnalysis a = analyze_supports(parse_gcode_file(path), {}, path.filename().string());
  EXPECT_GT(a.support_layers, 10u);
  EXPECT_GT(a.total.support_length_mm, 1000);
  EXPECT_GT(a.total.support_filament_mm, 10);
  EXPECT_GT(a.total.interface_length_mm, 0);  // both print 2 interface layers
  // The bridge rests on the support: spans and crossings are found on the layer above it.
  EXPECT_GT(a.total.spans.spans.count, 0u);
  EXPECT_GT(a.total.angles.count, 0u);
  EXPECT_GT(a.total.spans.contact_length_mm, 50);
  // Peers keep an XY gap from the walls: no support lies in the object.
  EXPECT_LT(a.total.inside_object_mm, 0.01 * a.total.support_length_mm);
  // Spacing across on the plain (non-interface) support layers above the first, where
  // PrusaSlicer doubles its support outline 0.03 mm apart.
  size_t rows = 0;
  for (const SupportLayerFigures& f : a.per_layer) {
    if (f.layer == 0 || f.interface_length_mm > 0 || f.spacing.count < 50) continue;
    ++rows;
    EXPECT_NEAR(f.spacing.p50, GetParam().typical_spacing_mm, 0.1) << "layer " << f.layer;
  }
  EXPECT_GT(rows, 10u);
  // By length: shares in [0, 1], over support there is something, and the rows add up.
  double perimeter_over = 0, infill_over = 0;
  for (const SupportLayerFigures& f : a.per_layer) {
    for (const UnsupportedLength* u : {&f.spans.perimeter, &f.spans.infill}) {
      EXPECT_GE(u->fraction, 0) << "layer " << f.layer;
      EXPECT_LE(u->fraction, 1) << "layer " << f.layer;
      EXPECT_LE(u->unsupported_mm, u->over_support_mm + kTol) << "layer " << f.layer;
    }
    perimeter_over += f.spans.perimeter.over_support_mm;
    infill_over += f.spans.infill.over_support_mm;
  }
  for (const UnsupportedLength* u : {&a.total.spans.perimeter, &a.total.spans.infill}) {
    EXPECT_GE(u->fraction, 0);
    EXPECT_LE(u->fraction, 1);
    EXPECT_GT(u->over_support_mm, 0);
  }
  EXPECT_NEAR(a.total.spans.perimeter.over_support_mm, perimeter_over, 1e-6);
  EXPECT_NEAR(a.total.spans.infill.over_support_mm, infill_over, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Peers, PeerFixture,
                         ::testing::Values(PeerCase{"prusa_u.gcode", 2.0}, PeerCase{"cura_u.gcode", 0.8}),
                         [](const auto& i) { return std::string(i.param.file).substr(0, 5); });

// How the support is broken up: paths per support layer, stubs under short_path_mm,
// travel moves into support paths and the support's share of the estimated time.
TEST(SupportAnalysis, FragmentationFigures) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  b.path(0, 0, 10, 0);           // 10 mm, after a travel of 0 mm from the origin: no travel
  b.path(0, 2, 1, 2);            // 1 mm stub, travel from (10, 0): sqrt(100 + 4)
  b.path(0, 4, 2, 4);            // 2 mm stub, travel sqrt(1 + 4)
  b.layer(0.4).type("Support material").width(0.4);
  b.path(2, 4, 2, 24);           // 20 mm, no travel (it starts where the last one ended)
  b.type("External perimeter").width(0.45).path(0, 30, 10, 30);
  const SupportAnalysis a = analyze(b);
  const SupportLayerFigures& t = a.total;
  EXPECT_EQ(a.support_layers, 2u);
  EXPECT_EQ(t.support_paths, 4u);  // a path never continues into the next layer
  EXPECT_EQ(t.short_support_paths, 2u);
  EXPECT_NEAR(t.short_support_length_mm, 3.0, kTol);
  EXPECT_EQ(t.support_travels, 2u);
  EXPECT_NEAR(t.support_travel_mm, std::sqrt(104.0) + std::sqrt(5.0), 1e-4);
  const SupportFragmentation f = support_fragmentation(a);
  EXPECT_NEAR(f.paths_per_layer, 2.0, kTol);
  EXPECT_NEAR(f.mean_path_mm, 33.0 / 4, kTol);
  EXPECT_NEAR(f.short_length_fraction, 3.0 / 33, kTol);
  // Times: every move's time is somewhere; the support's paths and their travels are part of it.
  EXPECT_GT(t.support_time_s, 33.0 / 30);  // 30 mm/s (F1800) at best
  EXPECT_GT(t.support_travel_time_s, 0);
  EXPECT_GT(t.time_s, t.support_time_s + t.support_travel_time_s);
  EXPECT_GT(f.time_fraction, 0.5);
  EXPECT_LT(f.time_fraction, 1.0);
  const nlohmann::json j = nlohmann::json::parse(support_analysis_json(a));
  EXPECT_EQ(j["total"]["support"]["short_paths"], 2);
  EXPECT_EQ(j["total"]["support"]["travels"], 2);
  EXPECT_NEAR(j["support_paths_per_layer"].get<double>(), 2.0, 1e-4);
  EXPECT_NEAR(j["support_short_length_fraction"].get<double>(), 3.0 / 33, 1e-4);
}

// Corners and turning of the support paths: a square path turns 90 degrees three times
// (three corners, 270 degrees); a gentle arc of 10 degree turns has no corner.
TEST(SupportAnalysis, CornersAndTurning) {
  GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  b.travel(0, 0).line(10, 0).line(10, 10).line(0, 10).line(0, 0);
  b.travel(50, 0);  // an arc of radius 20: 9 segments, 8 turns of 10 degrees
  for (int k = 1; k <= 9; ++k) {
    const double t = deg_to_rad(10.0 * k);
    b.line(50 + 20 * std::sin(t), 20 * (1 - std::cos(t)));
  }
  const SupportAnalysis a = analyze(b);
  EXPECT_EQ(a.total.support_corners, 3u);
  EXPECT_NEAR(a.total.support_turning_deg, 270.0 + 80.0, 0.01);  // coordinates written to 0.1 µm
  const SupportFragmentation f = support_fragmentation(a);
  EXPECT_NEAR(f.corners_per_mm, 3.0 / a.total.support_length_mm, 1e-9);
  const nlohmann::json j = nlohmann::json::parse(support_analysis_json(a));
  EXPECT_EQ(j["total"]["support"]["corners"], 3);
  EXPECT_NEAR(j["support_turning_deg_per_mm"].get<double>(), 350.0 / a.total.support_length_mm, 1e-3);
}


// The widest gap under the object: the largest circle free of support centred
// on an object path over support. The files start with a first layer far away (the layer
// on the bed carries no gaps), support on the second, the object over it on the third.
GcodeBuilder gap_file() {
  GcodeBuilder b;
  b.layer(0.2).type("Skirt/Brim").width(0.45).path(-50, -50, -40, -50);
  b.layer(0.4);
  return b;
}

TEST(SupportAnalysis, WidestGapBetweenLinesThreeApart) {
  // Lines at x = 1, 4, 7, 10: the object line's point x = 2.5 is 1.5 from both. Straight
  // up and down its rays run between the lines and out (two open rays still enclose it).
  GcodeBuilder b = gap_file();
  support_lines(b, 1, 3, 4, -5, 5, 0.4);
  b.layer(0.6).type("Internal infill").width(0.45).path(1, 0, 10, 0);
  const SupportAnalysis a = analyze(b);
  EXPECT_NEAR(a.total.widest_gap_mm, 3.0, 0.05);
  ASSERT_EQ(a.per_layer.back().layer, 2);
  EXPECT_NEAR(a.per_layer.back().widest_gap_mm, 3.0, 0.05);
  // Where: on the object line, midway between two support lines, on its layer.
  EXPECT_EQ(a.total.widest_gap_layer, 2);
  EXPECT_NEAR(a.total.widest_gap_at.y, 0.0, 1e-9);
  const double mid = a.total.widest_gap_at.x - 1;  // from the first line
  EXPECT_NEAR(std::fmod(mid, 3.0), 1.5, 0.15);
  const nlohmann::json j = nlohmann::json::parse(support_analysis_json(a));
  EXPECT_NEAR(j["total"]["widest_gap_mm"].get<double>(), 3.0, 0.05);
  EXPECT_EQ(j["total"]["widest_gap_at"]["layer"], 2);
  EXPECT_NEAR(j["total"]["widest_gap_at"]["x"].get<double>(), a.total.widest_gap_at.x, 1e-3);
}

TEST(SupportAnalysis, WidestGapLeavesOutWhatLiesBeyondTheSupport) {
  // The object runs on 4 mm past the last line: out there, rays leave into the open, and
  // an overhang the slicer left bare is the spans' business, not a gap in the support.
  GcodeBuilder b = gap_file();
  support_lines(b, 1, 2, 5, -5, 5, 0.4);  // x = 1 .. 9, 2 apart
  b.layer(0.6).type("Internal infill").width(0.45).path(1, 0, 13, 0);
  // Points every 0.2 mm: the one in the middle between two lines may be missed by 0.1.
  EXPECT_NEAR(analyze(b).total.widest_gap_mm, 2.0, 0.2 + 1e-9);
}

TEST(SupportAnalysis, WidestGapTheObjectBelowCarriesWhereNearer) {
  // Support at x = 1 and 4, and the object's own line at x = 2.5 in the layer below: it
  // carries the points near it. Between x = 1 and its bead's edge at 2.275 the widest
  // circle has 2·(2.275 − 1)/2 = 1.275 (and the same on the other side).
  GcodeBuilder b = gap_file();
  support_lines(b, 1, 3, 2, -5, 5, 0.4);
  b.type("External perimeter").width(0.45).path(2.5, -5, 2.5, 5);
  b.layer(0.6).type("Internal infill").width(0.45).path(1, 0, 4, 0);
  EXPECT_NEAR(analyze(b).total.widest_gap_mm, 1.275, 0.15);
}

TEST(SupportAnalysis, WidestGapNotOnTheBedsLayer) {
  // Carried by the first layer alone, an object layer's overhang could have no support.
  GcodeBuilder b;
  support_lines(b.layer(0.2), 1, 3, 4, -5, 5, 0.4);
  b.layer(0.4).type("Internal infill").width(0.45).path(1, 0, 10, 0);
  const SupportAnalysis a = analyze(b);
  EXPECT_GT(a.total.spans.spans.count, 0u);
  EXPECT_EQ(a.total.widest_gap_mm, 0.0);
}

}  // namespace
}  // namespace curvy
