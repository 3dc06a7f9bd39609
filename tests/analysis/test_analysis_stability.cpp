// The support figures are a property of the toolpaths, not of their round-off: the
// same file with every coordinate moved by 1e-14 mm, or rewritten in relative
// coordinates (G91, whose running sums round differently), gives the same figures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "curvy/analysis/support_analysis.hpp"
#include "gcode_builder.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

std::string fmt17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17f", v);  // fixed: the reader takes no exponents
  return buf;
}

/// Runs f(letter, value, out) over the words of each G0/G1 line; other lines are copied.
template <class F>
std::string rewrite_moves(const std::string& text, F&& f, const std::string& after_g90 = "") {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    const std::string code = line.substr(0, line.find(';'));
    if (code.rfind("G90", 0) == 0 && !after_g90.empty()) {
      out += after_g90 + "\n";
      continue;
    }
    if (code.rfind("G28", 0) == 0) f('H', 0.0, out);  // homing: the converter resets its position
    if (code.rfind("G1 ", 0) != 0 && code.rfind("G0 ", 0) != 0) {
      out += line + "\n";
      continue;
    }
    if (!after_g90.empty() && out.find(after_g90) == std::string::npos) out += after_g90 + "\n";  // no G90 seen
    std::istringstream words(code);
    std::string w;
    words >> w;
    out += w;
    while (words >> w) {
      double v = 0;
      std::from_chars(w.data() + 1, w.data() + w.size(), v);
      out += ' ';
      f(w[0], v, out);
    }
    out += '\n';
  }
  return out;
}

/// Every X and Y moved by +eps or -eps, the sign pseudo-random per word (a
/// different sequence for each `seed`), written with 17 decimals.
std::string perturbed(const std::string& text, double eps, uint32_t seed) {
  uint32_t k = seed * 7919u;
  return rewrite_moves(text, [&](char c, double v, std::string& out) {
    if (c == 'H') return;
    const bool up = ((++k * 2654435761u) >> 15) & 1u;
    if (c == 'X' || c == 'Y') out += std::string(1, c) + fmt17(v + (up ? eps : -eps));
    else if (c == 'E' || c == 'Z' || c == 'F') out += std::string(1, c) + fmt17(v);
  });
}

/// The same moves in relative XYZ (G91; M82 keeps E absolute, as the file had it).
std::string relative(const std::string& text) {
  double pos[3] = {0, 0, 0};
  return rewrite_moves(
      text,
      [&](char c, double v, std::string& out) {
        if (c == 'H') {
          pos[0] = pos[1] = pos[2] = 0;
          return;
        }
        const int axis = c == 'X' ? 0 : c == 'Y' ? 1 : c == 'Z' ? 2 : -1;
        if (axis < 0) {
          out += std::string(1, c) + fmt17(v);
          return;
        }
        out += std::string(1, c) + fmt17(v - pos[axis]);
        pos[axis] = v;
      },
      "G91\nM82");
}

void expect_same(const SupportLayerFigures& a, const SupportLayerFigures& b, const std::string& where) {
  // Lengths may differ by round-off (1e-9 relative); counts must not differ at all.
  auto near = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x)); };
  EXPECT_TRUE(near(a.support_length_mm, b.support_length_mm)) << where;
  EXPECT_TRUE(near(a.object_length_mm, b.object_length_mm)) << where;
  EXPECT_TRUE(near(a.inside_object_mm, b.inside_object_mm)) << where;
  EXPECT_EQ(a.spans.spans.count, b.spans.spans.count) << where;
  EXPECT_TRUE(near(a.spans.spans.total, b.spans.spans.total)) << where << ": " << a.spans.spans.total << " vs "
                                                             << b.spans.spans.total;
  EXPECT_TRUE(near(a.spans.contact_length_mm, b.spans.contact_length_mm))
      << where << ": contact " << a.spans.contact_length_mm << " vs " << b.spans.contact_length_mm;
  EXPECT_EQ(a.spans.over_d_max, b.spans.over_d_max) << where;
  EXPECT_TRUE(near(a.spans.perimeter.unsupported_mm, b.spans.perimeter.unsupported_mm)) << where;
  EXPECT_TRUE(near(a.spans.infill.unsupported_mm, b.spans.infill.unsupported_mm)) << where;
  EXPECT_EQ(a.angles.count, b.angles.count) << where;
  EXPECT_TRUE(std::abs(a.angles.mean_deg - b.angles.mean_deg) < 1e-6) << where;
  EXPECT_EQ(a.spacing.count, b.spacing.count) << where;
  EXPECT_TRUE(near(a.spacing.total, b.spacing.total)) << where;
}

void expect_same(const SupportAnalysis& a, const SupportAnalysis& b) {
  ASSERT_EQ(a.layers, b.layers);
  ASSERT_EQ(a.support_layers, b.support_layers);
  ASSERT_EQ(a.per_layer.size(), b.per_layer.size());
  expect_same(a.total, b.total, "total");
  for (size_t i = 0; i < a.per_layer.size(); ++i)
    expect_same(a.per_layer[i], b.per_layer[i], "layer " + std::to_string(a.per_layer[i].layer));
}

/// Paths that touch exactly: an object line at exactly the contact distance
/// (w_s + w_o) / 2 beside a support line, object lines ending exactly on a
/// support line's contact boundary, and two contacts ending at one point.
std::string touching_paths() {
  test::GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  for (int i = 0; i < 5; ++i) b.path(1 + 2 * i, 0, 1 + 2 * i, 10);
  b.layer(0.4).type("Internal infill").width(0.45);
  b.path(1.425, 0, 1.425, 10);                        // tangent to the line at x = 1
  for (int k = 0; k < 5; ++k) b.path(0, 1 + 2 * k, 2.575 + 2 * k, 1 + 2 * k);  // ends on the boundary of x = 3, 5, ...
  b.type("External perimeter").path(4, 0.5, 9.425, 0.5);  // ends on the boundary of x = 9
  return b.str();
}

class Stability : public ::testing::TestWithParam<const char*> {};

TEST_P(Stability, FiguresDoNotMoveUnderRoundOff) {
  const std::string text = std::string(GetParam()) == "touching"
                               ? touching_paths()
                               : test::read_file(std::filesystem::path(CURVY_ANALYSIS_TEST_DATA) / GetParam());
  ASSERT_FALSE(text.empty());
  const SupportAnalysis base = analyze_supports(parse_gcode_text(text));
  ASSERT_GT(base.total.angles.count, 0u);
  for (uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("coordinates moved by 1e-14 mm, seed " + std::to_string(seed));
    expect_same(base, analyze_supports(parse_gcode_text(perturbed(text, 1e-14, seed))));
  }
  {
    SCOPED_TRACE("relative (G91) copy");
    const std::string rel = relative(text);
    ASSERT_NE(rel.find("G91"), std::string::npos);
    expect_same(base, analyze_supports(parse_gcode_text(rel)));
  }
}

INSTANTIATE_TEST_SUITE_P(Peers, Stability, ::testing::Values("touching", "prusa_u.gcode", "cura_u.gcode"),
                         [](const auto& i) { return std::string(i.param).substr(0, 5); });

/// Support lines x = 1, 3, ..., 19 and, on the layer above, object arcs about (10, -5)
/// of radii 8, 10, ..., 16 (each a semicircle from the right to the left), written as
/// G3 arcs or, for the twin, as G1 chords within 1 um of them.
std::string arcs_over_support(bool as_arcs) {
  test::GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4);
  for (int i = 0; i < 10; ++i) b.path(1 + 2 * i, 0, 1 + 2 * i, 12);
  b.layer(0.4).type("Internal infill").width(0.45);
  std::string s = b.str();
  char buf[160];
  for (int k = 0; k < 5; ++k) {
    const double r = 8 + 2 * k, e = 0.05 * r;
    std::snprintf(buf, sizeof buf, "G0 X%.6f Y%.6f\n", 10 + r, -5.0);
    s += buf;
    if (as_arcs) {
      std::snprintf(buf, sizeof buf, "G3 X%.6f Y%.6f I%.6f J0 E%.6f\n", 10 - r, -5.0, -r, e);
      s += buf;
      continue;
    }
    const int n = int(std::ceil(kPi / (2 * std::acos(1 - 0.001 / r))));
    for (int i = 1; i <= n; ++i) {
      const double a = kPi * i / n;
      std::snprintf(buf, sizeof buf, "G1 X%.6f Y%.6f E%.6f\n", 10 + r * std::cos(a), -5 + r * std::sin(a), e / n);
      s += buf;
    }
  }
  return s;
}

// `curvy analyze` on an arc-fitted file (G3) gives the figures of its linearised twin.
TEST(Arcs, AnArcFittedFileMeasuresAsItsLinearisedTwin) {
  const SupportAnalysis arcs = analyze_supports(parse_gcode_text(arcs_over_support(true)));
  const SupportAnalysis lines = analyze_supports(parse_gcode_text(arcs_over_support(false)));
  const SupportLayerFigures &a = arcs.total, &l = lines.total;
  ASSERT_GT(l.angles.count, 20u);
  EXPECT_EQ(a.angles.count, l.angles.count);
  EXPECT_NEAR(a.angles.mean_deg, l.angles.mean_deg, 0.5);
  EXPECT_EQ(a.spans.spans.count, l.spans.spans.count);
  EXPECT_NEAR(a.spans.spans.total, l.spans.spans.total, 0.01 * l.spans.spans.total);
  EXPECT_NEAR(a.spans.contact_length_mm, l.spans.contact_length_mm, 0.01 * l.spans.contact_length_mm);
  EXPECT_NEAR(a.object_length_mm, l.object_length_mm, 1e-3 * l.object_length_mm);
  EXPECT_NEAR(a.object_length_mm, kPi * (8 + 10 + 12 + 14 + 16), 0.01 * a.object_length_mm);
}


// --- Streaming: the file layer by layer, on grids of straight runs ---

/// The file without its layer comments: layers come from the Z of extrusion.
std::string without_layer_comments(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(";LAYER", 0) != 0) out += line + "\n";
  return out;
}

class Streaming : public ::testing::TestWithParam<const char*> {};

TEST_P(Streaming, StreamedFileGivesTheFiguresOfTheParsedFile) {
  const std::filesystem::path path = std::filesystem::path(CURVY_ANALYSIS_TEST_DATA) / GetParam();
  const SupportAnalysis whole = analyze_supports(parse_gcode_file(path));
  size_t moves = 0;
  const SupportAnalysis streamed = analyze_gcode_file(path, {}, "", &moves);
  EXPECT_EQ(moves, parse_gcode_file(path).moves.size());
  EXPECT_EQ(streamed.slicer, whole.slicer);
  EXPECT_NEAR(streamed.support_volume_mm3, whole.support_volume_mm3, 1e-9);
  ASSERT_GT(whole.total.angles.count, 0u);
  expect_same(whole, streamed);
  // Widths from E and layers without comments (inferred from Z) stream alike.
  const std::string bare = without_layer_comments(test::read_file(path));
  ASSERT_EQ(bare.find(";LAYER"), std::string::npos);
  const SupportAnalysis bare_whole = analyze_supports(parse_gcode_text(bare));
  EXPECT_GT(bare_whole.layers, 10u);
  expect_same(bare_whole, analyze_gcode_text(bare));
}

/// Every number of `expected` (JSON) is in `got` within tol; names the first that is not.
void expect_json_near(const nlohmann::json& expected, const nlohmann::json& got, const std::string& where) {
  if (expected.is_object()) {
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      if (it.key() == "source") continue;
      ASSERT_TRUE(got.contains(it.key())) << where << "." << it.key();
      expect_json_near(*it, got[it.key()], where + "." + it.key());
    }
  } else if (expected.is_array()) {
    ASSERT_EQ(expected.size(), got.size()) << where;
    for (size_t i = 0; i < expected.size(); ++i) expect_json_near(expected[i], got[i], where + "[" + std::to_string(i) + "]");
  } else if (expected.is_number()) {
    // The JSON rounds to 1e-4: allow one step of it, and round-off.
    const double e = expected.get<double>(), g = got.get<double>();
    ASSERT_LE(std::abs(e - g), 1.01e-4 + 1e-9 * std::abs(e)) << where << ": " << e << " then, " << g << " now";
  } else {
    ASSERT_EQ(expected, got) << where;
  }
}

TEST_P(Streaming, SameFiguresAsTheWholeFileAnalysis) {
  const std::filesystem::path dir(CURVY_ANALYSIS_TEST_DATA);
  const std::string name = GetParam();
  const auto expected =
      nlohmann::json::parse(test::read_file(dir / (name.substr(0, name.find('.')) + ".analysis.json")));
  const auto got = nlohmann::json::parse(support_analysis_json(analyze_gcode_file(dir / name)));
  expect_json_near(expected, got, name);
}

INSTANTIATE_TEST_SUITE_P(Peers, Streaming, ::testing::Values("prusa_u.gcode", "cura_u.gcode"),
                         [](const auto& i) { return std::string(i.param).substr(0, 5); });

/// Support lines x = 1, 3, ..., 9 and, above, object lines across them (along x, and at
/// 45 degrees), every extrusion cut into `pieces` collinear moves.
std::string crossing_lines(int pieces) {
  test::GcodeBuilder b;
  auto line = [&](double x0, double y0, double x1, double y1) {
    b.travel(x0, y0);
    for (int k = 1; k <= pieces; ++k)
      b.line(x0 + (x1 - x0) * k / pieces, y0 + (y1 - y0) * k / pieces, 0.1 / pieces);
  };
  b.layer(0.2).type("Support material").width(0.4);
  for (int i = 0; i < 5; ++i) line(1 + 2 * i, 0, 1 + 2 * i, 10);
  b.layer(0.4).type("Internal infill").width(0.45);
  for (int k = 0; k < 4; ++k) line(0, 1.5 + 2 * k, 10, 1.5 + 2 * k);
  b.type("External perimeter");
  line(0, 0.2, 9.8, 10);
  return b.str();
}

TEST(AnalysisStreaming, LinesCutIntoCrumbsKeepTheirFigures) {
  // 10 mm lines in 400 pieces of 0.025 mm (4000 segments a layer): the grids see
  // straight runs, and the figures are those of the uncut lines within 0.001 mm.
  const SupportAnalysis whole = analyze_gcode_text(crossing_lines(1));
  const SupportAnalysis crumbs = analyze_gcode_text(crossing_lines(400));
  const SupportLayerFigures &a = whole.total, &b = crumbs.total;
  ASSERT_EQ(a.angles.count, 25u);  // 4 lines and the diagonal over 5 support lines
  EXPECT_EQ(b.angles.count, a.angles.count);
  EXPECT_NEAR(b.angles.mean_deg, a.angles.mean_deg, 0.01);
  EXPECT_EQ(b.spans.spans.count, a.spans.spans.count);
  EXPECT_NEAR(b.spans.spans.total, a.spans.spans.total, 1e-3 * double(a.spans.spans.count));
  EXPECT_NEAR(b.spans.contact_length_mm, a.spans.contact_length_mm, 1e-3 * double(a.angles.count));
  EXPECT_NEAR(b.spans.infill.unsupported_mm, a.spans.infill.unsupported_mm, 1e-2);
  EXPECT_NEAR(b.support_length_mm, a.support_length_mm, 1e-6);
  // Spacing is sampled per segment: more samples, the same distances (2 mm apart).
  EXPECT_GT(b.spacing.count, a.spacing.count);
  EXPECT_NEAR(b.spacing.p50, a.spacing.p50, 1e-3);
  EXPECT_NEAR(b.spacing.p50, 2.0, 1e-3);
}


// Found by fuzz_gcode: a coordinate of 3e89 mm made the grid's cell count
// overflow an int (undefined behaviour, caught by UBSan). Such a file now analyses to
// defined figures, streamed and in memory alike.
TEST(AnalysisHostile, HugeCoordinatesGiveDefinedFigures) {
  const std::string huge(90, '3');
  for (const std::string& y : {huge, huge + "." + huge, "-" + huge}) {
    test::GcodeBuilder b;
    b.layer(0.2).type("Support material").width(0.4).path(0, 5, 10, 5);
    std::string text = b.str() + "G1 X1 Y" + y + " E0.1\n";
    test::GcodeBuilder c;
    c.layer(0.4).type("External perimeter").width(0.45).path(5, 0, 5, 10);
    text += c.str().substr(c.str().find(";LAYER_CHANGE"));
    const SupportAnalysis whole = analyze_supports(parse_gcode_text(text));
    const SupportAnalysis streamed = analyze_gcode_text(text);
    EXPECT_EQ(whole.layers, 2u);
    EXPECT_EQ(streamed.layers, 2u);
    EXPECT_EQ(whole.total.angles.count, streamed.total.angles.count);
    EXPECT_GE(whole.total.angles.count, 1u);  // the perimeter still crosses the support line
  }
}

}  // namespace
}  // namespace curvy

namespace curvy {
namespace {

// Found by fuzz_gcode: an arc of radius 2.3e74 mm next to object paths (a 342-byte
// input) took 4 s: its chords, 1e70 mm long, were each cut into 2^17 grid-sized pieces to be
// checked against the object's paths (SegmentGrid::visit). Such queries are now clipped to the
// grid first. The support far away is inside nothing; the short support line crossing the
// perimeter still counts.
TEST(AnalysisHostile, AstronomicalArcsNextToTheObjectAreClippedToItsGrid) {
  test::GcodeBuilder b;
  b.layer(0.2).type("External perimeter").width(0.45).path(5, 0, 5, 10);
  b.type("Support material").width(0.4).path(0, 5, 10, 5);
  // R < 0: the major arc, a circle of 1.5e75 mm cut into 1000 chords.
  std::string text = b.str() + "G3 X10 Y7 R-" + std::string(75, '3') + " E0.1\n";
  test::GcodeBuilder c;
  c.layer(0.4).type("External perimeter").width(0.45).path(5, 0, 5, 10);
  text += c.str().substr(c.str().find(";LAYER_CHANGE"));
  const SupportAnalysis a = analyze_gcode_text(text);
  EXPECT_EQ(a.layers, 2u);
  EXPECT_TRUE(std::isfinite(a.total.inside_object_mm));
  // The straight support line crosses the layer's own perimeter at x = 5: that overlap only
  // (about the two half widths, 0.85 mm, each side of it), nothing from the arc's far chords.
  EXPECT_LT(a.total.inside_object_mm, 3.0);
  EXPECT_GE(a.total.angles.count, 1u);  // the perimeter above crosses the support line
}

// fuzz_gcode ran at ~30 inputs/s: a few hundred bytes can hold lines of 26 m
// (inches), each sampled every 0.5 mm for the spacing. A segment now gets at most
// spacing_max_samples_per_segment samples, spread evenly; a segment shorter than that
// many steps (512 mm by default: longer than any bed) is sampled as before.
TEST(AnalysisHostile, LongLinesGetABoundedNumberOfSpacingSamples) {
  auto two_lines = [](double length_mm) {
    test::GcodeBuilder b;
    b.layer(0.2).type("Support material").width(0.4).path(0, 0, 0, length_mm).path(2, 0, 2, length_mm);
    return analyze_gcode_text(b.str());
  };
  const SupportAnalysis real = two_lines(200);  // a long real support line: 400 samples each
  EXPECT_EQ(real.total.spacing.count, 800u);
  EXPECT_NEAR(real.total.spacing.p50, 2.0, 1e-9);
  const SupportAnalysis hostile = two_lines(26000);  // 52,000 steps each: capped
  EXPECT_EQ(hostile.total.spacing.count, 2 * SupportAnalysisOptions{}.spacing_max_samples_per_segment);
  EXPECT_NEAR(hostile.total.spacing.p50, 2.0, 1e-9);
  EXPECT_NEAR(hostile.total.spacing.min, 2.0, 1e-9);
  EXPECT_NEAR(hostile.total.spacing.max, 2.0, 1e-9);
  // The same in inches (G20), as the fuzzer wrote it: 1024 inches of line.
  const std::string inch = "; generated by PrusaSlicer\nG21\nG90\nM83\n;LAYER_CHANGE\n;Z:0.2\n;TYPE:Support material\n"
                           ";WIDTH:0.4\nG1 Z0.2 F600\nG20\nG0 X0 Y0\nG1 X0 Y1024 E0.5\nG0 X0.08 Y0\nG1 X0.08 Y1024 E0.5\n";
  const SupportAnalysis in = analyze_gcode_text(inch);
  EXPECT_EQ(in.total.spacing.count, 2 * SupportAnalysisOptions{}.spacing_max_samples_per_segment);
  EXPECT_NEAR(in.total.spacing.p50, 0.08 * 25.4, 1e-9);
  SupportAnalysisOptions opt;
  opt.spacing_max_samples_per_segment = 10;
  test::GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(0, 0, 0, 100).path(2, 0, 2, 100);
  EXPECT_EQ(analyze_gcode_text(b.str(), opt).total.spacing.count, 20u);
  // The layer's cap: 10 lines of 400 steps (4000) into 1000 samples, 100 a line, same distances.
  test::GcodeBuilder many;
  many.layer(0.2).type("Support material").width(0.4);
  for (int k = 0; k < 10; ++k) many.path(2.0 * k, 0, 2.0 * k, 200);
  SupportAnalysisOptions lo;
  lo.spacing_max_samples_per_layer = 1000;
  const SupportAnalysis capped = analyze_gcode_text(many.str(), lo), full = analyze_gcode_text(many.str());
  EXPECT_EQ(full.total.spacing.count, 4000u);
  EXPECT_EQ(capped.total.spacing.count, 1000u);
  EXPECT_NEAR(capped.total.spacing.p50, 2.0, 1e-9);
  EXPECT_NEAR(capped.total.spacing.max, 2.0, 1e-9);
}

// fuzz_gcode: 1001 layers of one 4e35 mm line each took 2 s: the grid's cells
// grow with the extent (to 1e35 mm here), and every spacing ray still walked them 1 mm at a
// time, ten visits of the same cell. The walk now steps by the grid's own cell. Lines beside
// such a far one keep their exact spacing.
TEST(AnalysisHostile, SpacingBesideAFarLineIsExactWithHugeCells) {
  test::GcodeBuilder b;
  b.layer(0.2).type("Support material").width(0.4).path(0, 0, 0, 10).path(2, 0, 2, 10).path(5, 0, 5, 10);
  const std::string text = b.str() + "G0 X100 Y0\nG1 X100 Y4" + std::string(35, '4') + " E0.2\n";
  const SupportAnalysis a = analyze_gcode_text(text);
  EXPECT_EQ(a.layers, 1u);
  ASSERT_GE(a.total.spacing.count, 60u);  // 20 samples on each short line, and the far one's
  EXPECT_NEAR(a.total.spacing.min, 2.0, 1e-9);  // 0 to 2, and 2 to 5: 3 mm
  EXPECT_NEAR(a.total.spacing.p50, 2.0, 1e-9);
}

}  // namespace
}  // namespace curvy
