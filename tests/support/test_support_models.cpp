// Support invariants over every shared model, and end to end: slice with
// support.mode=zigzag, read the G-code back and check what the support moves mean.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/analysis/support_analysis.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/settings/schema.hpp"
#include "support_test_util.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

constexpr double kAreaTol = 0.01;  // mm^2: Clipper rounding left over from an empty boolean result

Settings settings_for(const curvy::test::ModelCase& mc) {
  Settings s;
  s.model.scale = mc.scale;
  s.model.up = mc.up == UpAxis::Y ? ModelUp::Y : ModelUp::Z;
  s.support.mode = SupportMode::Zigzag;
  return s;
}

std::vector<SliceLayer> placed_slices(const std::filesystem::path& model, const Settings& s) {
  SliceJobResult tmp;
  const TriangleMesh mesh = load_placed_mesh(model, s, tmp);
  return slice_mesh(mesh, slice_options(s)).layers;
}

}  // namespace

class SupportModels : public ::testing::TestWithParam<curvy::test::ModelCase> {};

// No support inside the object, no more support layers than object layers, and
// S^i lies under what is above it (the union of the object's slices above i).
TEST_P(SupportModels, Invariants) {
  const Settings s = settings_for(GetParam());
  const auto L = placed_slices(GetParam().path(), s);
  const SupportOptions o = support_options(s);
  const SupportResult r = generate_support_regions(L, o);
  ASSERT_EQ(r.layers.size(), L.size());
  geo::ExPolygons above;  // union of slices i+1 .. n-1
  for (size_t i = L.size(); i-- > 0;) {
    const auto& S = r.layers[i].S;
    EXPECT_EQ(r.layers[i].index, L[i].index);
    // What the object prints: islands too thin for its external perimeter print nothing.
    const auto printed = printed_islands(L[i].regions, o.min_printed_width_mm);
    if (!S.empty()) {
      const double inside = geo::area_mm2(geo::intersection_ex(S, printed));
      EXPECT_LT(inside, kAreaTol) << "layer " << i << ": support inside the object";
      // Contact areas grow by contact_expansion beyond the overhang, no farther.
      const auto reach = o.contact_expansion_mm > 0 ? geo::offset_ex(above, o.contact_expansion_mm + 0.01) : above;
      const double outside = geo::area_mm2(geo::difference_ex(S, reach));
      EXPECT_LT(outside, kAreaTol) << "layer " << i << ": support beyond contact_expansion from anything above";
      for (const auto& e : S) EXPECT_GE(geo::area_mm2(e), o.min_area_mm2 - kAreaTol);
      // C and E partition S.
      EXPECT_NEAR(geo::area_mm2(r.layers[i].C) + geo::area_mm2(r.layers[i].E), geo::area_mm2(S), 0.05);
    }
    above = above.empty() ? L[i].regions : geo::union_ex(above, L[i].regions);
  }
  // xy_gap_overhang everywhere, xy_gap away from overhangs, nothing in the top gap.
  const auto v = support_test::gap_violations(r, L, o);
  EXPECT_LT(v.near_overhang, kAreaTol) << "support within xy_gap_overhang of the object";
  EXPECT_LT(v.away, kAreaTol) << "support within xy_gap of a wall away from any overhang";
  EXPECT_LT(v.top_gap, kAreaTol) << "support inside the object within the top gap";
}

// The baseline zigzag keeps every gap under the object within d_max (its lines are d_max
// apart and joined along the boundary), as `curvy analyze` measures it on the G-code
// (the acceptance settings: 0.2 mm layers, d_max 2, no interface): the measure's own check,
// as the curvy pattern is judged by it. Within 0.25 mm: the analysis samples the object
// paths every 0.2 mm, and a line bends its spacing open a little where it turns.
TEST_P(SupportModels, ZigzagWidestGapWithinDMax) {
  Settings s = settings_for(GetParam());
  s.support.d_max = 2.0;
  s.support.interface_layers = 0;
  const auto dir = curvy::test::temp_dir("support-gap");
  run_slice_job(GetParam().path(), s, dir / "out.gcode");
  SupportAnalysisOptions ao;
  ao.d_max_mm = s.support.d_max;
  const SupportAnalysis a = analyze_gcode_file(dir / "out.gcode", ao);
  std::filesystem::remove_all(dir);
  if (a.support_layers == 0) GTEST_SKIP() << "no support needed";
  EXPECT_GT(a.total.widest_gap_mm, 0.0);
  EXPECT_LE(a.total.widest_gap_mm, s.support.d_max + 0.25);
}

INSTANTIATE_TEST_SUITE_P(Shared, SupportModels, ::testing::ValuesIn(curvy::test::shared_model_suite()),
                         curvy::test::model_case_name);

namespace {

struct SupportRun {
  Settings settings;
  ParsedGcode gcode;
  std::vector<SliceLayer> layers;
};

SupportRun run(const std::filesystem::path& model, Settings s) {
  SupportRun r;
  r.settings = s;
  const auto dir = curvy::test::temp_dir("support-e2e");
  run_slice_job(model, s, dir / "out.gcode");
  r.gcode = parse_gcode_file(dir / "out.gcode");
  r.layers = placed_slices(model, s);
  std::filesystem::remove_all(dir);
  return r;
}

// Support moves exist, lie xy_gap_overhang (less a tolerance) from the object's
// slice of their layer (xy_gap away from overhangs: the region tests check that), and extrude the bead formula's filament per mm.
void check_support_moves(const SupportRun& r, const std::string& type) {
  const Settings& s = r.settings;
  constexpr double kTol = 0.02;  // mm: the writer's 3-decimal coordinates and simplification
  std::vector<geo::ExPolygons> keep_out(r.layers.size());
  for (size_t i = 0; i < r.layers.size(); ++i) keep_out[i] = geo::offset_ex(r.layers[i].regions, s.support.xy_gap_overhang - kTol);
  size_t n = 0;
  for (const auto& m : r.gcode.moves) {
    if (m.type != type || !m.extrudes()) continue;
    ++n;
    ASSERT_GE(m.layer, 0);
    ASSERT_LT(size_t(m.layer), r.layers.size());
    const auto& L = r.layers[size_t(m.layer)];
    EXPECT_NEAR(m.to.z, L.print_z, 1e-3) << "line " << m.line;
    for (const double t : {0.0, 0.5, 1.0}) {
      const Vec2d p{m.from.x + t * (m.to.x - m.from.x), m.from.y + t * (m.to.y - m.from.y)};
      EXPECT_FALSE(geo::contains(keep_out[size_t(m.layer)], geo::to_point(p)))
          << "line " << m.line << ": support within xy_gap_overhang of the object at (" << p.x << ", " << p.y << ")";
    }
    const double len = m.xy_length();
    if (len > 0.05) {
      // Full width, or half width (the two passes of a line along a part too thin for the zigzag).
      const auto per_mm = [&](double w) {
        return filament_per_mm(w, L.height(), s.printer.filament_diameter) * s.filament.extrusion_multiplier;
      };
      const double full = per_mm(s.support.width), half = per_mm(s.support.width / 2);
      const double got = m.e / len;
      const bool ok = std::abs(got - full) <= full * 0.02 + 0.0005 / len || std::abs(got - half) <= half * 0.02 + 0.0005 / len;
      EXPECT_TRUE(ok) << "line " << m.line << ": " << got << " mm/mm, expected " << full << " or " << half;
    }
  }
  EXPECT_GT(n, 0u) << "no " << type << " moves";
}

}  // namespace

TEST(SupportEndToEnd, TShapeZigzag) {
  const auto dir = curvy::test::temp_dir("support-t");
  write_stl(curvy::test::make_t_shape(), dir / "t.stl");
  Settings s;
  s.support.mode = SupportMode::Zigzag;
  s.model.up = ModelUp::Z;
  const SupportRun r = run(dir / "t.stl", s);
  check_support_moves(r, "Support material");
  // The contact expansion runs on in front of the post: on the layer
  // under the bar a support line passes in front of the post's middle, not only its corners.
  const geo::BBox2 post = geo::bbox(r.layers[50].regions);
  const double z_top = 20 - s.support.z_gap;
  bool in_front = false;
  for (const auto& m : r.gcode.moves) {
    if (m.type != "Support material" || !m.extrudes() || std::abs(m.to.z - z_top) > 1e-3) continue;
    for (const double t : {0.0, 0.5, 1.0}) {
      const Vec2d p{m.from.x + t * (m.to.x - m.from.x), m.from.y + t * (m.to.y - m.from.y)};
      in_front |= p.x > geo::unscaled(post.min_x) + 3 && p.x < geo::unscaled(post.max_x) - 3 &&
                  p.y < geo::unscaled(post.min_y) - s.support.xy_gap_overhang &&
                  p.y > geo::unscaled(post.min_y) - s.support.contact_expansion;
    }
  }
  EXPECT_TRUE(in_front) << "no support line in front of the post under the bar";
  // Support is printed before the object on each layer.
  int last_layer = -1;
  bool object_seen = false;
  for (const auto& m : r.gcode.moves) {
    if (!m.extrudes()) continue;
    if (m.layer != last_layer) { last_layer = m.layer; object_seen = false; }
    if (m.type == "Support material") EXPECT_FALSE(object_seen) << "line " << m.line;
    else object_seen = true;
  }
  std::filesystem::remove_all(dir);
}

// Regression: on the umbrella the canopy's first printed loop (121.6 mm,
// the rim) had no support contact at all: `curvy analyze` read a 121.6 mm span.
// Parsed back, every object path carried by support touches it within a few
// d_max, and no support lies inside the object's printed paths.
TEST(SupportEndToEnd, UmbrellaRimIsCarried) {
  Settings s;
  s.support.mode = SupportMode::Zigzag;
  s.support.interface_layers = 2;  // as bench/run-support-peers
  const SupportRun r = run(curvy::test::shared_models_dir() / "umbrella.stl", s);
  SupportAnalysisOptions ao;
  ao.d_max_mm = s.support.d_max;
  const SupportAnalysis a = analyze_supports(r.gcode, ao);
  EXPECT_LT(a.total.spans.spans.max, 4 * s.support.d_max) << "an object path bridges that far between support contacts";
  EXPECT_EQ(a.total.inside_object_mm, 0.0);
  // The first layer with the rim's loop (an object path ~39 mm across) rests on support.
  bool found = false;
  for (const auto& f : a.per_layer) {
    if (f.carried_by.empty() || f.z_mm < 25 || f.z_mm > 28) continue;
    if (f.spans.contact_length_mm > 0 && f.object_length_mm > 100) found = true;
  }
  EXPECT_TRUE(found) << "no layer near the rim (z 25..28) touches support";
}

TEST(SupportEndToEnd, UOverhangWithInterface) {
  Settings s;
  s.support.mode = SupportMode::Zigzag;
  s.support.interface_layers = 2;
  const SupportRun r = run(curvy::test::shared_models_dir() / "u_overhang.obj", s);
  check_support_moves(r, "Support material");
  check_support_moves(r, "Support material interface");
}

TEST(SupportEndToEnd, NoneMeansNoSupport) {
  Settings s;
  const SupportRun r = run(curvy::test::shared_models_dir() / "u_overhang.obj", s);
  for (const auto& m : r.gcode.moves) EXPECT_EQ(m.type.find("Support"), std::string::npos) << "line " << m.line;
}
