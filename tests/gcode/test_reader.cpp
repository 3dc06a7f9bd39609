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

TEST(GcodeReader, ArcsAndMalformedNumbersAreRejectedWithTheLine) {
  expect_bad_input("G1 X1\nG2 X10 Y10 I5 J0\n", "arc moves are not supported", 2);
  expect_bad_input("G3 X1 Y1 R1\n", "arc moves are not supported", 1);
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

}  // namespace
}  // namespace curvy
