// Figures for comparing support patterns (pipeline/support_figures.hpp) and the
// layer view's inputs: the baseline zigzag equals a zigzag session's G-code
// figures; the contact on high-quality surfaces follows Q (none at Q = 0, all
// of it at Q = 1); a layer's curvy pictures asked for after a run re-run that
// layer only, keep the G-code, and equal those of a run that asked from the
// start; the view's paths built from toolpaths equal the G-code read back.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "curvy/analysis/layer_paths.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/pipeline/support_figures.hpp"
#include "session_models.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

Settings bunny_settings(SupportMode mode) {
  Settings s;
  s.model.scale = 0.15;
  s.support.d_max = 3;
  s.print.layer_height = 0.3;
  s.print.first_layer_height = 0.3;
  s.support.mode = mode;
  s.quality.source = QualitySourceKind::Uniform;
  return s;
}

TEST(SupportFigures, BaselineZigzagEqualsAZigzagSession) {
  const SessionModel model = test::bunny_lowpoly_model();
  Session curvy(model, bunny_settings(SupportMode::Curvy));
  curvy.ensure(Step::GCode);
  const ZigzagBaseline b = zigzag_baseline(curvy.settings(), *curvy.object_toolpaths(), *curvy.support_regions());
  Session zigzag(model, bunny_settings(SupportMode::Zigzag));
  zigzag.ensure(Step::GCode);
  const GcodeStats& z = zigzag.gcode()->stats;
  EXPECT_NEAR(b.stats.filament_mm, z.filament_mm, 1e-6);
  EXPECT_NEAR(b.stats.print_time_s, z.print_time_s, 1e-6);
  EXPECT_EQ(b.stats.filament_mm_by_type, z.filament_mm_by_type);
  const GcodeOptions go = gcode_options(curvy.settings());
  const PrintFigures zf = print_figures(b.stats, go), cf = print_figures(curvy.gcode()->stats, go);
  EXPECT_GT(zf.support_filament_mm, 10.0);
  EXPECT_GT(cf.support_filament_mm, 10.0);
  EXPECT_LT(zf.support_filament_g, zf.total_filament_g);
  // g = mm × area × density / 1000, the writer's own total in the same units.
  EXPECT_NEAR(zf.total_filament_g, zf.total_filament_mm * kPi * 1.75 * 1.75 / 4 * 1.24 / 1000, 1e-3 * zf.total_filament_g);
  EXPECT_NEAR(zf.support_filament_g / zf.support_filament_mm, zf.total_filament_g / zf.total_filament_mm, 1e-9);
}

TEST(SupportFigures, HighQualityContactFollowsQ) {
  const SessionModel model = test::bunny_lowpoly_model();
  Session s(model, bunny_settings(SupportMode::Zigzag));
  s.ensure(Step::SupportPattern);
  const auto regions = s.support_regions();
  const auto paths = s.support_paths();
  const TriangleMesh& mesh = *s.sliced()->mesh;
  const size_t n = mesh.vertices.size();
  const SupportContact zero = support_contact(regions->support, paths->groups, mesh, std::vector<float>(n, 0.0f));
  const SupportContact one = support_contact(regions->support, paths->groups, mesh, std::vector<float>(n, 1.0f));
  EXPECT_GT(zero.contact_area_mm2, 5.0);
  EXPECT_GT(zero.contact_layers, 0u);
  EXPECT_LT(zero.contact_length_mm, zero.support_length_mm);
  EXPECT_EQ(zero.high_q_area_mm2, 0.0);
  EXPECT_EQ(one.contact_area_mm2, zero.contact_area_mm2);
  // Q = 1 everywhere: the contact is all on high quality, but for samples whose ray up misses at the rim.
  EXPECT_LE(one.high_q_area_mm2, one.contact_area_mm2 + 1e-9);
  EXPECT_GT(one.high_q_area_mm2, 0.8 * one.contact_area_mm2);
  // Q = 1 on the upper half only: part of it.
  const double z_mid = mesh.bbox().center().z;
  std::vector<float> half(n, 0.0f);
  for (size_t v = 0; v < n; ++v) half[v] = mesh.vertices[v].z > z_mid ? 1.0f : 0.0f;
  const SupportContact h = support_contact(regions->support, paths->groups, mesh, half);
  EXPECT_GT(h.high_q_area_mm2, 0.0);
  EXPECT_LT(h.high_q_area_mm2, one.high_q_area_mm2);
}

TEST(SupportFigures, DebugLayerAskedLaterRerunsOneLayerAndEqualsAskingFirst) {
  const SessionModel model = test::bunny_lowpoly_model();
  const Settings st = bunny_settings(SupportMode::Curvy);
  Session s(model, st);
  s.ensure(Step::GCode);
  const auto gcode = s.gcode();
  const size_t gcode_runs = s.runs(Step::GCode);
  // A layer in the middle of the support.
  const auto& layers = s.support_regions()->support.layers;
  std::vector<size_t> with_support;
  for (const auto& l : layers)
    if (!l.S.empty()) with_support.push_back(l.index);
  ASSERT_GT(with_support.size(), 4u);
  const size_t k = with_support[with_support.size() / 2];
  s.set_debug_layers({k});
  EXPECT_TRUE(s.valid(Step::GCode)) << "pictures change no path: the G-code stays";
  s.ensure(Step::GCode);
  EXPECT_EQ(s.runs(Step::GCode), gcode_runs);
  EXPECT_EQ(s.gcode(), gcode);
  const auto later = s.support_paths();
  EXPECT_LE(later->layers_placed, 2u) << "only the layer asked for (and at most the one it carries into)";
  ASSERT_EQ(later->debug.size(), 1u);
  EXPECT_EQ(later->debug[0].index, k);

  Session first(model, st);
  first.set_debug_layers({k});
  first.ensure(Step::GCode);
  ASSERT_EQ(first.support_paths()->debug.size(), 1u);
  const CurvyLayerDebug &a = later->debug[0], &b = first.support_paths()->debug[0];
  EXPECT_EQ(a.D, b.D);
  EXPECT_EQ(a.angle, b.angle);
  EXPECT_EQ(a.printed_lines.size(), b.printed_lines.size());
  EXPECT_EQ(a.printed_lines, b.printed_lines);
  EXPECT_EQ(a.connectors, b.connectors);
  EXPECT_EQ(first.gcode()->text, gcode->text);
  // Another layer: the first one's pictures go.
  s.set_debug_layers({with_support[1]});
  s.ensure(Step::SupportPattern);
  ASSERT_EQ(s.support_paths()->debug.size(), 1u);
  EXPECT_EQ(s.support_paths()->debug[0].index, with_support[1]);
}

TEST(SupportFigures, LayerPathsFromToolpathsEqualTheGcodeReadBack) {
  const SessionModel model = test::bunny_lowpoly_model();
  Session s(model, bunny_settings(SupportMode::Curvy));
  s.ensure(Step::GCode);
  const auto object = s.object_toolpaths();
  const auto pattern = s.support_paths();
  const std::vector<LayerPaths> parsed = extract_layer_paths(parse_gcode_text(s.gcode()->text));
  // The G-code has the layers that print something; the rest must be empty here too.
  size_t next = 0;
  double support_total = 0;
  for (size_t i = 0; i < object->layers.size(); ++i) {
    LayerPaths mine;
    if (i < pattern->groups.size() && pattern->groups[i]) append_layer_paths(mine, *pattern->groups[i]);
    append_layer_paths(mine, object->layers[i].groups);
    if (next >= parsed.size() || std::fabs(parsed[next].z_mm - object->layers[i].print_z) > 1e-6) {
      EXPECT_TRUE(mine.paths.empty()) << "layer " << i << " is missing from the G-code";
      continue;
    }
    const LayerPaths& theirs = parsed[next++];
    // Length per feature type, and filament per type, as the G-code has them.
    std::map<std::string, double> len_a, len_b, fil_a, fil_b;
    for (const LayerPath& p : mine.paths) len_a[p.type] += p.length_mm, fil_a[p.type] += p.filament_mm;
    for (const LayerPath& p : theirs.paths)
      if (p.role != PathRole::Other) len_b[p.type] += p.length_mm, fil_b[p.type] += p.filament_mm;
    ASSERT_EQ(len_a.size(), len_b.size()) << "layer " << i;
    for (const auto& [type, mm] : len_a) {
      EXPECT_NEAR(mm, len_b[type], 1e-3 * mm + 0.01) << "layer " << i << " " << type;
      EXPECT_NEAR(fil_a[type], fil_b[type], 2e-3 * fil_a[type] + 0.01) << "layer " << i << " " << type;
    }
    support_total += len_a["Support material"];
  }
  EXPECT_EQ(next, parsed.size());
  EXPECT_GT(support_total, 100.0);
}

}  // namespace
