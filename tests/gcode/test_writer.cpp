// The writer, checked by reading its output back and comparing meaning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <set>

#include "curvy/core/error.hpp"
#include "curvy/gcode/stats.hpp"
#include "gcode_test_util.hpp"

namespace curvy {
namespace {

using test::sample_layers;
using test::write_and_parse;

/// Filament per XY mm from the bead cross-section, written out here independently.
double bead_e_per_mm(double w, double h, double d) {
  const double pi = 3.14159265358979323846;
  return ((w - h) * h + pi * (h / 2) * (h / 2)) / (pi * (d / 2) * (d / 2));
}

const std::set<std::string> kRoleNames = {"External perimeter", "Perimeter", "Internal infill",
                                          "Solid infill", "Top solid infill", "Bridge infill",
                                          "Skirt/Brim", "Support material", "Support material interface"};

TEST(GcodeWriter, ExtrusionPerMmFollowsTheBeadFormula) {
  for (double mult : {1.0, 0.93}) {
    GcodeOptions opt;
    opt.extrusion_multiplier = mult;
    const auto w = write_and_parse(sample_layers(3, true), opt);
    size_t checked = 0;
    for (const GcodeMove& m : w.parsed.moves) {
      if (!m.extrudes() || m.xy_length() < 1.0) continue;
      const double expect = mult * bead_e_per_mm(m.width_mm, m.height_mm, opt.filament_diameter_mm);
      EXPECT_NEAR(m.e / m.xy_length(), expect, 1e-4 * expect) << "line " << m.line;
      ++checked;
    }
    EXPECT_GT(checked, 20u);
  }
}

TEST(GcodeWriter, ExtrudesExactlyAlongThePathsAndNeverOnTravel) {
  const auto layers = sample_layers(2, true);
  const auto w = write_and_parse(layers, GcodeOptions{});
  std::map<std::string, double> expected_len;
  for (const auto& l : layers)
    for (const auto& g : l.groups)
      for (const auto& p : g.paths) expected_len[std::string(role_name(p.role))] += p.length_mm();
  std::map<std::string, double> extruded_len;
  for (const GcodeMove& m : w.parsed.moves) {
    if (m.extrudes()) {
      EXPECT_TRUE(kRoleNames.count(m.type)) << "extruding move with type '" << m.type << "' at line " << m.line;
      extruded_len[m.type] += m.xy_length();
    }
  }
  ASSERT_EQ(extruded_len.size(), expected_len.size());
  for (const auto& [type, len] : expected_len) EXPECT_NEAR(extruded_len[type], len, 1e-6) << type;
  // Travels are G0 and carry no E.
  std::istringstream in(w.text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("G0 ", 0) == 0) {
      EXPECT_EQ(line.find('E'), std::string::npos) << line;
    }
}

TEST(GcodeWriter, HeatsBeforeTheFirstExtrusionAndSwitchesAfterLayerOne) {
  GcodeOptions opt;
  opt.first_layer_nozzle_temp_c = 220;
  opt.nozzle_temp_c = 205;
  opt.first_layer_bed_temp_c = 65;
  opt.bed_temp_c = 55;
  const auto w = write_and_parse(sample_layers(3, false), opt);
  size_t first_extrusion = w.parsed.moves.size();
  for (size_t i = 0; i < w.parsed.moves.size(); ++i)
    if (w.parsed.moves[i].extrudes()) { first_extrusion = i; break; }
  ASSERT_LT(first_extrusion, w.parsed.moves.size());
  bool nozzle_wait = false, bed_wait = false, nozzle_set = false, later_nozzle = false, later_bed = false;
  for (const GcodeCommand& c : w.parsed.commands) {
    const bool early = c.before_move <= first_extrusion;
    if (early && c.code == "M109" && c.value == 220) nozzle_wait = true;
    if (early && c.code == "M104" && c.value == 220) nozzle_set = true;
    if (early && c.code == "M190" && c.value == 65) bed_wait = true;
    if (!early && c.code == "M104" && c.value == 205) {
      later_nozzle = true;
      EXPECT_GE(w.parsed.moves[c.before_move].layer, 1);
    }
    if (!early && c.code == "M140" && c.value == 55) later_bed = true;
  }
  EXPECT_TRUE(nozzle_wait && bed_wait && nozzle_set);
  EXPECT_TRUE(later_nozzle && later_bed);
}

TEST(GcodeWriter, StartTemplateWithItsOwnWaitsIsNotDoubled) {
  GcodeOptions opt;
  opt.start_template = "M190 S{first_layer_bed_temp}\nM109 S{first_layer_nozzle_temp}\nG28\n";
  const auto w = write_and_parse(sample_layers(1, false), opt);
  EXPECT_EQ(test::count_lines_starting(w.text, "M190"), 1u);
  EXPECT_EQ(test::count_lines_starting(w.text, "M109"), 1u);
  EXPECT_NE(w.text.find("M109 S215\n"), std::string::npos);
}

TEST(GcodeWriter, EveryLayerHasTheViewerComments) {
  const auto layers = sample_layers(5, true);
  const auto w = write_and_parse(layers, GcodeOptions{});
  EXPECT_EQ(test::count_lines_starting(w.text, ";LAYER_CHANGE"), layers.size());
  EXPECT_EQ(test::count_lines_starting(w.text, ";Z:"), layers.size());
  EXPECT_EQ(test::count_lines_starting(w.text, ";HEIGHT:"), layers.size());
  EXPECT_EQ(test::count_lines_starting(w.text, ";LAYER:"), layers.size());
  ASSERT_EQ(w.parsed.layer_z.size(), layers.size());
  for (size_t i = 0; i < layers.size(); ++i) EXPECT_NEAR(w.parsed.layer_z[i], layers[i].print_z, 1e-9);
  // Extrusion happens at the layer's Z, inside that layer.
  for (const GcodeMove& m : w.parsed.moves)
    if (m.extrudes() && m.xy_length() > 0) {
      ASSERT_GE(m.layer, 0);
      EXPECT_NEAR(m.to.z, layers[static_cast<size_t>(m.layer)].print_z, 1e-9);
      EXPECT_NEAR(m.height_mm, 0.2, 1e-12);
    }
  EXPECT_GE(test::count_lines_starting(w.text, ";WIDTH:"), 2u);
  EXPECT_NE(w.text.find(";FLAVOR:Marlin\n"), std::string::npos);
  EXPECT_NE(w.text.find(";LAYER_COUNT:5\n"), std::string::npos);
}

TEST(GcodeWriter, AbsoluteExtrusionGivesTheSameFilament) {
  GcodeOptions rel, abs;
  abs.relative_e = false;
  const auto layers = sample_layers(4, true);
  const auto a = write_and_parse(layers, rel);
  const auto b = write_and_parse(layers, abs);
  EXPECT_NE(a.text.find("\nM83"), std::string::npos);
  EXPECT_NE(b.text.find("\nM82"), std::string::npos);
  EXPECT_EQ(b.text.find("\nM83"), std::string::npos);
  const double fa = stats_from_parsed(a.parsed).filament_mm, fb = stats_from_parsed(b.parsed).filament_mm;
  EXPECT_GT(fa, 1.0);
  EXPECT_NEAR(fa, fb, 1e-6 * fa);
  // In absolute mode E only grows while extruding.
  for (const GcodeMove& m : b.parsed.moves)
    if (m.xy_length() > 0) {
      EXPECT_GE(m.e, 0);
    }
}

/// Index ranges of the retraction moves (E < 0, no XY) in the parse.
size_t retractions_between(const ParsedGcode& g, size_t from_move, size_t to_move) {
  size_t n = 0;
  for (size_t i = from_move; i < to_move && i < g.moves.size(); ++i)
    if (g.moves[i].e < 0 && g.moves[i].xy_length() == 0) ++n;
  return n;
}

TEST(GcodeWriter, RetractsOnLongTravelsBetweenGroupsOnly) {
  const auto w = write_and_parse(sample_layers(1, true), GcodeOptions{});
  const auto& mv = w.parsed.moves;
  // Find the infill line's last move and the first move of the far group's loop.
  size_t infill_end = 0, far_start = 0;
  for (size_t i = 0; i < mv.size(); ++i) {
    if (mv[i].extrudes() && mv[i].type == "Internal infill") infill_end = i;
    if (mv[i].extrudes() && mv[i].type == "Perimeter" && far_start == 0) far_start = i;
  }
  ASSERT_GT(far_start, infill_end);
  EXPECT_EQ(retractions_between(w.parsed, infill_end, far_start), 1u);
  // The loop -> infill travel (10.2 mm, inside the square) is not retracted.
  size_t loop_end = 0, infill_start = 0;
  for (size_t i = 0; i < mv.size(); ++i) {
    if (mv[i].extrudes() && mv[i].type == "External perimeter") loop_end = i;
    if (mv[i].extrudes() && mv[i].type == "Internal infill" && infill_start == 0) infill_start = i;
  }
  ASSERT_GT(infill_start, loop_end);
  EXPECT_GT(std::hypot(mv[infill_start].from.x - mv[loop_end].to.x, mv[infill_start].from.y - mv[loop_end].to.y),
            GcodeOptions{}.retract_min_travel_mm);
  EXPECT_EQ(retractions_between(w.parsed, loop_end, infill_start), 0u);
  // Without avoid_crossing_perimeters the same travel is retracted.
  GcodeOptions no_avoid;
  no_avoid.avoid_crossing_perimeters = false;
  const auto w2 = write_and_parse(sample_layers(1, true), no_avoid);
  EXPECT_GT(stats_from_parsed(w2.parsed).retractions, stats_from_parsed(w.parsed).retractions);
}

TEST(GcodeWriter, RetractsWhenTheTravelLeavesTheTravelArea) {
  // A U-shaped island: two lines in the arms; the straight travel between them crosses the gap.
  LayerToolpaths l;
  l.print_z = 0.2;
  PathGroup g;
  g.travel_area = {geo::ExPolygon{{geo::to_point({0, 0}), geo::to_point({30, 0}), geo::to_point({30, 30}),
                                   geo::to_point({20, 30}), geo::to_point({20, 10}), geo::to_point({10, 10}),
                                   geo::to_point({10, 30}), geo::to_point({0, 30})},
                                  {}}};
  g.paths.push_back(test::line_path({5, 5}, {5, 25}, ExtrusionRole::SolidInfill));
  g.paths.push_back(test::line_path({25, 25}, {25, 5}, ExtrusionRole::SolidInfill));
  l.groups.push_back(g);
  const auto w = write_and_parse({l}, GcodeOptions{});
  // The first travel onto the bed, the travel across the gap, and the one before the end template.
  EXPECT_EQ(stats_from_parsed(w.parsed).retractions, 3u);
  // The same two lines with a travel area that contains the straight travel: no gap retraction.
  l.groups[0].travel_area = {geo::ExPolygon{test::square_mm(0, 0, 30), {}}};
  EXPECT_EQ(stats_from_parsed(write_and_parse({l}, GcodeOptions{}).parsed).retractions, 2u);
}

TEST(GcodeWriter, ZHopLiftsRetractedTravels) {
  GcodeOptions opt;
  opt.z_hop_mm = 0.4;
  const auto w = write_and_parse(sample_layers(2, true), opt);
  size_t hops = 0;
  for (const GcodeMove& m : w.parsed.moves) {
    if (m.xy_length() > 0 && !m.extrudes() && m.layer >= 0 &&
        std::abs(m.to.z - w.parsed.layer_z[static_cast<size_t>(m.layer)] - 0.4) < 1e-9)
      ++hops;
    if (m.extrudes() && m.xy_length() > 0) {
      EXPECT_NEAR(m.to.z, w.parsed.layer_z[static_cast<size_t>(m.layer)], 1e-9);
    }
  }
  EXPECT_GE(hops, 2u);
}

TEST(GcodeWriter, FanOffOnTheFirstLayersThenOn) {
  GcodeOptions opt;
  opt.fan_percent = 50;
  opt.disable_fan_first_layers = 2;
  const auto w = write_and_parse(sample_layers(4, false), opt);
  bool off_first = false, on_later = false;
  for (const GcodeCommand& c : w.parsed.commands) {
    const int layer = c.before_move < w.parsed.moves.size() ? w.parsed.moves[c.before_move].layer : -1;
    if (c.code == "M107" && layer == 0) off_first = true;
    if (c.code == "M106") {
      EXPECT_EQ(layer, 2);
      EXPECT_NEAR(c.value, 255 * 0.5, 0.51);
      on_later = true;
    }
  }
  EXPECT_TRUE(off_first && on_later);
}

TEST(GcodeWriter, StatsAgreeWithWhatIsReadBack) {
  GcodeOptions opt;
  opt.start_template = "G28 ; home {printer_name}\nG1 Z5 F3000\nG1 X5 Y5 F6000\nG1 X60 E8 F1200 ; purge\n";
  opt.end_template = "G92 E0\nG1 E-2 F2400\nG91\nG1 Z10 F600\nG90\nG1 X0 Y200 F6000\nM104 S0\nM140 S0\n";
  for (bool relative : {true, false}) {
    opt.relative_e = relative;
    const auto w = write_and_parse(sample_layers(6, true), opt, {{"layer_height", "0.2"}});
    const GcodeStats read = stats_from_parsed(w.parsed, opt.filament_diameter_mm, opt.filament_density_g_cm3);
    const GcodeStats& s = w.stats;
    EXPECT_EQ(s.layers, 6u);
    EXPECT_EQ(read.layers, s.layers);
    EXPECT_NEAR(read.filament_mm, s.filament_mm, 1e-6 * s.filament_mm);
    EXPECT_NEAR(read.filament_g, s.filament_g, 1e-6 * s.filament_g);
    EXPECT_NEAR(read.print_time_s, s.print_time_s, 0.01 * s.print_time_s);
    EXPECT_EQ(read.retractions, s.retractions);
    EXPECT_NEAR(read.travel_mm, s.travel_mm, 1e-6 * s.travel_mm);
    ASSERT_EQ(read.filament_mm_by_type.size(), s.filament_mm_by_type.size());
    for (const auto& [type, mm] : s.extrusion_mm_by_type) EXPECT_NEAR(read.extrusion_mm_by_type.at(type), mm, 1e-6);
    // The purge line counts (as Custom), the final retraction subtracts.
    EXPECT_NEAR(s.filament_mm_by_type.at("Custom"), 8.0, 1e-9);
    EXPECT_GT(s.retractions, 6u);
    const double area = 3.14159265358979323846 * 1.75 * 1.75 / 4;
    EXPECT_NEAR(s.filament_cm3, s.filament_mm * area / 1000, 1e-12);
    EXPECT_NE(w.text.find("; layer_height = 0.2\n"), std::string::npos);
  }
}

TEST(GcodeWriter, HeaderShowsTheReturnedTotals) {
  const auto w = write_and_parse(sample_layers(3, true), GcodeOptions{});
  bool time_seen = false, filament_seen = false;
  for (const std::string& h : w.parsed.header_comments) {
    if (h.rfind(";TIME:", 0) == 0) {
      EXPECT_NEAR(std::stod(h.substr(6)), w.stats.print_time_s, 0.5 + 1e-9);
      time_seen = true;
    }
    if (h.rfind(";Filament used: ", 0) == 0) {
      EXPECT_NEAR(std::stod(h.substr(16)) * 1000, w.stats.filament_mm, 0.01);
      filament_seen = true;
    }
  }
  EXPECT_TRUE(time_seen && filament_seen);
  const std::string* mm = find_comment_value(w.parsed, "filament used [mm]");
  ASSERT_NE(mm, nullptr);
  EXPECT_NEAR(std::stod(*mm), w.stats.filament_mm, 0.006);
  EXPECT_NE(find_comment_value(w.parsed, "estimated printing time (normal mode)"), nullptr);
  EXPECT_GT(w.stats.print_time_s, 10);
}

TEST(GcodeWriter, PlaceholdersAreExpandedAndUnknownOnesRejected) {
  GcodeOptions opt;
  opt.start_template = "M117 {printer_name} L{layer_count} N{nozzle_temp} B{bed_x}x{bed_y} D{filament_diameter}";
  const auto w = write_and_parse(sample_layers(2, false), opt);
  EXPECT_NE(w.text.find("M117 Generic Marlin 220x220 L2 N210 B220x220 D1.75\n"), std::string::npos);
  opt.start_template = "M104 S{nozzle_temp}\nM117 {nozzle_temperature}\n";
  std::ostringstream out;
  try {
    write_gcode(out, sample_layers(1, false), opt);
    FAIL() << "an unknown placeholder must throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadSettings);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("{nozzle_temperature}"), std::string::npos) << msg;
    EXPECT_NE(msg.find("{first_layer_bed_temp}"), std::string::npos) << msg;  // lists the known ones
  }
  opt.start_template = "";
  opt.end_template = "M117 {oops";
  EXPECT_THROW(write_gcode(out, sample_layers(1, false), opt), Error);
}

TEST(GcodeWriter, SkipsDegeneratePathsAndRejectsBadOnes) {
  auto layers = sample_layers(1, false);
  ExtrusionPath dot;
  dot.points = {geo::to_point({50, 50})};
  layers[0].groups[0].paths.push_back(dot);
  LayerToolpaths empty;
  empty.print_z = 0.4;
  layers.push_back(empty);
  const auto w = write_and_parse(layers, GcodeOptions{});
  EXPECT_EQ(w.stats.layers, 1u);
  for (const GcodeMove& m : w.parsed.moves) EXPECT_FALSE(m.to.x == 50 && m.to.y == 50);
  layers[0].groups[0].paths[0].width_mm = 0;
  std::ostringstream out;
  EXPECT_THROW(write_gcode(out, layers, GcodeOptions{}), Error);
  GcodeOptions bad;
  bad.filament_diameter_mm = 0;
  EXPECT_THROW(write_gcode(out, sample_layers(1, false), bad), Error);
}

}  // namespace
}  // namespace curvy

namespace curvy {
namespace {

/// The (P, R) of every M73 line, in order, and the text before each.
struct Progress73 {
  long p = 0, r = 0;
  size_t offset = 0;
};
std::vector<Progress73> m73_lines(const std::string& text) {
  std::vector<Progress73> out;
  for (size_t at = text.find("M73 P"); at != std::string::npos; at = text.find("M73 P", at + 1)) {
    Progress73 m;
    m.offset = at;
    std::sscanf(text.c_str() + at, "M73 P%ld R%ld", &m.p, &m.r);
    out.push_back(m);
  }
  return out;
}

// M73 as PrusaSlicer writes it: P0 with the whole time at the start, one per layer,
// P100 R0 at the end; at each layer P is the share of the estimated time before it
// (re-estimated by reading the text before the line back).
TEST(GcodeWriter, M73ProgressFollowsTheTimeEstimate) {
  std::ostringstream out;
  GcodeOptions opt;
  const GcodeStats stats = write_gcode(out, test::sample_layers(12, true), opt);
  const std::string text = out.str();
  const auto m = m73_lines(text);
  ASSERT_EQ(m.size(), 12u + 2);
  EXPECT_EQ(m.front().p, 0);
  EXPECT_NEAR(double(m.front().r), stats.print_time_s / 60, 1.0);
  EXPECT_EQ(m.back().p, 100);
  EXPECT_EQ(m.back().r, 0);
  for (size_t i = 1; i < m.size(); ++i) {
    EXPECT_GE(m[i].p, m[i - 1].p);
    EXPECT_LE(m[i].r, m[i - 1].r);
  }
  for (size_t i = 1; i + 1 < m.size(); ++i) {
    const ParsedGcode before = parse_gcode_text(text.substr(0, m[i].offset));
    const double done = stats_from_parsed(before, opt.filament_diameter_mm, opt.filament_density_g_cm3,
                                          {opt.max_accel_mm_s2, opt.max_jerk_mm_s})
                            .print_time_s;
    EXPECT_NEAR(double(m[i].p), 100 * done / stats.print_time_s, 1.5) << "layer " << i - 1;
    EXPECT_NEAR(double(m[i].r), (stats.print_time_s - done) / 60, 1.0) << "layer " << i - 1;
  }
  // Progress lines change nothing the reader measures.
  const GcodeStats back = stats_from_parsed(parse_gcode_text(text), opt.filament_diameter_mm,
                                            opt.filament_density_g_cm3, {opt.max_accel_mm_s2, opt.max_jerk_mm_s});
  EXPECT_NEAR(back.print_time_s, stats.print_time_s, 1e-6 * stats.print_time_s);
}

// The machine limits from the printer settings, before the start template, unless turned
// off; never M203, which viewers of foreign G-code read in mm/min.
TEST(GcodeWriter, MachineLimitsFromThePrinterSettings) {
  GcodeOptions opt;
  EXPECT_TRUE(opt.emit_limits);
  opt.emit_limits = false;
  opt.start_template = "G28 ; start\n";
  std::ostringstream off;
  write_gcode(off, test::sample_layers(2, false), opt);
  for (const char* code : {"M201", "M203", "M204", "M205"}) EXPECT_EQ(off.str().find(code), std::string::npos);
  opt.emit_limits = true;
  opt.max_accel_mm_s2 = 1500;
  opt.max_feedrate_mm_s = 250;
  opt.max_jerk_mm_s = 9;
  opt.z_speed_mm_s = 12;
  std::ostringstream on;
  write_gcode(on, test::sample_layers(2, false), opt);
  const std::string t = on.str();
  auto value = [&](const std::string& code, char letter) {
    const size_t at = t.find("\n" + code + " ");
    EXPECT_NE(at, std::string::npos) << code;
    if (at == std::string::npos) return -1.0;
    const std::string l = t.substr(at + 1, t.find('\n', at + 1) - at - 1);
    const size_t w = l.find(std::string(" ") + letter);
    return w == std::string::npos ? -1.0 : std::atof(l.c_str() + w + 2);
  };
  EXPECT_EQ(value("M201", 'X'), 1500);
  EXPECT_EQ(value("M201", 'Y'), 1500);
  EXPECT_EQ(t.find("M203"), std::string::npos);
  EXPECT_EQ(value("M204", 'P'), 1500);
  EXPECT_EQ(value("M204", 'R'), 1500);
  EXPECT_EQ(value("M204", 'T'), 1500);
  EXPECT_EQ(value("M205", 'X'), 9);
  EXPECT_LT(t.find("\nM201 "), t.find("G28 ; start"));
}

}  // namespace
// The stream writer sends the text in pieces, the string writer builds it whole:
// the same bytes and the same totals.
TEST(GcodeWriter, StreamAndStringGiveTheSameText) {
  const auto layers = sample_layers(5, true);
  const LayerSource source = [&](size_t i) { return LayerView{&layers[i], nullptr}; };
  GcodeOptions opt;
  opt.emit_limits = true;
  std::ostringstream out;
  const GcodeStats a = write_gcode(out, layers.size(), source, opt, {{"layer_height", "0.2"}});
  std::string text;
  const GcodeStats b = write_gcode(text, layers.size(), source, opt, {{"layer_height", "0.2"}});
  EXPECT_EQ(out.str(), text);
  EXPECT_EQ(a.print_time_s, b.print_time_s);
  EXPECT_EQ(a.filament_mm, b.filament_mm);
  EXPECT_NE(text.find("M73 P100 R0"), std::string::npos);
}

// The totals of moves fed a piece at a time are those of all the moves at once,
// to the last bit, wherever the pieces are cut: the estimator's chains are kept whole.
TEST(GcodeStats, MovesInPiecesGiveTheSameTotalsAsAllAtOnce) {
  const auto w = write_and_parse(sample_layers(12, true), GcodeOptions{});
  std::vector<CompactMove> moves;
  std::vector<std::string> names{std::string()};
  for (const GcodeMove& m : w.parsed.moves) {
    auto at = std::find(names.begin(), names.end(), m.type);
    if (at == names.end()) at = names.insert(names.end(), m.type);
    moves.push_back({m.from, m.to, m.e, m.feed_mm_s, std::uint32_t(at - names.begin())});
  }
  ASSERT_GT(moves.size(), 150u);
  const KinematicLimits lim{};
  const GcodeStats whole = stats_from_moves(w.parsed.moves, 12, 1.75, 1.24, lim);
  for (size_t piece : {size_t(1), size_t(7), size_t(64), moves.size()}) {
    CompactMoveStats acc(1.75, 1.24, lim);
    for (size_t a = 0; a < moves.size(); a += piece) acc.add(moves.data() + a, std::min(piece, moves.size() - a));
    const GcodeStats s = acc.finish(names, 12);
    EXPECT_EQ(s.print_time_s, whole.print_time_s) << piece;
    EXPECT_EQ(s.filament_mm, whole.filament_mm) << piece;
    EXPECT_EQ(s.travel_mm, whole.travel_mm) << piece;
    EXPECT_EQ(s.retractions, whole.retractions) << piece;
    EXPECT_EQ(s.time_s_by_type, whole.time_s_by_type) << piece;
    EXPECT_EQ(s.extrusion_mm_by_type, whole.extrusion_mm_by_type) << piece;
  }
}

}  // namespace curvy
