// Support regions on constructed meshes whose answers are known by hand: where
// support goes (S^i), what it carries (T^{i+1}, C^i, E^i), the gaps, and the
// agreement of the face rule (mesh/overhang.hpp) with the layer rule.
#include <gtest/gtest.h>

#include <cmath>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/overhang.hpp"
#include "support_test_util.hpp"
#include "test_support.hpp"

using namespace curvy;
using namespace curvy::support_test;

namespace {

constexpr double kAreaTol = 1e-3;  // mm^2: what Clipper rounding may leave of an empty boolean result

geo::ExPolygons rect(double x0, double y0, double x1, double y1) {
  geo::Path p{geo::to_point({x0, y0}), geo::to_point({x1, y0}), geo::to_point({x1, y1}), geo::to_point({x0, y1})};
  return geo::union_ex(geo::Paths{p});
}

// Indices of the lowest and highest layers with support (SIZE_MAX if none).
std::pair<size_t, size_t> support_span(const SupportResult& r) {
  size_t lo = SIZE_MAX, hi = SIZE_MAX;
  for (size_t i = 0; i < r.layers.size(); ++i)
    if (!r.layers[i].S.empty()) {
      if (lo == SIZE_MAX) lo = i;
      hi = i;
    }
  return {lo, hi};
}

// The overlap of S^i with the object at its own layer grown by gap - tol, over
// the layers [from, to).
double overlap_with_object(const SupportResult& r, const std::vector<SliceLayer>& L, double gap, size_t from = 0,
                           size_t to = SIZE_MAX) {
  constexpr double kTol = 0.01;  // mm: offsets and simplification
  double worst = 0;
  for (size_t i = from; i < std::min(to, L.size()); ++i) {
    if (r.layers[i].S.empty()) continue;
    const auto grown = geo::offset_ex(L[i].regions, gap - kTol);
    worst = std::max(worst, geo::area_mm2(geo::intersection_ex(r.layers[i].S, grown)));
  }
  return worst;
}

void expect_gaps_kept(const SupportResult& r, const std::vector<SliceLayer>& L, const SupportOptions& o) {
  const GapViolations v = gap_violations(r, L, o);
  EXPECT_LT(v.near_overhang, kAreaTol) << "support within xy_gap_overhang of the object";
  EXPECT_LT(v.away, kAreaTol) << "support within xy_gap of a wall away from any overhang";
  EXPECT_LT(v.top_gap, kAreaTol) << "support inside the object within the top gap";
}

TriangleMesh u_overhang() { return load_mesh(curvy::test::shared_models_dir() / "u_overhang.obj"); }

}  // namespace

TEST(GapLayers, RoundsToWholeLayers) {
  EXPECT_EQ(gap_layers(0.2, 0.2), 1);
  EXPECT_EQ(gap_layers(0.0, 0.2), 0);
  EXPECT_EQ(gap_layers(0.09, 0.2), 0);
  EXPECT_EQ(gap_layers(0.11, 0.2), 1);
  EXPECT_EQ(gap_layers(0.3, 0.2), 2);  // halves round up, despite 0.3 / 0.2 < 1.5 in doubles
  EXPECT_EQ(gap_layers(0.4, 0.2), 2);
  EXPECT_EQ(gap_layers(0.25, 0.1), 3);
}

TEST(NoSupport, Box) {
  const auto L = slice(curvy::test::make_box(20, 30, 15));
  const auto r = generate_support_regions(L, SupportOptions{});
  EXPECT_EQ(r.layers.size(), L.size());
  EXPECT_TRUE(r.empty());
  for (const auto& l : r.layers) EXPECT_TRUE(l.overhang.empty()) << "layer " << l.index;
}

TEST(NoSupport, VerticalCylinder) {
  const auto L = slice(curvy::test::make_cylinder(8, 20, 64, 30, 30));
  const auto r = generate_support_regions(L, SupportOptions{});
  EXPECT_TRUE(r.empty());
}

TEST(NoSupport, OnlyUpToTheFlatAngle) {
  // phi_t = 90: nothing faces down more steeply than horizontal.
  SupportOptions o;
  o.overhang_angle_deg = 90;
  EXPECT_TRUE(generate_support_regions(slice(curvy::test::make_t_shape()), o).empty());
}

// The face rule and the layer rule agree on tilted planes: at 30 and 40 deg from
// horizontal both say "support", at 50 and 60 both say "none" (phi_t = 45), and
// the layer rule's overhang, summed over layers, is the flagged faces' projection.
TEST(OverhangRules, FaceRuleAndLayerRuleAgreeOnTiltedPlanes) {
  const double phi = 45;
  for (const double alpha : {30.0, 40.0, 50.0, 60.0}) {
    SCOPED_TRACE("alpha = " + std::to_string(alpha));
    const TriangleMesh m = overhanging_wedge(alpha);
    const bool face_says = overhang_area_mm2(m, phi) > 0;
    EXPECT_EQ(face_says, alpha < 90 - phi);
    const auto L = slice(m);
    double layer_area = 0;
    for (size_t j = 1; j < L.size(); ++j)
      layer_area += geo::area_mm2(layer_overhang(L[j - 1].regions, L[j].regions, L[j].slice_z - L[j - 1].slice_z, phi));
    EXPECT_EQ(layer_area > 0, face_says);
    const double projected = geo::area_mm2(flagged_face_projection(m, phi));
    // Layers start and end half a layer inside the slope: allow two steps of the wall.
    const double step = 0.2 / std::tan(deg_to_rad(alpha)) * 10;
    if (face_says) EXPECT_NEAR(layer_area, projected, 2 * step);
    else EXPECT_EQ(layer_area, 0.0);
    const auto r = generate_support_regions(L, SupportOptions{});
    EXPECT_EQ(!r.empty(), face_says);
  }
}

TEST(OverhangRules, WholeStepOfTheWallIsOverhang) {
  // 30 deg: each layer steps 0.2 cot 30 = 0.346 mm out; all of it, not only the
  // part beyond h tan(phi_t) = 0.2 mm, is the layer's overhang.
  const auto L = slice(overhanging_wedge(30));
  const double step = 0.2 / std::tan(deg_to_rad(30));
  for (size_t j = 2; j + 1 < L.size(); ++j) {
    const auto o = layer_overhang(L[j - 1].regions, L[j].regions, 0.2, 45);
    // Slices are simplified to 0.01 mm: each of the two edges may move that much (x 10 mm).
    EXPECT_NEAR(geo::area_mm2(o), step * 10, 2 * 0.01 * 10) << "layer " << j;
  }
}

TEST(SupportRegions, TShapeSupportedUnderTheWholeBarAndNowhereElse) {
  const auto L = slice(curvy::test::make_t_shape());
  SupportOptions o;
  o.contact_expansion_mm = 0;  // exactly under the bar (the expansion: TShapeContactExpansion)
  const auto r = generate_support_regions(L, o);
  // Under the bar, minus the post grown by xy_gap (miter offsets keep it square)...
  const auto post = [](double d) { return rect(15 - d, -d, 25 + d, 10 + d); };
  const auto expected = geo::difference_ex(rect(0, 0, 40, 10), post(o.xy_gap_mm));
  ASSERT_NEAR(geo::area_mm2(expected), 400 - 114, 1e-6);
  // It reaches the bed, with the whole footprint.
  EXPECT_LT(xor_area(r.layers[0].S, expected), 0.5);
  // ...except at the contact layer right under the bar, where the post's walls
  // are under the overhang and keep only xy_gap_overhang: the footprint.
  const auto contact = geo::difference_ex(rect(0, 0, 40, 10), post(o.xy_gap_overhang_mm));
  EXPECT_LT(xor_area(footprint(r), contact), 0.5);
  // Its top is one layer (z_gap 0.2) under the bar's bottom at z = 20.
  const auto [lo, hi] = support_span(r);
  EXPECT_EQ(lo, 0u);
  ASSERT_NE(hi, SIZE_MAX);
  EXPECT_NEAR(r.layers[hi].print_z, 20 - o.z_gap_mm, 1e-9);
  EXPECT_EQ(r.top_gap_layers, 1);
  // Paper names: at the top, T^{i+1} is the bar; S^i lies under it, so E^i = S^i, C^i = 0.
  const auto& top = r.layers[hi];
  EXPECT_NEAR(geo::area_mm2(top.T_above), 400, 0.5);
  EXPECT_NEAR(geo::area_mm2(top.E), geo::area_mm2(top.S), kAreaTol);
  EXPECT_LT(geo::area_mm2(top.C), kAreaTol);
  // Below, nothing of the object rests on it: C^i = S^i.
  EXPECT_NEAR(geo::area_mm2(r.layers[10].C), geo::area_mm2(r.layers[10].S), kAreaTol);
  EXPECT_TRUE(r.layers[10].E.empty());
  EXPECT_LT(xor_area(top.S, contact), 0.5);
  // Every layer below the contact layer keeps the full xy_gap from the post.
  EXPECT_LT(overlap_with_object(r, L, o.xy_gap_mm, 0, hi), kAreaTol);
  expect_gaps_kept(r, L, o);
}

TEST(SupportRegions, TShapeContactExpansion) {
  // The contact area (the bar beside the post) grows by e on every side and
  // the column goes down with it: at the bed, the two halves of the bar beside
  // the post grown by e (round joins: rectangles with quarter-circle corners),
  // joined by the strips in front of and behind the post, minus the post grown by xy_gap.
  const auto L = slice(curvy::test::make_t_shape());
  const SupportOptions o;
  const double e = o.contact_expansion_mm;
  ASSERT_GT(e, 0);
  const auto r = generate_support_regions(L, o);
  const auto post = [](double d) { return rect(15 - d, -d, 25 + d, 10 + d); };
  const auto grown_halves = geo::offset_ex(geo::union_ex(rect(0, 0, 15, 10), rect(25, 0, 40, 10)), e, ClipperLib::jtRound);
  // The expansion runs on in front of and behind the post (contact_bridge): one island.
  geo::ExPolygons grown = grown_halves;
  for (const auto& strip : {rect(15, -e, 25, 0), rect(15, 10, 25, 10 + e)}) grown = geo::union_ex(grown, strip);
  EXPECT_LT(xor_area(r.layers[0].S, geo::difference_ex(grown, post(o.xy_gap_mm))), 0.5);
  EXPECT_EQ(r.layers[0].S.size(), 1u);
  // Never beyond e from the bar, never within xy_gap_overhang of the post.
  EXPECT_LT(geo::area_mm2(geo::difference_ex(footprint(r), rect(-e - 0.01, -e - 0.01, 40 + e + 0.01, 10 + e + 0.01))), kAreaTol);
  EXPECT_LT(geo::area_mm2(geo::intersection_ex(footprint(r), post(o.xy_gap_overhang_mm - 0.01))), kAreaTol);
  expect_gaps_kept(r, L, o);
  // Below the contact layer the full xy_gap from the post.
  const auto [lo, hi] = support_span(r);
  ASSERT_NE(hi, SIZE_MAX);
  EXPECT_LT(overlap_with_object(r, L, o.xy_gap_mm, 0, hi), kAreaTol);
  EXPECT_NEAR(r.layers[hi].print_z, 20 - o.z_gap_mm, 1e-9);
  // At the top E^i is the part under the bar, C^i the expansion beyond it.
  const auto& top = r.layers[hi];
  EXPECT_NEAR(geo::area_mm2(top.E), geo::area_mm2(geo::intersection_ex(top.S, rect(0, 0, 40, 10))), kAreaTol);
  EXPECT_NEAR(geo::area_mm2(top.C) + geo::area_mm2(top.E), geo::area_mm2(top.S), kAreaTol);
  EXPECT_GT(geo::area_mm2(top.C), 2 * 15 * e);  // at least the long sides beside the bar
}

// Regression: the grown halves of the T's bar ended e past the post's
// corners, 7 mm apart, so the expansion did not run on in front of (and behind)
// the post: two islands, and the arms' edge at the post had only the round tip
// of a quarter disc under it. Now every layer of the column is one island with
// a strip in front of the post, e - xy_gap wide, and the top layers' interface covers it.
TEST(SupportRegions, TShapeExpansionBridgesTheFrontOfThePost) {
  const auto L = slice(curvy::test::make_t_shape());
  SupportOptions o;
  o.interface_layers = 2;
  const double e = o.contact_expansion_mm;
  const auto r = generate_support_regions(L, o);
  const auto [lo, hi] = support_span(r);
  ASSERT_EQ(lo, 0u);
  ASSERT_NE(hi, SIZE_MAX);
  const auto front = rect(17, -e, 23, 0), back = rect(17, 10, 23, 10 + e);
  for (size_t i = lo; i <= hi; ++i) {
    SCOPED_TRACE("layer " + std::to_string(i));
    const auto& S = r.layers[i].S;
    EXPECT_EQ(S.size(), 1u);
    // Away from the bar's overhang the post's front wall keeps the full xy_gap.
    const double strip = 6 * (e - o.xy_gap_mm);
    EXPECT_NEAR(geo::area_mm2(geo::intersection_ex(S, front)), strip, 0.1 * strip);
    EXPECT_NEAR(geo::area_mm2(geo::intersection_ex(S, back)), strip, 0.1 * strip);
    if (i + 2 > hi) {
      EXPECT_NEAR(geo::area_mm2(r.layers[i].interface), geo::area_mm2(S), kAreaTol) << "interface covers the strips";
    }
  }
  expect_gaps_kept(r, L, o);
  // Off: the old two islands.
  o.contact_bridge_mm = 0;
  EXPECT_EQ(generate_support_regions(L, o).layers[0].S.size(), 2u);
}

TEST(SupportRegions, UOverhangExpansionReachesTheBedBesideTheLedge) {
  // Grown by e, the plate's contact area overhangs the lower ledge's outline
  // (x < 0, x > 10, y > 10): there the columns go down to the bed.
  const auto L = slice(u_overhang());
  SupportOptions o;
  // The hand-computed footprint is for 1 mm: with 1.5 mm a strip also survives
  // beside the back wall (past its 0.7 mm keep-out).
  o.contact_expansion_mm = 1.0;
  const double e = o.contact_expansion_mm;
  const auto r = generate_support_regions(L, o);
  ASSERT_FALSE(r.layers[0].S.empty());
  EXPECT_LT(geo::area_mm2(geo::intersection_ex(r.layers[0].S, rect(0, 0, 10, 10))), kAreaTol);
  // Strips e - xy_gap wide beside the ledge's three open sides (about 32 mm of them).
  EXPECT_GT(geo::area_mm2(r.layers[0].S), 0.8 * (e - o.xy_gap_mm) * 30);
  EXPECT_LT(geo::area_mm2(geo::difference_ex(footprint(r), rect(-e - 0.01, -0.01, 10 + e + 0.01, 10 + e + 0.01))), kAreaTol);
  expect_gaps_kept(r, L, o);
}

TEST(SupportRegions, UOverhangStandsOnTheLowerLedge) {
  const TriangleMesh m = u_overhang();
  const auto L = slice(m);
  SupportOptions o;
  o.contact_expansion_mm = 0;  // exactly the face
  const auto r = generate_support_regions(L, o);
  // The top plate's underside (face rule) minus the back wall grown by xy_gap.
  const auto flagged = flagged_face_projection(m, o.overhang_angle_deg);
  EXPECT_NEAR(geo::area_mm2(flagged), 90, 1e-6);  // 10 x 9
  // At the contact layer the back wall is under the plate: xy_gap_overhang from it.
  const auto expected = geo::difference_ex(flagged, rect(-1, -1, 11, 1 + o.xy_gap_overhang_mm));
  EXPECT_LT(xor_area(footprint(r), expected), 0.5);
  // From bottom_z_gap above the lower plate (top at z = 1) to z_gap under the upper one (z = 10).
  const auto [lo, hi] = support_span(r);
  ASSERT_NE(lo, SIZE_MAX);
  EXPECT_NEAR(r.layers[lo].print_z - r.layers[lo].height_mm, 1 + o.bottom_z_gap_mm, 1e-9);
  EXPECT_NEAR(r.layers[hi].print_z, 10 - o.z_gap_mm, 1e-9);
  // Below the contact layer, the full xy_gap from the back wall.
  EXPECT_LT(xor_area(r.layers[lo].S, geo::difference_ex(flagged, rect(-1, -1, 11, 1 + o.xy_gap_mm))), 0.5);
  EXPECT_LT(overlap_with_object(r, L, o.xy_gap_mm, 0, hi), kAreaTol);
  expect_gaps_kept(r, L, o);
}

TEST(SupportRegions, GapsInWholeLayers) {
  const auto L = slice(u_overhang());
  SupportOptions o;
  o.contact_expansion_mm = 0;  // all of it on the ledge
  o.z_gap_mm = 0.4;
  o.bottom_z_gap_mm = 0.0;
  const auto r = generate_support_regions(L, o);
  const auto [lo, hi] = support_span(r);
  ASSERT_NE(lo, SIZE_MAX);
  EXPECT_NEAR(r.layers[hi].print_z, 10 - 0.4, 1e-9);
  EXPECT_NEAR(r.layers[lo].print_z - r.layers[lo].height_mm, 1.0, 1e-9);  // resting on the ledge
}

TEST(SupportRegions, BuildPlateOnlyKeepsSupportOffTheModel) {
  SupportOptions o;
  o.build_plate_only = true;
  o.contact_expansion_mm = 0;  // grown, the U's contact would reach the bed beside the ledge
  // The U's overhang is entirely above its lower ledge: nothing reaches the bed.
  EXPECT_TRUE(generate_support_regions(slice(u_overhang()), o).empty());
  // The T's bar reaches the bed beside the post: the same support as without the option.
  const auto L = slice(curvy::test::make_t_shape());
  const auto with = generate_support_regions(L, o);
  const auto without = generate_support_regions(L, [&] { SupportOptions w; w.contact_expansion_mm = 0; return w; }());
  EXPECT_LT(xor_area(footprint(with), footprint(without)), kAreaTol);
  EXPECT_FALSE(with.layers[0].S.empty());
}

TEST(SupportRegions, BuildPlateOnlyDropsOnlyColumnsMeetingTheModel) {
  // A T whose bar also overhangs a low block on one side: the part above the
  // block goes, the part over the bed stays.
  const TriangleMesh m = curvy::test::merge({curvy::test::make_t_shape(), curvy::test::make_box(8, 10, 3, {0, 0, 0})});
  const auto L = slice(m);
  SupportOptions o;
  o.build_plate_only = true;
  const auto r = generate_support_regions(L, o);
  const auto fp = footprint(r);
  EXPECT_LT(geo::area_mm2(geo::intersection_ex(fp, rect(0, 0, 8, 10))), kAreaTol);
  EXPECT_GT(geo::area_mm2(geo::intersection_ex(fp, rect(26, 0, 40, 10))), 100);
  // Without it the block carries support on its top.
  const auto all = footprint(generate_support_regions(L, SupportOptions{}));
  EXPECT_GT(geo::area_mm2(geo::intersection_ex(all, rect(0, 0, 8, 10))), 50);
}

TEST(SupportRegions, InterfaceIsTheTopLayers) {
  const auto L = slice(curvy::test::make_t_shape());
  SupportOptions o;
  o.interface_layers = 2;
  const auto r = generate_support_regions(L, o);
  const auto [lo, hi] = support_span(r);
  ASSERT_NE(hi, SIZE_MAX);
  for (size_t i = lo; i <= hi; ++i) {
    const double s = geo::area_mm2(r.layers[i].S), f = geo::area_mm2(r.layers[i].interface);
    if (i + 2 > hi) EXPECT_NEAR(f, s, kAreaTol) << "layer " << i;
    else EXPECT_EQ(f, 0.0) << "layer " << i;
  }
  EXPECT_TRUE(generate_support_regions(L, SupportOptions{}).layers[hi].interface.empty());
}

TEST(SupportRegions, MinAreaDropsSmallIslands) {
  const auto L = slice(curvy::test::make_t_shape());
  SupportOptions o;
  o.contact_expansion_mm = 0;  // the areas below are the bar's exactly
  o.min_area_mm2 = 150;  // each side of the post has 143 mm^2
  EXPECT_TRUE(generate_support_regions(L, o).empty());
  o.min_area_mm2 = 140;
  EXPECT_FALSE(generate_support_regions(L, o).empty());
}

TEST(SupportRegions, WedgeSupportReachesTheBedAndKeepsItsDistance) {
  const auto L = slice(overhanging_wedge(30));
  const SupportOptions o;
  const auto r = generate_support_regions(L, o);
  ASSERT_FALSE(r.empty());
  EXPECT_FALSE(r.layers[0].S.empty());
  expect_gaps_kept(r, L, o);
  // Under the slope the wall is under the overhang: support comes closer than
  // xy_gap (its columns reach their contact layers), but never within xy_gap_overhang.
  EXPECT_GT(overlap_with_object(r, L, o.xy_gap_mm), 1.0);
  EXPECT_LT(overlap_with_object(r, L, o.xy_gap_overhang_mm), kAreaTol);
  // With xy_gap_overhang = xy_gap, the full distance everywhere (the old rule).
  SupportOptions full = o;
  full.xy_gap_overhang_mm = o.xy_gap_mm;
  const auto rf = generate_support_regions(L, full);
  EXPECT_LT(overlap_with_object(rf, L, o.xy_gap_mm), kAreaTol);
  // S^i lies under the slope: within the flagged faces' projection grown by the contact expansion.
  const auto proj = geo::offset_ex(flagged_face_projection(overhanging_wedge(30), 45), o.contact_expansion_mm + 0.01);
  EXPECT_LT(geo::area_mm2(geo::difference_ex(footprint(r), proj)), kAreaTol);
}

TEST(PrintedIslands, DropsIslandsTooThinForAPerimeter) {
  // A 0.3 mm strip prints nothing at 0.45 mm perimeters; a 10 mm square does.
  geo::ExPolygons both = rect(0, 0, 10, 10);
  const auto strip = rect(20, 0, 20.3, 10);
  both.insert(both.end(), strip.begin(), strip.end());
  const auto kept = printed_islands(both, 0.45);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_NEAR(geo::area_mm2(kept), 100, 1e-6);
  EXPECT_EQ(printed_islands(both, 0.0).size(), 2u);
  EXPECT_EQ(printed_islands(both, 0.2).size(), 2u);
}

// Regression: the umbrella's canopy (two spheres' difference, rim at
// z = 25) starts as a ring too thin for a perimeter; the first loop the object
// prints, several layers up, got no support: the thin layers under it counted
// as carrying it and kept the support xy_gap away. The support must top out
// right under that first printed loop and cover its centreline.
TEST(SupportRegions, UmbrellaRimFirstPrintedLoopIsCarried) {
  const auto L = slice(load_mesh(curvy::test::shared_models_dir() / "umbrella.stl"));
  const SupportOptions o;
  const auto r = generate_support_regions(L, o);
  const size_t g = size_t(r.top_gap_layers);
  // The first layer whose printed islands include the rim (the canopy, ~39 mm across).
  size_t rim = SIZE_MAX;
  geo::ExPolygons canopy;
  for (size_t i = 0; i < L.size() && rim == SIZE_MAX; ++i)
    for (const auto& e : printed_islands(L[i].regions, o.min_printed_width_mm)) {
      const auto b = geo::bbox(e);
      if (geo::unscaled(b.max_x - b.min_x) > 35) {
        rim = i;
        canopy.push_back(e);
      }
    }
  ASSERT_NE(rim, SIZE_MAX);
  ASSERT_GT(rim, g + 1);
  // Thin rings of the canopy are sliced below it (what the object does not print).
  bool thin_below = false;
  for (const auto& e : L[rim - 1].regions) thin_below |= geo::unscaled(geo::bbox(e).max_x - geo::bbox(e).min_x) > 35;
  EXPECT_TRUE(thin_below);
  // The external perimeter's centreline, as a 0.1 mm band: covered by S of the contact layer.
  const auto centre = geo::offset_ex(canopy, -o.min_printed_width_mm / 2);
  ASSERT_FALSE(centre.empty());
  const auto band = geo::difference_ex(geo::offset_ex(centre, 0.05), geo::offset_ex(centre, -0.05));
  const auto& contact = r.layers[rim - 1 - g];
  const double covered = geo::area_mm2(geo::intersection_ex(band, contact.S));
  EXPECT_GT(covered, 0.95 * geo::area_mm2(band)) << "layer " << rim - 1 - g << " covers " << covered << " of "
                                                 << geo::area_mm2(band) << " mm^2 under the rim's first loop";
  // And S there carries the rim: it is in E^i (T^{i+1} is the printed rim).
  EXPECT_GT(geo::area_mm2(geo::intersection_ex(band, contact.E)), 0.95 * geo::area_mm2(band));
  // The gaps from what is printed, with the model sweep's tolerance (a real mesh: Clipper slivers).
  const GapViolations v = gap_violations(r, L, o);
  EXPECT_LT(v.near_overhang, 0.01);
  EXPECT_LT(v.away, 0.01);
  EXPECT_LT(v.top_gap, 0.01);
}

TEST(SupportRegions, EmptyInput) {
  EXPECT_TRUE(generate_support_regions({}, SupportOptions{}).layers.empty());
}
