// The reader on hand-written snippets, on PrusaSlicer and CuraEngine output,
// and on truncated / corrupted files (parse or curvy::Error, never a crash).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "curvy/core/error.hpp"
#include "curvy/gcode/stats.hpp"
#include "gcode_test_util.hpp"

namespace curvy {
namespace {

const std::filesystem::path kData = CURVY_GCODE_TEST_DATA;

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void expect_bad_input(const std::string& text, const std::string& what, size_t line) {
  try {
    parse_gcode_text(text, "snippet.gcode");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("snippet.gcode:" + std::to_string(line) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(GcodeReader, MovesModesAndWordsInAnyOrder) {
  const std::string text =
      "; header line\n"
      "G21\nG90\nM83\n"
      "g1 f600 y5 X10 e0.5 ; lower case, any order\n"
      "N12 G1 X20 Y5 E+.25*71\n"
      "G1X30Y5E-0.1\n"
      "G91\nG1 X1 Y1 Z0.5 F1200\nG90\n"
      "M82\nG92 E10\nG1 X0 Y0 E12\n"
      "G28 X\nG1 Y1\n"
      "G28\nG0 Z1\n";
  const ParsedGcode g = parse_gcode_text(text);
  ASSERT_EQ(g.moves.size(), 7u);
  EXPECT_EQ(g.moves[0].to, (Vec3d{10, 5, 0}));
  EXPECT_DOUBLE_EQ(g.moves[0].e, 0.5);
  EXPECT_DOUBLE_EQ(g.moves[0].feed_mm_s, 10.0);
  EXPECT_EQ(g.moves[0].line, 5u);
  EXPECT_DOUBLE_EQ(g.moves[1].e, 0.25);
  EXPECT_DOUBLE_EQ(g.moves[2].e, -0.1);
  EXPECT_EQ(g.moves[3].to, (Vec3d{31, 6, 0.5}));  // G91: relative
  EXPECT_DOUBLE_EQ(g.moves[3].feed_mm_s, 20.0);
  EXPECT_DOUBLE_EQ(g.moves[4].e, 2.0);             // M82 after G92 E10: 12 - 10
  EXPECT_EQ(g.moves[5].from, (Vec3d{0, 0, 0.5}));  // G28 X homes X only (X was 0 already)
  EXPECT_EQ(g.moves[5].to, (Vec3d{0, 1, 0.5}));
  EXPECT_EQ(g.moves[6].from, (Vec3d{0, 0, 0}));    // G28 homes all
  EXPECT_EQ(g.moves[6].to, (Vec3d{0, 0, 1}));
  ASSERT_EQ(g.header_comments.size(), 1u);
  EXPECT_DOUBLE_EQ(g.end_state.e, 12.0);
  EXPECT_TRUE(g.end_state.absolute_e);
}

TEST(GcodeReader, G90ResetsRelativeExtrusionAsMarlinDoes) {
  const ParsedGcode g = parse_gcode_text("M83\nG1 X1 E1\nG90\nG1 X2 E3\n");
  ASSERT_EQ(g.moves.size(), 2u);
  EXPECT_DOUBLE_EQ(g.moves[1].e, 2.0);
}

TEST(GcodeReader, BadArcsAndMalformedNumbersAreRejectedWithTheLine) {
  expect_bad_input("G1 X1\nG2 X10 Y10 E1\n", "arc without I/J or R", 2);
  expect_bad_input("G3 X10 Y0 R1\n", "arc radius R is smaller", 1);
  expect_bad_input("G1 X5\nG3 X5 Y0 R3\n", "end point different from its start", 2);
  expect_bad_input("G1 X1\nG1 X2\nG1 X1.2.3\n", "malformed number", 3);
  expect_bad_input("G1 Xabc\n", "X", 1);
  expect_bad_input("G1 Xinf\n", "X has no number", 1);  // letters start the next word
  expect_bad_input("G1 Ynan\n", "Y has no number", 1);
  expect_bad_input("G1 X" + std::string(400, '9') + "\n", "malformed", 1);  // out of range
  expect_bad_input("G1 X.\n", "malformed", 1);
  expect_bad_input("G1 X1-2\n", "malformed", 1);
  expect_bad_input("G92 E\n", "no number", 1);
  expect_bad_input("M104 S2.0.0\n", "malformed", 1);
  EXPECT_THROW(parse_gcode_file(kData / "does_not_exist.gcode"), Error);
}

/// The moves' XY polyline from the first move's start.
double xy_length(const ParsedGcode& g) {
  double l = 0;
  for (const GcodeMove& m : g.moves) l += m.xy_length();
  return l;
}

/// Checks the moves of one arc: each chord's ends on the circle (c, r), each chord's
/// midpoint within 0.01 mm of it, the turn always to one side (ccw: left).
void expect_on_arc(const ParsedGcode& g, Vec2d c, double r, bool ccw) {
  ASSERT_GT(g.moves.size(), 4u);
  for (const GcodeMove& m : g.moves) {
    const Vec2d a{m.from.x, m.from.y}, b{m.to.x, m.to.y}, mid = (a + b) * 0.5;
    EXPECT_NEAR(norm(a - c), r, 1e-9);
    EXPECT_NEAR(norm(b - c), r, 1e-9);
    EXPECT_LE(r - norm(mid - c), 0.01 + 1e-12);
    EXPECT_EQ(cross(a - c, b - c) > 0, ccw);
  }
}

TEST(GcodeReader, ArcsWithIJAreChordsWithinAHundredthOfTheCircle) {
  // CCW quarter circle of radius 10 about the origin, from (10, 0) to (0, 10).
  const ParsedGcode g = parse_gcode_text("G90\nM83\nG1 X10 Y0\nG3 X0 Y10 I-10 J0 E1.5 F1200\n");
  ParsedGcode arc = g;
  arc.moves.erase(arc.moves.begin());
  expect_on_arc(arc, {0, 0}, 10, true);
  EXPECT_EQ(arc.moves.back().to, (Vec3d{0, 10, 0}));
  EXPECT_NEAR(xy_length(arc), 10 * kPi / 2, 0.01);
  double e = 0;
  for (const GcodeMove& m : arc.moves) {
    e += m.e;
    EXPECT_EQ(m.line, 4u);
  }
  EXPECT_NEAR(e, 1.5, 1e-12);
  EXPECT_NEAR(arc.moves[0].feed_mm_s, 20, 1e-12);
  // The same clockwise from (0, 10) to (10, 0): stays in the first quadrant.
  const ParsedGcode cw = parse_gcode_text("G1 X0 Y10\nG2 X10 Y0 I0 J-10 E1\n");
  ParsedGcode cw_arc = cw;
  cw_arc.moves.erase(cw_arc.moves.begin());
  expect_on_arc(cw_arc, {0, 0}, 10, false);
  for (const GcodeMove& m : cw_arc.moves) EXPECT_GE(std::min(m.to.x, m.to.y), -1e-9);
  // End = start with I/J: a full circle; relative I/J also under G91; Z rises along a helix.
  const ParsedGcode full = parse_gcode_text("G1 X10 Y0 Z1\nG91\nG2 X0 Y0 Z2 I-10 J0 E3\n");
  // Chords of sagitta 0.01 mm on r = 10 (angle t = 0.089) are shorter by ~t^2 / 24 = 0.03%.
  EXPECT_NEAR(xy_length(full) - 10, 2 * kPi * 10, 2 * kPi * 10 * 5e-4);
  EXPECT_EQ(full.moves.back().to, (Vec3d{10, 0, 3}));
  EXPECT_NEAR(full.moves[full.moves.size() / 2].to.z, 2, 0.05);
}

// One line cannot become a million moves: a full circle of 100 m radius is 1000 chords.
TEST(GcodeReader, AHugeArcHasABoundedNumberOfChords) {
  const ParsedGcode g = parse_gcode_text("G1 X100000 Y0\nG2 X100000 Y0 I-100000 J0 E1\n");
  EXPECT_EQ(g.moves.size(), 1u + 1000u);
  EXPECT_EQ(g.moves.back().to, (Vec3d{100000, 0, 0}));
}

// Found by fuzz_gcode (build-fuzz/findings/gcode/crash-dc5933e7...): an R of 7.4e95 mm
// made the chord step 0 and the chord count infinite, cast to int (undefined behaviour,
// caught by UBSan). Now the arc gets the bounded number of chords and ends where it should.
TEST(GcodeReader, AnAstronomicalArcRadiusGivesBoundedDefinedChords) {
  const std::string r(96, '4');
  const ParsedGcode g = parse_gcode_text("G1 X8 Y5\nG3 X10 Y7 R7" + r + " E0.1\n");
  ASSERT_GE(g.moves.size(), 2u);
  EXPECT_LE(g.moves.size(), 1u + 1000u);
  EXPECT_EQ(g.moves.back().to, (Vec3d{10, 7, 0}));
  double e = 0;
  for (size_t i = 1; i < g.moves.size(); ++i) e += g.moves[i].e;
  EXPECT_NEAR(e, 0.1, 1e-12);
}

TEST(GcodeReader, ArcsWithRTakeTheShortOrTheLongWay) {
  // From (0, 10) to (10, 0), clockwise: R 10 is the quarter about (0, 0), R -10 the three
  // quarters about (10, 10).
  ParsedGcode minor = parse_gcode_text("G1 X0 Y10\nG2 X10 Y0 R10 E1\n");
  minor.moves.erase(minor.moves.begin());
  expect_on_arc(minor, {0, 0}, 10, false);
  EXPECT_NEAR(xy_length(minor), 10 * kPi / 2, 0.01);
  ParsedGcode major = parse_gcode_text("G1 X0 Y10\nG2 X10 Y0 R-10 E1\n");
  major.moves.erase(major.moves.begin());
  expect_on_arc(major, {10, 10}, 10, false);
  EXPECT_NEAR(xy_length(major), 10 * 3 * kPi / 2, 0.02);
  // Counter-clockwise R 10: the quarter about (10, 10).
  ParsedGcode ccw = parse_gcode_text("G1 X0 Y10\nG3 X10 Y0 R10 E1\n");
  ccw.moves.erase(ccw.moves.begin());
  expect_on_arc(ccw, {10, 10}, 10, true);
}

TEST(GcodeReader, InchesAbsoluteRelativeAndResetsMidFile) {
  const ParsedGcode g = parse_gcode_text(
      "G21\nG90\nM82\nG1 X10 Y0 E1\n"  // absolute E: 1
      "G20\nG1 X1 E1.1 F60\n"            // inches: X 25.4 mm, E to 27.94: +26.94
      "G21\nG92 E0\nM83\nG1 X30 E0.5\n" // relative E after the reset: 0.5
      "G91\nG1 X-5 Y5 E0.25\n"           // relative XYZ (and E)
      "G92 X0 Y0\nG90\nG1 X1 Y1 E2\n"); // G92 XY: (25, 5) is now (0, 0); G90 makes E absolute from 0.75
  ASSERT_EQ(g.moves.size(), 5u);
  EXPECT_DOUBLE_EQ(g.moves[0].e, 1);
  EXPECT_DOUBLE_EQ(g.moves[1].to.x, 25.4);
  EXPECT_NEAR(g.moves[1].e, 1.1 * 25.4 - 1, 1e-12);
  EXPECT_NEAR(g.moves[1].feed_mm_s, 25.4, 1e-12);  // 60 inch/min
  EXPECT_DOUBLE_EQ(g.moves[2].e, 0.5);
  EXPECT_DOUBLE_EQ(g.moves[2].to.x, 30);
  EXPECT_EQ(g.moves[3].to, (Vec3d{25, 5, 0}));
  EXPECT_DOUBLE_EQ(g.moves[3].e, 0.25);
  EXPECT_EQ(g.moves[4].from, (Vec3d{0, 0, 0}));
  EXPECT_EQ(g.moves[4].to, (Vec3d{1, 1, 0}));
  EXPECT_DOUBLE_EQ(g.moves[4].e, 2 - 0.75);
}

TEST(GcodeReader, OrcaAndBambuTagsGiveLayersAndFeatures) {
  // OrcaSlicer writes PrusaSlicer's layer comments and its own; one layer each.
  const ParsedGcode g = parse_gcode_text(
      "; generated by OrcaSlicer 2.1.1\nG90\nM83\n"
      ";LAYER_CHANGE\n;Z:0.2\n;HEIGHT:0.2\n; CHANGE_LAYER\n; Z_HEIGHT: 0.2\n; LAYER_HEIGHT: 0.2\n"
      "; FEATURE: Outer wall\n; LINE_WIDTH: 0.42\nG1 X10 Y0 Z0.2 E0.5\n"
      "; FEATURE: Sparse infill\nG1 X10 Y10 E0.5\n"
      "; CHANGE_LAYER\n; Z_HEIGHT: 0.4\n; LAYER_HEIGHT: 0.2\nG1 Z0.4\n"
      "; FEATURE: Support\nG2 X0 Y10 R5 E0.5\n"
      "; FEATURE: Support interface\nG1 X0 Y0 E0.5\n");
  ASSERT_EQ(g.layer_z.size(), 2u);
  EXPECT_DOUBLE_EQ(g.layer_z[0], 0.2);
  EXPECT_DOUBLE_EQ(g.layer_z[1], 0.4);
  EXPECT_EQ(g.moves.front().type, "External perimeter");
  EXPECT_DOUBLE_EQ(g.moves.front().width_mm, 0.42);
  EXPECT_EQ(g.moves[1].type, "Internal infill");
  EXPECT_EQ(g.moves.back().type, "Support material interface");
  EXPECT_EQ(g.moves.back().layer, 1);
  EXPECT_EQ(g.moves[g.moves.size() - 2].type, "Support material");
}

TEST(GcodeReader, Simplify3DTagsGiveLayersAndFeatures) {
  const ParsedGcode g = parse_gcode_text(
      "; G-Code generated by Simplify3D(R) Version 4.1.2\n; layerHeight,0.2\nG90\nM83\n"
      "; layer 1, Z = 0.200\n; feature outer perimeter\nG1 Z0.2\nG1 X10 E0.5\n"
      "; feature solid layer\nG1 Y10 E0.5\n"
      "; layer 2, Z = 0.400\n; feature dense support\nG1 Z0.4\nG1 X0 E0.5\n"
      "; feature support\nG1 Y0 E0.5\n");
  ASSERT_EQ(g.layer_z.size(), 2u);
  EXPECT_DOUBLE_EQ(g.layer_z[1], 0.4);
  const std::vector<std::string> types = {"External perimeter", "Solid infill", "Support material interface",
                                          "Support material"};
  std::vector<std::string> got;
  for (const GcodeMove& m : g.moves)
    if (m.extrudes()) got.push_back(m.type);
  EXPECT_EQ(got, types);
}

TEST(GcodeReader, RecordsTemperatureAndFanCommands) {
  const ParsedGcode g = parse_gcode_text(
      "M140 S60\nM104 S200\nM190 S60\nM109 R205\nG1 X1 E1 F600\nM106 S128\nM107\nG1 X2 E1\nM106\nM105\n");
  ASSERT_EQ(g.commands.size(), 7u);
  EXPECT_EQ(g.commands[0].code, "M140");
  EXPECT_EQ(g.commands[3].code, "M109");
  EXPECT_DOUBLE_EQ(g.commands[3].value, 205);
  EXPECT_EQ(g.commands[3].before_move, 0u);
  EXPECT_EQ(g.commands[4].code, "M106");
  EXPECT_DOUBLE_EQ(g.commands[4].value, 128);
  EXPECT_EQ(g.commands[4].before_move, 1u);
  EXPECT_EQ(g.commands[5].code, "M107");
  EXPECT_DOUBLE_EQ(g.commands[6].value, 255);  // M106 without S: full speed
  EXPECT_EQ(g.commands[6].line, 9u);
}

TEST(GcodeReader, LayersFromPrusaCuraOrZ) {
  const ParsedGcode prusa = parse_gcode_text(
      ";LAYER_CHANGE\n;Z:0.3\n;HEIGHT:0.3\nG1 Z0.3\n;TYPE:External perimeter\n;WIDTH:0.45\nG1 X1 E1\n"
      ";LAYER_CHANGE\n;Z:0.5\n;HEIGHT:0.2\n;LAYER:1\nG1 Z0.5\nG1 X2 E1\n");
  ASSERT_EQ(prusa.layer_z.size(), 2u);
  EXPECT_DOUBLE_EQ(prusa.layer_z[1], 0.5);
  EXPECT_EQ(prusa.moves.back().layer, 1);
  EXPECT_EQ(prusa.moves.back().type, "External perimeter");
  EXPECT_DOUBLE_EQ(prusa.moves.back().width_mm, 0.45);
  EXPECT_DOUBLE_EQ(prusa.moves.back().height_mm, 0.2);
  EXPECT_DOUBLE_EQ(prusa.moves[1].height_mm, 0.3);

  const ParsedGcode cura = parse_gcode_text(
      "M83\nG1 X5 E2 Z0.3\n;LAYER:0\n;TYPE:WALL-OUTER\nG1 Z0.2\nG1 X1 E1\n;TYPE:SKIN\nG1 X2 E1\n;LAYER:1\n"
      ";TYPE:FILL\nG1 Z0.4\nG1 X3 E1\n;TYPE:SUPPORT-ROOF\nG1 X4 E1\n;TYPE:PRIME-TOWER\nG1 X5 E1\n");
  ASSERT_EQ(cura.layer_z.size(), 2u);
  EXPECT_DOUBLE_EQ(cura.layer_z[0], 0.2);  // first extruding Z of the layer
  EXPECT_EQ(cura.moves[0].layer, -1);      // before the first layer
  EXPECT_EQ(cura.moves[2].type, "External perimeter");
  EXPECT_EQ(cura.moves[3].type, "Solid infill");
  EXPECT_EQ(cura.moves[5].type, "Internal infill");
  EXPECT_EQ(cura.moves[6].type, "Support material interface");
  EXPECT_EQ(cura.moves[7].type, "PRIME-TOWER");

  const ParsedGcode bare = parse_gcode_text("M83\nG1 Z0.2\nG1 X1 E1\nG1 X2 E1\nG1 Z1.2\nG1 Z0.4\nG1 X3 E1\nG1 Z0.6 X4 E1\n");
  ASSERT_EQ(bare.layer_z.size(), 3u);
  EXPECT_DOUBLE_EQ(bare.layer_z[1], 0.4);
  EXPECT_EQ(bare.moves.back().layer, 2);
}

TEST(GcodeReader, NormalisesCuraFeatureNames) {
  EXPECT_EQ(normalise_feature_type("WALL-OUTER"), "External perimeter");
  EXPECT_EQ(normalise_feature_type("WALL-INNER"), "Perimeter");
  EXPECT_EQ(normalise_feature_type("SKIN"), "Solid infill");
  EXPECT_EQ(normalise_feature_type("FILL"), "Internal infill");
  EXPECT_EQ(normalise_feature_type("SUPPORT"), "Support material");
  EXPECT_EQ(normalise_feature_type("SUPPORT-INTERFACE"), "Support material interface");
  EXPECT_EQ(normalise_feature_type("SKIRT"), "Skirt/Brim");
  EXPECT_EQ(normalise_feature_type("Overhang perimeter"), "Overhang perimeter");
}

/// Lines that start with `prefix` in a file.
size_t count_prefix(const std::string& text, const std::string& prefix) {
  return test::count_lines_starting(text, prefix);
}

TEST(GcodeReader, ReadsPrusaSlicerOutput) {
  const std::string text = read_text(kData / "prusa_castle.gcode");
  ASSERT_FALSE(text.empty());
  const ParsedGcode g = parse_gcode_file(kData / "prusa_castle.gcode");
  EXPECT_EQ(g.layer_z.size(), count_prefix(text, ";LAYER_CHANGE"));
  EXPECT_GT(g.layer_z.size(), 50u);
  for (size_t i = 1; i < g.layer_z.size(); ++i) EXPECT_GT(g.layer_z[i], g.layer_z[i - 1]);
  const std::set<std::string> prusa_names = {"External perimeter", "Perimeter", "Overhang perimeter",
                                             "Internal infill", "Solid infill", "Top solid infill",
                                             "Bridge infill", "Gap fill", "Skirt/Brim", "Custom"};
  for (const GcodeMove& m : g.moves)
    if (m.extrudes() && m.xy_length() > 0) {
      EXPECT_TRUE(prusa_names.count(m.type)) << m.type;
    }
  const std::string* mm = find_comment_value(g, "filament used [mm]");
  ASSERT_NE(mm, nullptr);
  const double reported = std::stod(*mm);
  const GcodeStats s = stats_from_parsed(g);
  EXPECT_NEAR(s.filament_mm, reported, 0.005 * reported);
  EXPECT_EQ(s.layers, g.layer_z.size());
  EXPECT_GT(s.extrusion_mm_by_type.at("External perimeter"), 100);
  // PrusaSlicer's own estimate ("5m 57s") uses its machine limits; ours should be the same order.
  EXPECT_GT(s.print_time_s, 0.3 * 357);
  EXPECT_LT(s.print_time_s, 3.0 * 357);
}

TEST(GcodeReader, ReadsCuraEngineOutput) {
  const std::string text = read_text(kData / "cura_castle.gcode");
  ASSERT_FALSE(text.empty());
  const ParsedGcode g = parse_gcode_text(text, "cura_castle.gcode");
  EXPECT_EQ(g.layer_z.size(), count_prefix(text, ";LAYER:"));
  EXPECT_GT(g.layer_z.size(), 50u);
  std::set<std::string> types;
  for (const GcodeMove& m : g.moves)
    if (m.extrudes() && m.xy_length() > 0) types.insert(m.type);
  EXPECT_TRUE(types.count("External perimeter"));
  EXPECT_TRUE(types.count("Internal infill"));
  for (const char* raw : {"WALL-OUTER", "WALL-INNER", "SKIN", "FILL"}) EXPECT_FALSE(types.count(raw)) << raw;
  // CuraEngine prints the real total on stderr (its header keeps a placeholder).
  const std::string log = read_text(kData / "cura_castle.stderr_tail.txt");
  const std::string key = ";Filament used: ";
  const size_t at = log.find(key);
  ASSERT_NE(at, std::string::npos);
  const double reported_mm = std::stod(log.substr(at + key.size())) * 1000;
  EXPECT_NEAR(stats_from_parsed(g).filament_mm, reported_mm, 0.005 * reported_mm);
}

/// Parses `text`; only curvy::Error may escape (anything else fails the test).
void parse_or_error(const std::string& text) {
  try {
    const ParsedGcode g = parse_gcode_text(text, "fuzz.gcode");
    const GcodeStats s = stats_from_parsed(g);
    EXPECT_TRUE(std::isfinite(s.filament_mm));
    EXPECT_TRUE(std::isfinite(s.print_time_s));
  } catch (const Error&) {
  }
}

TEST(GcodeReader, TruncatedAndCorruptedFilesParseOrThrowCurvyError) {
  GcodeOptions opt;
  opt.start_template = "G28\nG1 Z5 F3000\n";
  std::ostringstream out;
  write_gcode(out, test::sample_layers(3, true), opt, {{"key", "value"}});
  const std::string valid = out.str();
  for (size_t cut = 0; cut <= valid.size(); cut += 1 + valid.size() / 300) parse_or_error(valid.substr(0, cut));
  std::mt19937 rng(12345);
  const std::string alphabet = "GMXYZEFNST0123456789.-+*; \n\r\tabcxyz:=\x01\xff";
  for (int round = 0; round < 300; ++round) {
    std::string bad = valid;
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < edits; ++k) {
      const size_t at = rng() % bad.size();
      switch (rng() % 3) {
        case 0: bad[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: bad.erase(at, 1 + rng() % 20); break;
        default: bad.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    parse_or_error(bad);
  }
  // The peers' files too (their first 40 kB: header, start code, first layers).
  for (const char* name : {"prusa_castle.gcode", "cura_castle.gcode"}) {
    const std::string peer = read_text(kData / name).substr(0, 40000);
    for (int round = 0; round < 60; ++round) {
      std::string bad = peer;
      for (int k = 0; k < 4; ++k) bad[rng() % bad.size()] = alphabet[rng() % alphabet.size()];
      parse_or_error(bad);
    }
  }
  parse_or_error("");
  parse_or_error(std::string(1000, ';'));
  parse_or_error(std::string("G1 X") + std::string(400, '9') + "\n");
}

// The machine limits of PrusaSlicer's header (and ours) reach the time estimate: M204 S sets
// both accelerations, P and T then each their own, M201 caps them, M205 X/Y is the jerk.
TEST(GcodeReader, MachineLimitsCommands) {
  const ParsedGcode g = parse_gcode_text(
      "M201 X900 Y800 Z500 E5000\nM203 X200 Y150 Z12\nM204 S1500\nM204 P1200 R1100 T1300\nM205 X9 Y10 Z0.2\n"
      "G1 X10 F600\n");
  const KinematicLimits lim = machine_limits_of(g);
  EXPECT_EQ(lim.axis_accel_mm_s2, 800);
  EXPECT_EQ(lim.max_feedrate_mm_s, 150);
  EXPECT_EQ(lim.accel_mm_s2, 1200);
  EXPECT_EQ(lim.travel_accel_mm_s2, 1300);
  EXPECT_EQ(lim.retract_accel_mm_s2, 1100);
  EXPECT_EQ(lim.jerk_mm_s, 9);
  // Without limit commands the given ones stay.
  const KinematicLimits given{700, 5};
  const KinematicLimits same = machine_limits_of(parse_gcode_text("G1 X10 F600\n"), given);
  EXPECT_EQ(same.accel_mm_s2, 700);
  EXPECT_EQ(same.jerk_mm_s, 5);
  EXPECT_EQ(same.axis_accel_mm_s2, 0);
}

}  // namespace
}  // namespace curvy
