// The curvy pattern over every shared model, end to end: slice with
// support.mode=curvy, read the G-code back and check what the support moves
// mean (where support is, where it is not, that it stacks where lines are
// carried over), with every G-code invariant of the end-to-end tests. And the
// joining on real layers: connectors cross nothing, Global leaves no more paths
// than the paper's walk.
//
// Runtime (< 60 s for all curvy tests on 2 cores): 0.3 mm layers, the suite's
// scales times 0.6 (u_overhang, 10 mm, kept at 1), and Q uniform 0
// (quality.source=uniform: no saliency; density is test_curvy_density.cpp's job).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "../integration/gcode_invariants.hpp"
#include "curvy/analysis/support_analysis.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/support/support_regions.hpp"
#include "curvy/toolpath/zigzag.hpp"
#include "curvy_test_util.hpp"
#include "test_support.hpp"

using namespace curvy;
using namespace curvy::curvy_test;

namespace {

Settings curvy_settings(const curvy::test::ModelCase& mc) {
  Settings s;
  s.model.scale = mc.scale * (mc.file == "u_overhang.obj" ? 1.0 : 0.6);
  s.model.up = mc.up == UpAxis::Y ? ModelUp::Y : ModelUp::Z;
  s.print.skirt_loops = 1;
  s.print.layer_height = 0.3;
  s.print.first_layer_height = 0.3;
  s.support.mode = SupportMode::Curvy;
  s.quality.source = QualitySourceKind::Uniform;
  s.quality.uniform_value = 0.0;
  return s;
}

// Issue 17's settings: the model at its own scale, 0.2 mm layers, d_max 2, no interface,
// uniform Q = 0 (curvy_settings otherwise).
Settings issue17_settings(const curvy::test::ModelCase& mc) {
  Settings s = curvy_settings(mc);
  s.model.scale = mc.scale;
  s.print.layer_height = 0.2;
  s.print.first_layer_height = 0.2;
  s.support.d_max = 2.0;
  s.support.interface_layers = 0;
  return s;
}

struct CurvyRun {
  Settings settings;
  SliceJobResult result;
  ParsedGcode gcode;
  std::vector<SliceLayer> layers;  ///< the object's slices, re-computed independently
  SupportResult support;           ///< S, C, E per layer, re-computed from them
};

CurvyRun run_curvy(const curvy::test::ModelCase& mc) {
  CurvyRun r;
  r.settings = curvy_settings(mc);
  const auto dir = curvy::test::temp_dir("curvy-e2e");
  SliceJobOptions job;  // every layer's streamlines and connectors, for the stacking check
  for (size_t i = 0; i < 4000; ++i) job.debug_layers.push_back(i);
  r.result = run_slice_job(mc.path(), r.settings, dir / "out.gcode", {}, job);
  r.gcode = parse_gcode_file(dir / "out.gcode");
  std::filesystem::remove_all(dir);
  SliceJobResult tmp;
  const TriangleMesh mesh = load_placed_mesh(mc.path(), r.settings, tmp);
  r.layers = slice_mesh(mesh, slice_options(r.settings)).layers;
  r.support = generate_support_regions(r.layers, support_options(r.settings));
  return r;
}

struct Seg2 {
  Vec2d a, b;
  double width;
};

/// Support extrusions per layer (types Support material / interface), as segments.
std::vector<std::vector<Seg2>> support_segments(const ParsedGcode& g, size_t n, bool base_only) {
  std::vector<std::vector<Seg2>> out(n);
  for (const auto& m : g.moves) {
    if (!curvy::test::is_extrusion(m) || !curvy::test::is_support_type(m.type)) continue;
    if (base_only && m.type != "Support material") continue;
    if (m.layer < 0 || size_t(m.layer) >= n) continue;
    out[size_t(m.layer)].push_back({{m.from.x, m.from.y}, {m.to.x, m.to.y}, m.width_mm});
  }
  return out;
}

}  // namespace

class CurvyModels : public ::testing::TestWithParam<curvy::test::ModelCase> {};

TEST_P(CurvyModels, EndToEnd) {
  const CurvyRun r = run_curvy(GetParam());
  if (r.support.empty()) GTEST_SKIP() << "no support needed";
  const Settings& s = r.settings;
  const size_t n = r.layers.size();
  ASSERT_EQ(r.support.layers.size(), n);
  ASSERT_TRUE(r.result.has_curvy);
  std::vector<geo::ExPolygons> S(n);
  for (size_t i = 0; i < n; ++i) S[i] = r.support.layers[i].S;

  // Every invariant of the end-to-end tests; support moves inside their layer's S (+0.05 mm).
  curvy::test::check_gcode_invariants(r.gcode, r.result, s, r.layers, &S);

  const double w = s.support.width;
  constexpr double kTol = 0.02;  // mm: the writer's 3-decimal coordinates and simplification
  const auto segs = support_segments(r.gcode, n, false);

  // Per support move: outside the object's slice (xy_gap_overhang from it), the
  // bead inside S (a full-width centreline w/2 inside it; the half-width passes
  // along parts too thin for a line, inside S), the bead formula's E per mm.
  size_t moves = 0, in_object = 0, outside_S = 0, bad_e = 0, bad_width = 0;
  std::string first_bad;
  {
    std::vector<geo::ExPolygons> keep_out(n), inner(n), grown(n);
    for (size_t i = 0; i < n; ++i) {
      // The object as printed: islands too thin for a perimeter are not there
      // and support may pass through them (support_regions.hpp, printed_islands).
      keep_out[i] = geo::offset_ex(printed_islands(r.layers[i].regions, support_options(s).min_printed_width_mm),
                                   s.support.xy_gap_overhang - kTol);
      if (S[i].empty()) continue;
      inner[i] = geo::offset_ex(S[i], -w / 2 + kTol);
      grown[i] = geo::offset_ex(S[i], kTol);
    }
    for (const auto& m : r.gcode.moves) {
      if (!curvy::test::is_extrusion(m) || !curvy::test::is_support_type(m.type)) continue;
      ++moves;
      const size_t i = size_t(m.layer);
      const bool full = std::abs(m.width_mm - w) < 1e-3, half = std::abs(m.width_mm - w / 2) < 1e-3;
      if (!full && !half) ++bad_width;
      for (const double t : {0.0, 0.5, 1.0}) {
        const Vec2d p{m.from.x + t * (m.to.x - m.from.x), m.from.y + t * (m.to.y - m.from.y)};
        const geo::Point q = geo::to_point(p);
        if (geo::contains(keep_out[i], q)) {
          if (in_object++ == 0) first_bad = "line " + std::to_string(m.line) + " in the object";
        }
        if (!geo::contains(full ? inner[i] : grown[i], q)) {
          if (outside_S++ == 0 && first_bad.empty()) first_bad = "line " + std::to_string(m.line) + " outside S";
        }
      }
      const double per_mm = filament_per_mm(m.width_mm, r.layers[i].height(), s.printer.filament_diameter) *
                            s.filament.extrusion_multiplier;
      if (m.xy_length() > 0.05 && std::abs(m.e / m.xy_length() - per_mm) > 0.02 * per_mm + 0.0005 / m.xy_length()) ++bad_e;
    }
  }
  EXPECT_GT(moves, 0u) << "no support moves";
  EXPECT_EQ(in_object, 0u) << "support samples within xy_gap_overhang of the object's slice of their layer; " << first_bad;
  EXPECT_EQ(outside_S, 0u) << "support beads outside S of their layer; " << first_bad;
  EXPECT_EQ(bad_width, 0u) << "support moves neither the support width nor half of it";
  EXPECT_EQ(bad_e, 0u) << "support moves whose E per mm is not the bead formula's";

  // Support where the zigzag has support: every island of S^i that the
  // baseline zigzag prints on gets curvy support extrusion too.
  const ZigzagOptions zo = zigzag_options(s);
  size_t islands = 0, missing = 0;
  std::string first_missing;
  for (size_t i = 0; i < n; ++i) {
    if (S[i].empty()) continue;
    for (const PathGroup& g : zigzag_support_layer(r.support.layers[i], zo)) {
      if (g.paths.empty()) continue;
      ++islands;
      const auto area = geo::offset_ex(g.travel_area, kTol);
      bool found = false;
      for (const auto& sg : segs[i])
        if (geo::contains(area, geo::to_point((sg.a + sg.b) * 0.5))) { found = true; break; }
      if (!found && missing++ == 0) {
        std::ostringstream os;
        os << "layer " << i << ", island of " << geo::area_mm2(g.travel_area) << " mm^2";
        first_missing = os.str();
      }
    }
  }
  EXPECT_GT(islands, 0u);
  EXPECT_EQ(missing, 0u) << missing << " of " << islands << " zigzag islands without curvy support; first: " << first_missing;

  // Carried-over lines stack: for a layer i with C^i ≠ ∅, layer i+1's support
  // paths inside C^i shrunk by a line width lie over layer i's support: at
  // least 95% of their length within one line width of a layer-i support path
  // (layers where that length is under 5 mm are not judged). Layer i+1's
  // connectors are left out: the paper joins the lines afresh on every layer
  // ("we do not carry over the connecting paths", Sec. 3.4.3), so a connector
  // is a short bridge between two line ends, not something carried; and so are its
  // teeth (gap_teeth.hpp), a V out over the gap below to where the object needs support.
  std::vector<const CurvyLayerDebug*> dbg(n, nullptr);
  for (const auto& d : r.result.curvy_debug)
    if (d.index < n) dbg[d.index] = &d;
  const auto base = support_segments(r.gcode, n, true);
  // The connectors and teeth are those of the joining, before the printed paths are
  // smoothed (Laplacian, up to about a line width at a junction): a point of the G-code
  // within this of one is on it.
  constexpr double kOnConnectorMm = 0.3;
  size_t judged = 0, bad_layers = 0;
  double worst = 1;
  size_t worst_layer = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    const auto& C = r.support.layers[i].C;
    if (C.empty() || base[i + 1].empty() || segs[i].empty()) continue;
    const auto Cw = geo::offset_ex(C, -w);
    if (Cw.empty()) continue;
    std::vector<Polyline> below;
    for (const auto& sg : segs[i]) below.push_back({sg.a, sg.b});
    const LineIndex idx(below, 1.0);
    std::vector<Polyline> above;
    for (const auto& sg : base[i + 1]) above.push_back({sg.a, sg.b});
    std::vector<Polyline> cons;
    if (dbg[i + 1]) {
      for (const auto& c : dbg[i + 1]->connectors) cons.push_back(c);
      for (const auto& t : dbg[i + 1]->teeth) cons.push_back(t);
    }
    const LineIndex con_idx(cons, 1.0);
    double len = 0, over = 0;
    for (const auto& piece : to_polylines(geo::intersection_polylines(to_paths(above), Cw)))
      for (size_t k = 1; k < piece.size(); ++k) {
        const Vec2d a = piece[k - 1], b = piece[k];
        const double l = norm(b - a);
        const int m = std::max(1, int(std::ceil(l / 0.1)));
        for (int j = 0; j < m; ++j) {
          const Vec2d q = a + (b - a) * ((j + 0.5) / m);
          if (!cons.empty() && con_idx.nearest(q, kOnConnectorMm) < kOnConnectorMm) continue;  // on a connector
          len += l / m;
          if (idx.nearest(q, w + 1e-6) <= w) over += l / m;
        }
      }
    if (len < 5.0) continue;
    ++judged;
    const double frac = over / len;
    // At least 95%, or at most 2 mm (a line's tip or two) not stacked: the tops
    // of columns hold few lines, and one carried piece shorter than the 0.4 mm
    // a carried piece must have to be printed moves the share by whole percents.
    if (frac < 0.95 && len - over > 2.0) ++bad_layers;
    if (frac < worst) { worst = frac; worst_layer = i; }
  }
  EXPECT_EQ(bad_layers, 0u) << bad_layers << " of " << judged << " layers where less than 95% of the support above C^i"
                            << " lies over support; worst layer " << worst_layer << ": " << 100 * worst << "%";
  RecordProperty("stack_layers_judged", int(judged));

  // The widest gap under the object: what --stats measures over E^i_free on the grid and
  // what `curvy analyze` measures on the G-code's object paths agree (within two cells
  // and the analysis's 0.2 mm pitch; both capped: --stats at d_max + 4 cells).
  SupportAnalysisOptions ao;
  ao.d_max_mm = s.support.d_max;
  // The window from the object layer down to its contact layer: the top gap in whole
  // layers and one more (at 0.3 mm layers that is beyond the default 0.45 mm).
  ao.carry_window_mm = (gap_layers(s.support.z_gap, s.print.layer_height) + 1) * s.print.layer_height + 0.05;
  const double stats_gap = r.result.curvy.total().max_gap_mm, cap = s.support.d_max + 4 * CurvyOptions{}.cell_mm;
  const double g_gap = std::min(analyze_supports(r.gcode, ao).total.widest_gap_mm, cap);
  EXPECT_NEAR(stats_gap, g_gap, 0.6) << "--stats and curvy analyze disagree on the widest gap";
  RecordProperty("widest_gap_stats_um", int(1000 * stats_gap));
  RecordProperty("widest_gap_analyze_um", int(1000 * g_gap));
}

INSTANTIATE_TEST_SUITE_P(Shared, CurvyModels, ::testing::ValuesIn(curvy::test::shared_model_suite()),
                         curvy::test::model_case_name);

// Joining on real layers: the streamlines of sampled support layers of a few
// models (kept by add_curvy_support's debug output) trimmed and joined the way
// the pipeline does; connectors checked as on the synthetic layers, and Global
// leaves no more paths than Paper on every layer.
class CurvyRealLayers : public ::testing::TestWithParam<curvy::test::ModelCase> {};

TEST_P(CurvyRealLayers, ConnectorsAndGlobalVersusPaper) {
  Settings s = curvy_settings(GetParam());
  SliceJobResult tmp;
  const TriangleMesh mesh = load_placed_mesh(GetParam().path(), s, tmp);
  const auto layers = slice_mesh(mesh, slice_options(s)).layers;
  auto toolpaths = generate_object_toolpaths(layers, print_options(s));
  const SupportResult support = generate_support_regions(layers, support_options(s));
  ASSERT_FALSE(support.empty());
  std::vector<size_t> with_s;
  for (size_t i = 0; i < support.layers.size(); ++i)
    if (!support.layers[i].S.empty()) with_s.push_back(i);
  CurvyOptions co = curvy_options(s);
  const size_t samples = 8;
  for (size_t k = 0; k < samples; ++k) co.debug_layers.push_back(with_s[k * with_s.size() / samples]);
  std::vector<CurvyLayerDebug> debug;
  const CurvyReport rep = add_curvy_support(toolpaths, support, mesh, {}, co, {}, &debug);
  ASSERT_FALSE(debug.empty());
  size_t paper_total = 0, global_total = 0, layers_checked = 0;
  for (const auto& d : debug) {
    const auto inner = geo::offset_ex(d.S, -co.print.width_mm / 2);
    const auto& lines = d.printed_lines;  // the pipeline's own lines (trimmed, short ones dropped)
    if (lines.size() < 2) continue;
    ++layers_checked;
    ConnectOptions c = pipeline_connect_options(JoinMethod::Paper);
    c.straight_max_mm = 1.5 * co.print.d_max_mm;
    c.boundary_max_mm = 3.0 * co.print.d_max_mm;
    const geo::PolylineSegments keep_clear(d.keep_clear);  // the perimeters above, as the pipeline used them
    ConnectInput in;
    in.keep_clear = &keep_clear;
    c.keep_clear_radius_mm = d.keep_clear_radius_mm;
    // What lies under the object (E^i on the line domain), as the pipeline masks it.
    std::vector<uint8_t> under = geo::rasterize(d.grid, d.E);
    const std::vector<uint8_t> dom = geo::rasterize(d.grid, inner);
    for (size_t q = 0; q < under.size(); ++q) under[q] = under[q] && dom[q];
    in.grid = &d.grid;
    in.under_object = &under;
    c.carry_only_max_ratio = co.connector_max_ratio_outside;
    const ConnectResult paper = connect_streamlines(lines, inner, c, in);
    c.method = JoinMethod::Global;
    const ConnectResult global = connect_streamlines(lines, inner, c, in);
    const std::string what = "layer " + std::to_string(d.index);
    check_connectors(lines, inner, paper, what + " paper");
    check_connectors(lines, inner, global, what + " global");
    EXPECT_LE(global.paths.size(), paper.paths.size()) << what << ", " << lines.size() << " lines";
    paper_total += paper.paths.size();
    global_total += global.paths.size();
    // The re-join is the pipeline's own (same lines, same options).
    for (const auto& l : rep.layers)
      if (l.index == d.index) {
        EXPECT_EQ(l.paths_joined, global.paths.size()) << what;
      }
  }
  EXPECT_GT(layers_checked, 0u);
  EXPECT_LE(global_total, paper_total);
  RecordProperty("paths_paper", int(paper_total));
  RecordProperty("paths_global", int(global_total));
}

INSTANTIATE_TEST_SUITE_P(Shared, CurvyRealLayers,
                         ::testing::Values(curvy::test::ModelCase{"u_overhang.obj", 1, UpAxis::Z},
                                           curvy::test::ModelCase{"mushroom.obj", 10, UpAxis::Y},
                                           curvy::test::ModelCase{"anchor.obj", 50, UpAxis::Z}),
                         curvy::test::model_case_name);

// support.connector_ratio_outside: 0 joins every line it can away from the object (fewer,
// longer paths, more material: sturdier walls); the default 0.5 leaves short lines apart.
TEST(CurvyConnectorRatio, ZeroJoinsMoreLinesWithMoreMaterial) {
  const curvy::test::ModelCase mc{"castle.stl", 1.0, UpAxis::Z};
  const auto dir = curvy::test::temp_dir("curvy-ratio");
  auto run = [&](double ratio) {
    Settings s = curvy_settings(mc);
    s.support.connector_ratio_outside = ratio;
    return run_slice_job(mc.path(), s, dir / "out.gcode");
  };
  const SliceJobResult joined = run(0.0), apart = run(0.5);
  ASSERT_TRUE(joined.has_curvy && apart.has_curvy);
  const auto support_mm = [](const SliceJobResult& r) { return r.gcode.filament_mm_by_type.at("Support material"); };
  EXPECT_LT(joined.curvy.total().paths, apart.curvy.total().paths);
  EXPECT_GT(support_mm(joined), support_mm(apart));
  EXPECT_GT(joined.curvy.total().connectors_straight + joined.curvy.total().connectors_boundary,
            apart.curvy.total().connectors_straight + apart.curvy.total().connectors_boundary);
}

// The stripes placement (the default) prints its support as a zigzag does, in few long
// paths, read back from the G-code as `curvy analyze` reads it: paths per support layer
// within 1.5x the baseline zigzag's at the same d_max and Q = 0 (the streamlines placement
// joined as it was, support.connector_ratio_outside = 0.5: 2-26x on the shared models), and
// at most 2% of the support's length in paths shorter than 3 mm, on the models that meet
// it today (docs/benchmarks.md has all of them). At the issue-17 settings: the model at its
// own scale, 0.2 mm layers, d_max 2, no interface.
class CurvyFragmentation : public ::testing::TestWithParam<curvy::test::ModelCase> {};

TEST_P(CurvyFragmentation, StripesJoinLikeAZigzag) {
  const curvy::test::ModelCase mc = GetParam();
  const auto dir = curvy::test::temp_dir("curvy-frag");
  auto figures = [&](SupportMode mode, SupportPlacement placement) {
    Settings s = issue17_settings(mc);
    s.support.mode = mode;
    s.support.placement = placement;
    run_slice_job(mc.path(), s, dir / "out.gcode");
    return support_fragmentation(analyze_gcode_file(dir / "out.gcode"));
  };
  const SupportFragmentation stripes = figures(SupportMode::Curvy, SupportPlacement::Stripes);
  const SupportFragmentation zigzag = figures(SupportMode::Zigzag, SupportPlacement::Stripes);
  std::filesystem::remove_all(dir);
  ASSERT_GT(zigzag.paths_per_layer, 0);
  RecordProperty("paths_per_layer_stripes", std::to_string(stripes.paths_per_layer));
  RecordProperty("paths_per_layer_zigzag", std::to_string(zigzag.paths_per_layer));
  EXPECT_LE(stripes.paths_per_layer, 1.5 * zigzag.paths_per_layer)
      << "stripes " << stripes.paths_per_layer << " paths per layer, zigzag " << zigzag.paths_per_layer;
  EXPECT_LE(stripes.short_length_fraction, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Shared, CurvyFragmentation,
                         ::testing::Values(curvy::test::ModelCase{"castle.stl", 1, UpAxis::Z},
                                           curvy::test::ModelCase{"teapot.stl", 30, UpAxis::Z},
                                           curvy::test::ModelCase{"u_overhang.obj", 1, UpAxis::Z},
                                           curvy::test::ModelCase{"spot.obj", 35, UpAxis::Y},
                                           curvy::test::ModelCase{"bunny_lowpoly.stl", 0.6, UpAxis::Z}),
                         curvy::test::model_case_name);

// d_max a hard limit under the object. Without the gap teeth a part of the
// object's contact lies farther than d_max/2 from every support path (where lines end at
// a wall, fan apart or miss a small pocket); with them none does, by --stats (within the
// grid's quarter cell) and by `curvy analyze` on the G-code, and at no cost in paths:
// a tooth is part of a path. What the pattern promises still holds: nothing inside the
// object, the perimeters crossed as steeply as without teeth, and support.strict_d_max (a second gap fill
// by new lines, the teeth off) still covers more than the plain pattern.
class CurvyGapTeeth : public ::testing::TestWithParam<curvy::test::ModelCase> {};

TEST_P(CurvyGapTeeth, NoGapUnderTheObjectWiderThanDMax) {
  const curvy::test::ModelCase mc = GetParam();
  const auto dir = curvy::test::temp_dir("curvy-teeth");
  struct Run {
    double uncovered = 0, under = 0, max_gap = 0, widest = 0, support_mm = 0, inside = 0, steep = 0, paths = 0;
    size_t teeth = 0;
  };
  auto run = [&](bool teeth, bool strict) {
    Settings s = issue17_settings(mc);
    s.support.gap_teeth = teeth;
    s.support.strict_d_max = strict;
    const SliceJobResult r = run_slice_job(mc.path(), s, dir / "out.gcode");
    SupportAnalysisOptions ao;
    ao.d_max_mm = s.support.d_max;
    const SupportAnalysis a = analyze_gcode_file(dir / "out.gcode", ao);
    const CurvyLayerReport t = r.curvy.total();
    return Run{t.uncovered_mm2, t.e_area_mm2, t.max_gap_mm, a.total.widest_gap_mm, a.total.support_length_mm,
               a.total.inside_object_mm, a.total.angles_perimeter.at_least_30_fraction,
               support_fragmentation(a).paths_per_layer, t.gap_teeth};
  };
  const Run bare = run(false, false), teeth = run(true, false), strict = run(false, true);
  std::filesystem::remove_all(dir);
  ASSERT_GT(bare.under, 0);
  ASSERT_GT(bare.uncovered, 0) << "nothing to cover on this model";
  EXPECT_GT(bare.max_gap, 2.2);
  EXPECT_GT(teeth.teeth, 0u);
  // At most a cell or two right at the bound: the teeth are grown on the paths before they
  // are simplified for printing (0.01 mm), the measure reads the printed ones.
  EXPECT_LE(teeth.uncovered, 0.02 * bare.uncovered) << bare.uncovered << " -> " << teeth.uncovered << " mm2";
  EXPECT_LE(teeth.max_gap, 2.0 + 0.1) << "--stats";
  EXPECT_LE(teeth.widest, 2.0 + 0.4) << "curvy analyze (object paths between the grid's cells, every 0.2 mm)";
  EXPECT_LE(teeth.paths, bare.paths * 1.02 + 0.05) << "teeth are parts of paths";
  EXPECT_GT(teeth.support_mm, bare.support_mm);
  EXPECT_EQ(teeth.inside, 0.0);
  // Teeth cross the perimeters above as steeply as the lines do (these models hold 30-70
  // crossings: one is 1.5-3 points of the share).
  EXPECT_GE(teeth.steep, bare.steep - 0.02);
  EXPECT_GE(teeth.steep, 0.94);
  EXPECT_LE(strict.uncovered, 0.5 * bare.uncovered) << bare.uncovered << " -> " << strict.uncovered << " mm2";
  EXPECT_EQ(strict.inside, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shared, CurvyGapTeeth,
                         ::testing::Values(curvy::test::ModelCase{"castle.stl", 1, UpAxis::Z},
                                           curvy::test::ModelCase{"u_overhang.obj", 1, UpAxis::Z},
                                           curvy::test::ModelCase{"mushroom.obj", 10, UpAxis::Y}),
                         curvy::test::model_case_name);
