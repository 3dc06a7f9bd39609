// curvy inject: another slicer's G-code gets Curvy's supports and keeps everything else.
// Checked by meaning: their moves parse back the same, the inserted blocks strip off to
// their file, the support sits on their layers at their Z, and the figures match those
// of `curvy slice` on the same model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>

#include "curvy/analysis/support_analysis.hpp"
#include "curvy/core/error.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/inject/inject.hpp"
#include "curvy/inject/replace.hpp"
#include "curvy/inject/totals.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/settings/profiles.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace curvy;

namespace {

std::string fixture(const std::string& name) {
  return test::read_file(fs::path(CURVY_INJECT_TEST_DATA) / name);
}

/// Settings as the CLI makes them: their config first, then `overrides`.
Settings settings_for(const TheirGcode& g, std::vector<std::string> overrides = {}) {
  SettingsSources src;
  src.overrides = their_settings(g);
  src.overrides.push_back("quality.source=uniform");
  src.overrides.insert(src.overrides.end(), overrides.begin(), overrides.end());
  return load_settings(src);
}

struct Injected {
  std::string theirs, out;
  InjectReport report;
};

Injected inject(const std::string& text, std::vector<std::string> overrides = {}) {
  Injected r;
  r.theirs = text;
  const TheirGcode g = read_their_gcode(text, "theirs.gcode");
  r.report = inject_support(g, settings_for(g, overrides), {}, r.out);
  return r;
}

/// The lines inject may rewrite: totals and progress.
bool totals_line(std::string_view l) {
  for (const char* p : {"M73 ", ";TIME:", ";TIME_ELAPSED:", ";Filament used:", "; filament used [",
                        "; total filament used [g]", "; estimated printing time ("})
    if (l.substr(0, std::strlen(p)) == p) return true;
  return false;
}
std::string without_totals(std::string_view text) {
  std::string out;
  std::istringstream in{std::string(text)};
  for (std::string l; std::getline(in, l);)
    if (!totals_line(l)) out += l + "\n";
  return out;
}

bool is_support(const GcodeMove& m) { return m.type == "Support material" || m.type == "Support material interface"; }

/// Every check that holds for any injected file.
void expect_spliced_cleanly(const Injected& r) {
  ASSERT_GT(r.report.support_layers, 0u);
  // 1. Strip the blocks: their file again, apart from the totals lines.
  EXPECT_EQ(without_totals(strip_injected(r.out)), without_totals(r.theirs));
  // 2. Their moves are the same moves: same start, end, filament (so the position, Z and the
  //    E register are restored after every block), same feed.
  const ParsedGcode a = parse_gcode_text(r.theirs), b = parse_gcode_text(r.out);
  std::vector<const GcodeMove*> theirs, ours;
  for (const auto& m : a.moves) theirs.push_back(&m);
  double support_e = 0;
  size_t support_moves = 0;
  for (const auto& m : b.moves) {
    if (is_support(m)) {
      if (m.extrudes() && m.xy_length() > 0) support_e += m.e, ++support_moves;
      // 3. Support is printed at its layer's Z.
      if (m.extrudes() && m.layer >= 0 && size_t(m.layer) < b.layer_z.size()) {
        EXPECT_NEAR(m.to.z, b.layer_z[size_t(m.layer)], 1e-6) << "line " << m.line;
      }
      continue;
    }
    ours.push_back(&m);
  }
  // The blocks' travels and retractions are typed as support too (after the feature
  // comment), so what is left is exactly their moves.
  ASSERT_EQ(ours.size(), theirs.size());
  for (size_t i = 0; i < theirs.size(); ++i) {
    const GcodeMove &p = *theirs[i], &q = *ours[i];
    ASSERT_NEAR(p.from.x, q.from.x, 1e-9) << "their line " << p.line << ", ours " << q.line;
    ASSERT_NEAR(p.from.y, q.from.y, 1e-9) << "their line " << p.line << ", ours " << q.line;
    ASSERT_NEAR(p.from.z, q.from.z, 1e-9) << "their line " << p.line << ", ours " << q.line;
    ASSERT_NEAR(p.e, q.e, 1e-9) << "their line " << p.line << ", ours " << q.line;
    ASSERT_EQ(p.feed_mm_s, q.feed_mm_s) << "their line " << p.line << ", ours " << q.line;
    ASSERT_EQ(p.type, q.type) << "their line " << p.line << ", ours " << q.line;
  }
  EXPECT_GT(support_moves, 0u);
  EXPECT_NEAR(support_e, r.report.support_filament_mm, 1e-3 * (1 + support_e));
  EXPECT_EQ(b.layer_z.size(), a.layer_z.size());
  // 4. No support where their object is printed (the outline holds every wall).
  EXPECT_LT(analyze_gcode_text(r.out).total.inside_object_mm, 0.5);
}

double comment_number(const std::string& text, const std::string& prefix) {
  const size_t p = text.find("\n" + prefix);
  if (p == std::string::npos) return NAN;
  return std::strtod(text.c_str() + p + 1 + prefix.size(), nullptr);
}

/// Our own G-code without support, as "their" file, and `curvy slice` with support.
struct OwnPair {
  std::string without, with;
};
OwnPair own_gcode(const fs::path& model, std::vector<std::string> extra = {}) {
  const fs::path dir = test::temp_dir("inject-own");
  SettingsSources src;
  src.overrides = {"quality.source=uniform", "support.mode=none"};
  src.overrides.insert(src.overrides.end(), extra.begin(), extra.end());
  Settings s = load_settings(src);
  run_slice_job(model, s, dir / "off.gcode");
  s.support.mode = SupportMode::Curvy;
  run_slice_job(model, s, dir / "on.gcode");
  return {test::read_file(dir / "off.gcode"), test::read_file(dir / "on.gcode")};
}

fs::path t_shape_stl() {
  static const fs::path p = [] {
    const fs::path f = test::temp_dir("inject-t") / "t.stl";
    write_stl(test::make_t_shape(), f);
    return f;
  }();
  return p;
}

}  // namespace

TEST(TheirGcode, PrusaSlicerLayersOutlinesAndState) {
  const TheirGcode g = read_their_gcode(fixture("prusa_u_off.gcode"), "prusa_u_off.gcode");
  EXPECT_EQ(g.slicer, TheirSlicer::PrusaSlicer);
  size_t markers = 0;
  for (size_t i = 0; i < g.line_count(); ++i) markers += g.line(i) == ";LAYER_CHANGE";
  ASSERT_EQ(g.layers.size(), markers);
  // The outline holds every extrusion of the layer's object (the external perimeter is its edge).
  const ParsedGcode p = parse_gcode_text(g.text);
  for (const GcodeMove& m : p.moves) {
    if (!m.extrudes() || m.layer < 0) continue;
    const geo::ExPolygons grown = geo::offset_ex(g.layers[size_t(m.layer)].outline, 0.05);
    EXPECT_TRUE(geo::contains(grown, geo::to_point({m.to.x, m.to.y}))) << "line " << m.line;
  }
  for (const TheirLayer& l : g.layers) {
    EXPECT_FALSE(l.outline.empty()) << "layer " << l.index;
    EXPECT_GT(l.height_mm, 0);
    // The insertion point is a feature comment or an extrusion, after the layer change.
    const std::string_view at = g.line(l.insert_line);
    EXPECT_TRUE(at.substr(0, 6) == ";TYPE:" || at.substr(0, 2) == "G1") << at;
    EXPECT_TRUE(l.state.absolute_e);
  }
}

TEST(TheirGcode, OutlineMatchesOurSlice) {
  // Our own G-code of the T shape: the outline rebuilt from its external perimeters
  // is the slice it was printed from, within the simplification of the loops.
  const OwnPair own = own_gcode(t_shape_stl());
  const TheirGcode g = read_their_gcode(own.without, "own.gcode");
  EXPECT_EQ(g.slicer, TheirSlicer::Curvy);
  SliceJobResult jr;
  Settings s = settings_for(g);
  const TriangleMesh placed = load_placed_mesh(t_shape_stl(), s, jr);
  const SliceResult sr = slice_mesh(placed, slice_options(s));
  ASSERT_EQ(sr.layers.size(), g.layers.size());
  for (size_t i = 0; i < g.layers.size(); ++i) {
    const double a = geo::area_mm2(sr.layers[i].regions);
    const double x = geo::area_mm2(geo::difference_ex(sr.layers[i].regions, g.layers[i].outline)) +
                     geo::area_mm2(geo::difference_ex(g.layers[i].outline, sr.layers[i].regions));
    EXPECT_LT(x, 0.03 * a) << "layer " << i;
    EXPECT_NEAR(g.layers[i].print_z, sr.layers[i].print_z, 1e-6);
  }
}

TEST(TheirGcode, PeerOutlinesMatchOurSlice) {
  // PrusaSlicer's (overhang perimeters, Arachne) and CuraEngine's outlines of the U, which
  // both centre on the bed as we do: the slice of the same mesh, layer by layer, within a
  // tenth of a square millimetre per millimetre of outline (the beads' rounding).
  for (const char* file : {"prusa_u_off.gcode", "cura_u_off.gcode"}) {
    const TheirGcode g = read_their_gcode(fixture(file), file);
    SliceJobResult jr;
    const Settings s = settings_for(g);
    const TriangleMesh placed = load_placed_mesh(test::shared_models_dir() / "u_overhang.obj", s, jr);
    const SliceResult sr = slice_mesh(placed, slice_options(s));
    ASSERT_EQ(sr.layers.size(), g.layers.size()) << file;
    for (size_t i = 0; i < g.layers.size(); ++i) {
      const auto& ours = sr.layers[i].regions;
      const double x = geo::area_mm2(geo::difference_ex(ours, g.layers[i].outline)) +
                       geo::area_mm2(geo::difference_ex(g.layers[i].outline, ours));
      EXPECT_LT(x, 0.1 * geo::length_mm(geo::to_paths(ours).front(), true) + 0.5) << file << " layer " << i;
    }
  }
}

TEST(Inject, PrusaSlicerStripsBackAndKeepsTheirMoves) {
  const Injected r = inject(fixture("prusa_u_off.gcode"));
  expect_spliced_cleanly(r);
  // Totals: their filament plus ours.
  const double before = comment_number(r.theirs, "; filament used [mm] = ");
  const double after = comment_number(r.out, "; filament used [mm] = ");
  EXPECT_NEAR(after, before + r.report.support_filament_mm, 0.011);
  EXPECT_NE(r.out.find(";TYPE:Support material"), std::string::npos);
}

TEST(Inject, CuraStripsBackAndKeepsTheirMoves) {
  const Injected r = inject(fixture("cura_u_off.gcode"));
  EXPECT_EQ(r.report.slicer, TheirSlicer::Cura);
  expect_spliced_cleanly(r);
  EXPECT_NE(r.out.find(";TYPE:SUPPORT\n"), std::string::npos);
  EXPECT_NEAR(comment_number(r.out, ";TIME:"), comment_number(r.theirs, ";TIME:") + std::round(r.report.support_time_s),
              0.5);
  // TIME_ELAPSED grows by the support printed before it, and stays increasing.
  double last = -1;
  for (size_t p = r.out.find(";TIME_ELAPSED:"); p != std::string::npos; p = r.out.find(";TIME_ELAPSED:", p + 1)) {
    const double t = std::strtod(r.out.c_str() + p + 14, nullptr);
    EXPECT_GE(t, last);
    last = t;
  }
}

TEST(Inject, OwnGcodeRelativeEZHopAndFirmwareRetraction) {
  // Relative E and z-hop from our own writer, with the retractions turned into G10 / G11.
  OwnPair own = own_gcode(t_shape_stl(), {"print.z_hop=0.4", "print.relative_e=true"});
  const Injected plain = inject(own.without);
  expect_spliced_cleanly(plain);
  // M73 progress: still from 0 to 100, never backwards, the minutes left include the support.
  {
    const std::regex m73("\nM73 P([0-9]+) R([0-9]+)");
    std::vector<std::pair<int, int>> pr;
    for (auto it = std::sregex_iterator(plain.out.begin(), plain.out.end(), m73); it != std::sregex_iterator(); ++it)
      pr.emplace_back(std::stoi((*it)[1]), std::stoi((*it)[2]));
    ASSERT_GT(pr.size(), 2u);
    EXPECT_EQ(pr.front().first, 0);
    EXPECT_EQ(pr.back(), std::make_pair(100, 0));
    for (size_t i = 1; i < pr.size(); ++i) EXPECT_GE(pr[i].first, pr[i - 1].first);
    const double theirs_s = comment_number(own.without, ";TIME:");
    EXPECT_NEAR(pr.front().second, (theirs_s + plain.report.support_time_s) / 60, 1.0);
  }
  const std::string fw = std::regex_replace(
      std::regex_replace(own.without, std::regex("\nG1 E-0\\.80* F2100\n"), "\nG10\nG1 F2100\n"),
      std::regex("\nG1 E0\\.80* F2100\n"), "\nG11\nG1 F2100\n");
  ASSERT_TRUE(fw != own.without) << "no retraction to replace";
  const Injected r = inject(fw);
  expect_spliced_cleanly(r);
  // Our blocks retract the same way, and never with E moves.
  const std::string blocks = r.out.substr(r.out.find(kInjectBegin));
  EXPECT_NE(blocks.find("\nG10\n"), std::string::npos);
  EXPECT_EQ(std::regex_search(r.out, std::regex("\nG1 E-[0-9.]+ F[0-9]+\n")), false);
}

TEST(Inject, OrcaStyleCommentsAndArcs) {
  // PrusaSlicer's file with OrcaSlicer's / Bambu Studio's comments (; CHANGE_LAYER,
  // ; Z_HEIGHT:, ; FEATURE:) and one infill move turned into a G2 arc: read the same, and
  // the support is written as Orca names it.
  std::string t = fixture("prusa_u_off.gcode");
  t = std::regex_replace(t, std::regex("^; generated by PrusaSlicer"), "; generated by OrcaSlicer");
  t = std::regex_replace(t, std::regex("\n;LAYER_CHANGE\n;Z:"), "\n; CHANGE_LAYER\n; Z_HEIGHT: ");
  t = std::regex_replace(t, std::regex("\n;HEIGHT:"), "\n; LAYER_HEIGHT: ");
  t = std::regex_replace(t, std::regex("\n;TYPE:External perimeter\n"), "\n; FEATURE: Outer wall\n");
  t = std::regex_replace(t, std::regex("\n;TYPE:Overhang perimeter\n"), "\n; FEATURE: Overhang wall\n");
  t = std::regex_replace(t, std::regex("\n;TYPE:Perimeter\n"), "\n; FEATURE: Inner wall\n");
  t = std::regex_replace(t, std::regex("\n;TYPE:Solid infill\n"), "\n; FEATURE: Internal solid infill\n");
  t = std::regex_replace(t, std::regex("\n;TYPE:Bridge infill\n"), "\n; FEATURE: Bridge\n");
  // A short move of the first solid infill (under 1 mm) turned into a half circle G2 with I/J.
  {
    std::istringstream in(t);
    std::string out, l, prev;
    bool in_fill = false, done = false;
    const std::regex move("G1 X([0-9.]+) Y([0-9.]+) E([0-9.]+)");
    std::smatch a, b;
    while (std::getline(in, l)) {
      if (l == "; FEATURE: Internal solid infill") in_fill = true;
      if (!done && in_fill && std::regex_match(prev, a, move) && std::regex_match(l, b, move)) {
        const double x0 = std::stod(a[1]), y0 = std::stod(a[2]), x1 = std::stod(b[1]), y1 = std::stod(b[2]);
        if (std::hypot(x1 - x0, y1 - y0) < 1.0) {
          char arc[160];
          std::snprintf(arc, sizeof arc, "G2 X%s Y%s I%.4f J%.4f E%s", b[1].str().c_str(), b[2].str().c_str(),
                        (x1 - x0) / 2, (y1 - y0) / 2, b[3].str().c_str());
          l = arc;
          done = true;
        }
      }
      out += l + "\n";
      prev = l;
    }
    ASSERT_TRUE(done) << "no short infill move to turn into an arc";
    t = out;
  }
  const Injected r = inject(t);
  EXPECT_EQ(r.report.slicer, TheirSlicer::OrcaSlicer);
  expect_spliced_cleanly(r);
  EXPECT_NE(r.out.find("\n; FEATURE: Support\n"), std::string::npos);
  EXPECT_NE(r.out.find("\nG2 X"), std::string::npos);
}

TEST(Inject, WithinFivePercentOfCurvySlice) {
  // The same model, the same settings: inject on our own support-free G-code against
  // `curvy slice` with support. The layers and outlines are the same, so the support is.
  const OwnPair own = own_gcode(t_shape_stl());
  const Injected r = inject(own.without);
  expect_spliced_cleanly(r);
  const SupportAnalysis a = analyze_gcode_text(r.out), b = analyze_gcode_text(own.with);
  ASSERT_GT(b.support_layers, 0u);
  EXPECT_NEAR(double(a.support_layers), double(b.support_layers), 0.05 * double(b.support_layers) + 1);
  EXPECT_NEAR(a.total.support_filament_mm, b.total.support_filament_mm, 0.05 * b.total.support_filament_mm);
  EXPECT_NEAR(double(a.total.support_paths), double(b.total.support_paths), 0.05 * double(b.total.support_paths) + 2);
  EXPECT_NEAR(a.total.inside_object_mm, b.total.inside_object_mm, 0.05 * b.total.support_length_mm + 1);
}

TEST(Inject, QualityFileAndModelGiveTheDensity) {
  // Q = 1 everywhere from a quality file in bed coordinates asks for the narrowest pitch
  // (d_min), so more support than Q uniform 0; a model's saliency (Q between) lies between.
  const std::string theirs = fixture("prusa_u_off.gcode");
  const TheirGcode g = read_their_gcode(theirs, "prusa_u_off.gcode");
  const Settings s = settings_for(g);
  SliceJobResult jr;
  TriangleMesh placed = load_placed_mesh(test::shared_models_dir() / "u_overhang.obj", s, jr);
  placed.quality.assign(placed.vertices.size(), 1.0f);
  const fs::path dir = test::temp_dir("inject-q");
  write_ply(placed, dir / "q1.ply");
  std::string o0, o1, os;
  const InjectReport r0 = inject_support(g, s, {}, o0);
  const InjectReport r1 = inject_support(g, s, {dir / "q1.ply", {}}, o1);
  const InjectReport rs = inject_support(g, s, {{}, test::shared_models_dir() / "u_overhang.obj"}, os);
  EXPECT_EQ(r0.quality_source, "uniform");
  EXPECT_EQ(r1.quality_source.rfind("file ", 0), 0u) << r1.quality_source;
  EXPECT_TRUE(r1.messages.empty()) << r1.messages.front();  // bed coordinates: not moved
  EXPECT_EQ(rs.quality_source.rfind("saliency of ", 0), 0u) << rs.quality_source;
  ASSERT_FALSE(rs.messages.empty());  // the model file is not on the bed: moved onto the print
  EXPECT_NE(rs.messages.front().find("moved"), std::string::npos) << rs.messages.front();
  EXPECT_GT(r1.support_filament_mm, 1.3 * r0.support_filament_mm);
  EXPECT_GE(rs.support_filament_mm, r0.support_filament_mm);
  EXPECT_LE(rs.support_filament_mm, r1.support_filament_mm);
}

TEST(Inject, ReplaceTakesTheirSupportOutAndKeepsTheirObject) {
  // PrusaSlicer's and CuraEngine's U with their own supports: --replace takes them out and
  // puts ours in; their object's moves are the same moves (positions, filament, feed).
  for (const char* file : {"prusa_u.gcode", "cura_u.gcode"}) {
    const std::string theirs =
        test::read_file(fs::path(CURVY_INJECT_TEST_DATA) / ".." / ".." / "analysis" / "data" / file);
    ASSERT_FALSE(theirs.empty()) << file;
    const RemovedSupport rs = remove_their_support(theirs, file);
    EXPECT_GT(rs.sections, 0u) << file;
    const TheirGcode g = read_their_gcode(rs.text, file);  // would throw if support were left
    std::string out;
    const InjectReport rep = inject_support(g, settings_for(g), {}, out);
    EXPECT_GT(rep.support_layers, 0u) << file;
    // Stripped of every marked block, no support extrudes any more.
    for (const GcodeMove& m : parse_gcode_text(strip_injected(out)).moves)
      ASSERT_FALSE(m.extrudes() && m.xy_length() > 0 && is_support(m)) << file << " line " << m.line;
    const ParsedGcode a = parse_gcode_text(theirs), b = parse_gcode_text(out);
    std::vector<const GcodeMove*> p, q;
    for (const auto& m : a.moves)
      if (!is_support(m) && m.extrudes() && m.xy_length() > 0) p.push_back(&m);
    for (const auto& m : b.moves)
      if (!is_support(m) && m.extrudes() && m.xy_length() > 0) q.push_back(&m);
    ASSERT_EQ(p.size(), q.size()) << file;
    for (size_t i = 0; i < p.size(); ++i) {
      ASSERT_NEAR(p[i]->from.x, q[i]->from.x, 1e-9) << file << " their line " << p[i]->line;
      ASSERT_NEAR(p[i]->from.y, q[i]->from.y, 1e-9) << file << " their line " << p[i]->line;
      ASSERT_NEAR(p[i]->from.z, q[i]->from.z, 1e-9) << file << " their line " << p[i]->line;
      ASSERT_NEAR(p[i]->e, q[i]->e, 1e-9) << file << " their line " << p[i]->line;
      ASSERT_EQ(p[i]->feed_mm_s, q[i]->feed_mm_s) << file << " their line " << p[i]->line;
    }
    EXPECT_LT(analyze_gcode_text(out).total.inside_object_mm, 0.5) << file;
    // The same support as on the file sliced without supports (their support-only layers,
    // emptied, are no object layers).
    const Injected off = inject(fixture(std::string(file).starts_with("prusa") ? "prusa_u_off.gcode" : "cura_u_off.gcode"));
    EXPECT_NEAR(rep.support_filament_mm, off.report.support_filament_mm, 0.05 * off.report.support_filament_mm) << file;
  }
}

TEST(InjectErrors, NotGcode) {
  EXPECT_THROW(
      {
        try {
          read_their_gcode("solid box\n facet normal 0 0 1\n", "box.stl");
        } catch (const Error& e) {
          EXPECT_EQ(e.kind(), ErrorKind::BadInput);
          EXPECT_NE(std::string(e.what()).find("not G-code"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
}

TEST(InjectErrors, NoLayerMarkers) {
  std::string t = fixture("prusa_u_off.gcode");
  t = std::regex_replace(t, std::regex(";LAYER_CHANGE\n"), "");
  try {
    read_their_gcode(t, "nomarkers.gcode");
    FAIL() << "accepted a file without layer comments";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no layer comments"), std::string::npos) << e.what();
  }
}

TEST(InjectErrors, TheirSupportsPresent) {
  const std::string t = test::read_file(fs::path(CURVY_INJECT_TEST_DATA) / ".." / ".." / "analysis" / "data" /
                                        "prusa_u.gcode");
  ASSERT_FALSE(t.empty());
  try {
    read_their_gcode(t, "prusa_u.gcode");
    FAIL() << "accepted a file with supports";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already has supports"), std::string::npos) << e.what();
  }
}

TEST(InjectErrors, OutlineThatDoesNotClose) {
  const std::string t =
      "; generated by PrusaSlicer 2.5.0\nG21\nG90\nM83\n;LAYER_CHANGE\n;Z:0.2\n;HEIGHT:0.2\nG1 Z0.2 F600\n"
      "G1 X10 Y10 F6000\n;TYPE:External perimeter\n;WIDTH:0.45\nG1 X30 Y10 E1 F1200\nG1 X30 Y30 E1\n"
      "G1 X10 Y30 E1\n;TYPE:Solid infill\nG1 X12 Y12 E0.2\n";
  try {
    read_their_gcode(t, "open.gcode");
    FAIL() << "accepted an open outline";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not close"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("layer 0"), std::string::npos) << e.what();
  }
}

TEST(InjectErrors, CoordinatesBeyondAnyBed) {
  const std::string t =
      "; generated by PrusaSlicer 2.5.0\nM83\n;LAYER_CHANGE\n;Z:0.2\n;HEIGHT:0.2\nG1 Z0.2 F600\nG1 X10 Y10\n"
      ";TYPE:External perimeter\nG1 X100000000000 Y10 E1\nG1 X10 Y10 E1\n";
  try {
    read_their_gcode(t, "huge.gcode");
    FAIL() << "accepted a move 100,000 km away";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.gcode:9"), std::string::npos) << e.what();
  }
}

TEST(InjectCli, BadInputExitsOneAndLeavesNoOutput) {
  const fs::path dir = test::temp_dir("inject-cli");
  const fs::path stl = dir / "box.stl", out = dir / "out.gcode";
  write_stl(test::make_box(10, 10, 5), stl);
  const std::string supported =
      (fs::path(CURVY_INJECT_TEST_DATA) / ".." / ".." / "analysis" / "data" / "prusa_u.gcode").string();
  for (const std::string& in : {stl.string(), supported}) {
    const test::CliResult r = test::run_cli("inject '" + in + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("curvy: error:"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out)) << in;
  }
  const test::CliResult ok = test::run_cli("inject '" + (fs::path(CURVY_INJECT_TEST_DATA) / "prusa_u_off.gcode").string() +
                                           "' -o '" + out.string() + "' --set quality.source=uniform");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(out));
}

TEST(InjectTotals, PrusaDurations) {
  EXPECT_EQ(prusa_duration(206), "3m 26s");
  EXPECT_EQ(prusa_duration(3 * 3600 + 5), "3h 0m 5s");
  EXPECT_EQ(prusa_duration(86400 + 61), "1d 0h 1m 1s");
  EXPECT_DOUBLE_EQ(parse_prusa_duration("1d 2h 3m 4s"), 86400 + 2 * 3600 + 3 * 60 + 4);
  EXPECT_LT(parse_prusa_duration("soon"), 0);
}
