#include "curvy/core/parallel.hpp"
#include "curvy/support/support_regions.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "curvy/core/vec.hpp"
#include "curvy/geometry/culled_booleans.hpp"

namespace curvy {

namespace {

using geo::difference_near;
using geo::intersection_near;
using geo::near_box;
using geo::union_near;

// Slices are simplified to 0.01 mm (SliceOptions::simplify_tolerance_mm), so two
// layers of a vertical wall may differ by about that much: differences below
// this are noise, never overhang (matters only when h·tan(phi_t) is tiny).
constexpr double kOverhangNoiseMm = 0.02;
// The grown-back overhang is made this much wider so the strips of neighbouring
// layers overlap instead of touching (CuraEngine adds 50 micrometres for the same reason).
constexpr double kStripOverlapMm = 0.005;
// The closing (which fills gaps between columns under the object) works on the columns
// simplified this much: it adds only what it fills, unioned with the exact columns, so
// its own outline needs no finer detail, and offsetting the simplified outline costs a
// quarter less of the whole stage (bunny, one core).
constexpr double kClosingSimplifyMm = 0.02;
// Round joins of the support's offsets follow the arc to within 0.02 mm (the
// object's perimeters keep geo::kArcToleranceMm, 0.005): a support outline printed
// with 0.4 mm lines 0.7 mm off the object needs no finer, and the arcs of the grown
// contacts go down every column, through every boolean of the trim and the pattern
// below, where finer arcs cost time in every one.
constexpr double kSupportArcToleranceMm = 0.02;
geo::ExPolygons grow_round(const geo::ExPolygons& es, double delta_mm) {
  return geo::offset_ex(es, delta_mm, ClipperLib::jtRound, 3.0, kSupportArcToleranceMm);
}

// The regular layer height (layer 0 may differ): what gaps are rounded against.
double regular_layer_height(const std::vector<SliceLayer>& L) {
  return L.size() > 1 ? L[1].height() : L.front().height();
}

// shadow[k] = union of the slices 0..k: what a column from above layer k would
// meet on its way to the bed (for build_plate_only).
std::vector<geo::ExPolygons> shadows_from_below(const std::vector<geo::ExPolygons>& P) {
  std::vector<geo::ExPolygons> shadow(P.size());
  geo::ExPolygons acc;
  for (size_t k = 0; k < P.size(); ++k) {
    acc = acc.empty() ? P[k] : geo::union_ex(acc, P[k]);
    shadow[k] = acc;
  }
  return shadow;
}

// The grown contacts `grown` of one layer joined along the edge of the layer
// `carried` they hold up: the belt around `carried` (within contact_expansion
// outside it) up to contact_bridge from the grown contacts, where a piece of it
// touches two or more of them (a piece touching one would only run on beside a
// wall the object below already carries).
geo::ExPolygons bridge_contacts(const geo::ExPolygons& grown, const geo::ExPolygons& carried,
                                const SupportOptions& opt) {
  if (grown.size() < 2 || carried.empty()) return grown;
  const geo::ExPolygons near_carried = geo::near_box(carried, geo::bbox(grown), opt.contact_bridge_mm);
  const geo::ExPolygons belt = geo::difference_ex(
      grow_round(near_carried, opt.contact_expansion_mm), near_carried);
  const geo::ExPolygons pieces = geo::difference_ex(
      geo::intersection_ex(belt, grow_round(grown, opt.contact_bridge_mm)), grown);
  constexpr double kTouchMm = 0.01;  // a piece cut from `grown` touches it along the cut
  geo::ExPolygons joins;
  for (const auto& piece : pieces) {
    const geo::ExPolygons touch = geo::offset_ex(geo::ExPolygons{piece}, kTouchMm);
    const geo::BBox2 tb = geo::bbox(touch);
    int touched = 0;
    for (const auto& e : grown)
      if (geo::bbox(e).overlaps(tb) && !geo::intersection_ex(touch, geo::ExPolygons{e}).empty()) ++touched;
    if (touched >= 2) joins.push_back(piece);
  }
  return joins.empty() ? grown : geo::union_ex(grown, joins);
}

size_t hole_count(const geo::ExPolygons& es) {
  size_t n = 0;
  for (const auto& e : es) n += e.holes.size();
  return n;
}

}  // namespace

bool SupportResult::empty() const {
  return std::all_of(layers.begin(), layers.end(), [](const SupportLayer& l) { return l.S.empty(); });
}

int gap_layers(double gap_mm, double layer_height_mm) {
  if (gap_mm <= 0 || layer_height_mm <= 0) return 0;
  // Halves round up; the epsilon keeps 0.3 / 0.2 (1.4999... in doubles) a half.
  constexpr double kHalfEps = 1e-9;
  return static_cast<int>(std::floor(gap_mm / layer_height_mm + 0.5 + kHalfEps));
}

geo::ExPolygons layer_overhang(const geo::ExPolygons& below, const geo::ExPolygons& layer, double dz_mm,
                               double phi_t_deg) {
  if (layer.empty() || phi_t_deg >= 90.0) return {};
  if (below.empty()) return layer;
  const double reach = std::max(dz_mm * std::tan(deg_to_rad(phi_t_deg)), kOverhangNoiseMm);
  const geo::ExPolygons basic = geo::difference_ex(layer, geo::offset_ex(below, reach));
  if (basic.empty()) return {};
  // Grow back inside the layer: the whole step of the wall, as CuraEngine's "full overhang".
  return geo::intersection_ex(layer, geo::offset_ex(basic, reach + kStripOverlapMm));
}

geo::ExPolygons printed_islands(const geo::ExPolygons& regions, double min_width_mm) {
  if (min_width_mm <= 0) return regions;
  geo::ExPolygons out;
  for (const auto& e : regions)
    if (!geo::offset_ex(geo::ExPolygons{e}, -min_width_mm / 2).empty()) out.push_back(e);
  return out;
}

geo::ExPolygons wall_keep_out(const geo::ExPolygons& here, const geo::ExPolygons& overhang_above,
                              double xy_gap_mm, double xy_gap_overhang_mm) {
  if (here.empty()) return {};
  const double near_gap = std::min(xy_gap_overhang_mm, xy_gap_mm);
  const auto grow = [](const geo::ExPolygons& es, double d) { return d > 0 ? geo::offset_ex(es, d) : es; };
  if (overhang_above.empty() || near_gap >= xy_gap_mm) return grow(here, xy_gap_mm);
  // Full distance from the parts of the slice farther than xy_gap from the
  // overhang, the small one from all of it: a point of S closer than xy_gap to
  // the object is then within 2 xy_gap of the overhang above.
  geo::ExPolygons out = grow(here, near_gap);
  // Round joins: a miter would reach up to 3 xy_gap beyond a sharp corner of the overhang.
  const geo::ExPolygons far = difference_near(here, grow_round(overhang_above, xy_gap_mm));
  const geo::ExPolygons far_out = grow(far, xy_gap_mm);
  out.insert(out.end(), far_out.begin(), far_out.end());
  return out;
}

SupportResult generate_support_regions(const std::vector<SliceLayer>& L, const SupportOptions& opt,
                                       const Progress& progress) {
  SupportResult r;
  const size_t n = L.size();
  r.layers.resize(n);
  if (n == 0) return r;
  const double h = regular_layer_height(L);
  r.top_gap_layers = gap_layers(opt.z_gap_mm, h);
  r.bottom_gap_layers = gap_layers(opt.bottom_z_gap_mm, h);
  const size_t g = size_t(r.top_gap_layers);

  // P[i]: what the object prints of slice i. An island too thin for a
  // perimeter (the knife edge of the umbrella's rim, 0.05 mm wide at its first
  // layer) carries nothing: were it counted, the layers above would rest on it
  // and the first printed loop of the rim would get no support; nor does it
  // keep support away (the rim's loop would then lie beside the support).
  std::vector<geo::ExPolygons> P(n);
  parallel_for_layers(n, progress, "support", 0.0, 0.1,
                      [&](size_t i) { P[i] = printed_islands(L[i].regions, opt.min_printed_width_mm); });
  // Per layer, independent: the overhang (layer rule).
  parallel_for_layers(n, progress, "support", 0.1, 0.4, [&](size_t i) {
    SupportLayer& s = r.layers[i];
    s.index = L[i].index;
    s.print_z = L[i].print_z;
    s.height_mm = L[i].height();
    // Layer 0 rests on the bed (the face rule's kOnBedTolMm case).
    if (i > 0) s.overhang = layer_overhang(P[i - 1], P[i], L[i].slice_z - L[i - 1].slice_z, opt.overhang_angle_deg);
  });

  // contact[k]: overhangs whose support tops out at layer k (the object layer
  // k+1+g rests on it across the g empty gap layers). An overhang within g+1
  // layers of the bed needs none: the bed is that close.
  std::vector<geo::ExPolygons> contact(n);
  const auto shadow = opt.build_plate_only ? shadows_from_below(P) : std::vector<geo::ExPolygons>{};
  // Per layer, independent: each reads only the overhang and the slice above it.
  parallel_for_layers(n > g + 1 ? n - g - 1 : 0, progress, "support", 0.4, 0.1, [&](size_t k) {
    contact[k] = r.layers[k + 1 + g].overhang;
    // Grown before projecting down: the keep-outs of the trim below take the
    // object back out (the parts over the object's own slices go with them).
    if (opt.contact_expansion_mm > 0 && !contact[k].empty()) {
      // Round joins: the grown area stays within contact_expansion of the overhang (a miter reaches 3x at sharp corners).
      contact[k] = grow_round(contact[k], opt.contact_expansion_mm);
      // Grown overhangs end contact_expansion past the object below (the T's
      // post): join those near each other along the carried layer's edge,
      // within that layer grown by the expansion (never farther out).
      if (opt.contact_bridge_mm > 0) contact[k] = bridge_contacts(contact[k], P[k + 1 + g], opt);
    }
    if (opt.build_plate_only && !contact[k].empty()) contact[k] = geo::difference_ex(contact[k], shadow[k]);
  });

  // Top-down, the one sequential part: alive[k] is the union of the support
  // columns reaching down to layer k; a column ends where it meets the object.
  // above[k] is the outline of the object layers the support of layer k may carry.
  // The two chains are independent of each other: run side by side (each is serial).
  std::vector<geo::ExPolygons> alive(n), above(n);
  progress.check();
  tbb::parallel_invoke(
      [&] {
        geo::ExPolygons acc;
        for (size_t k = n; k-- > 0;) {
          if (!contact[k].empty()) acc = union_near(acc, contact[k]);
          if (acc.empty()) continue;
          acc = difference_near(acc, P[k]);
          alive[k] = acc;
        }
      },
      [&] {
        // For every layer (read only where a column is alive; a copy is cheap next to the union).
        geo::ExPolygons outline;
        for (size_t k = n; k-- > 0;) {
          if (k + 1 + g < n) outline = union_near(outline, P[k + 1 + g]);
          above[k] = outline;
        }
      });
  progress("support", 0.75);
  // Per layer, independent again: trim to the gaps and name the parts.
  const size_t gb = size_t(r.bottom_gap_layers);
  parallel_for_layers(n, progress, "support", 0.75, 0.25, [&](size_t k) {
    if (alive[k].empty()) return;
    // Only the object's polygons near the support take part (bbox culling).
    const geo::BBox2 box = geo::bbox(alive[k]);
    const double reach = opt.xy_gap_mm + std::max(opt.closing_radius_mm, 0.0) + 0.01;
    const geo::ExPolygons here = near_box(P[k], box, reach);
    // The xy rule (CuraEngine's "Z overrides X/Y"): the object of the layers
    // k+1 .. k+1+g (through the top gap to the layer S^k carries) where it sticks
    // out beyond layer k is an overhang right above; walls within xy_gap of it
    // keep only xy_gap_overhang, so a column under a slope reaches up to its
    // contact layer instead of being cut 2-4 layers below it. Elsewhere xy_gap.
    geo::ExPolygons overhang_above;
    if (opt.xy_gap_overhang_mm < opt.xy_gap_mm) {
      for (size_t m = k + 1; m < n && m <= k + 1 + g; ++m) {
        const auto a = near_box(P[m], box, reach + opt.xy_gap_mm);
        overhang_above.insert(overhang_above.end(), a.begin(), a.end());
      }
      // Matters within xy_gap of `here`: subtract every slice polygon near that zone.
      if (!overhang_above.empty())
        overhang_above = difference_near(geo::union_ex(overhang_above), near_box(P[k], box, reach + opt.xy_gap_mm));
    }
    geo::ExPolygons keep_out = wall_keep_out(here, overhang_above, opt.xy_gap_mm, opt.xy_gap_overhang_mm);
    // Top gap: nothing inside the object's slices of the gap layers above (an
    // overhang flatter than 45 degrees steps out more than xy_gap_overhang per
    // layer); bottom_z_gap: nothing in the gap layers right above an upward
    // surface (the slices just below).
    for (size_t m = k + 1; m < n && m <= k + g; ++m) {
      const auto a = near_box(P[m], box, reach);
      keep_out.insert(keep_out.end(), a.begin(), a.end());
    }
    for (size_t m = k >= gb ? k - gb : 0; m < k; ++m) {
      const auto below = near_box(P[m], box, reach);
      keep_out.insert(keep_out.end(), below.begin(), below.end());
    }
    geo::ExPolygons S = alive[k];
    // Closing adds only within the outline above; the columns themselves (with
    // their contact expansion beyond that outline) all stay.
    if (opt.closing_radius_mm > 0)
      S = union_near(intersection_near(geo::closing_ex(geo::simplify(S, kClosingSimplifyMm), opt.closing_radius_mm), above[k]),
                     alive[k]);
    const geo::ExPolygons cut = difference_near(S, keep_out);
    S = geo::remove_small(cut, opt.min_area_mm2);
    // Dropping small holes may fill one an object passes through: take it out
    // again (only then: S lies outside keep_out), and drop the slivers that cut leaves
    // and the islands whose area net of their holes is small (remove_small judged the
    // contour alone: a thin ring round a pillar of the object).
    if (!S.empty()) {
      if (hole_count(S) < hole_count(cut)) S = difference_near(S, keep_out);
      std::erase_if(S, [&](const geo::ExPolygon& e) { return geo::area_mm2(e) < opt.min_area_mm2; });
    }
    SupportLayer& s = r.layers[k];
    s.S = std::move(S);
    if (s.S.empty()) return;
    if (k + 1 + g < n) {
      s.T_above = P[k + 1 + g];
      s.E = intersection_near(s.S, s.T_above);
      if (!s.E.empty()) {
        // The slice T^{i+1} rests on (the top gap's highest, or S^i's own layer).
        s.object_under = near_box(P[k + g], geo::bbox(s.E), kObjectUnderReachMm);
        s.E_free = s.object_under.empty() ? s.E
                                          : difference_near(s.E, geo::offset_ex(s.object_under, opt.min_printed_width_mm));
      }
      s.C = difference_near(s.S, s.T_above);
    } else {
      s.C = s.S;
    }
    if (opt.interface_layers > 0) {
      // Dense where the object is within interface_layers above the top gap
      // (CuraEngine's roof): under slopes, xy_gap trims a column's top below its
      // contact layer, so "the layers under a contact" would miss most of it.
      geo::ExPolygons over;
      const geo::BBox2 sb = geo::bbox(s.S);
      for (size_t m = k + 1; m < n && m <= k + g + size_t(opt.interface_layers); ++m)
        over = union_near(over, near_box(P[m], sb, 0.0));
      // The contact expansion around the object above is the top of the support
      // too: grown, only the parts sticking out beyond this layer's slice (S
      // keeps out of that slice anyway; grown, a wall would reach the columns beside it).
      // Joined along the object's edge as the contacts are (bridge_contacts).
      if (!over.empty() && opt.contact_expansion_mm > 0) {
        const geo::ExPolygons carried = over;
        over = difference_near(over, near_box(P[k], sb, 0.0));
        if (!over.empty()) over = geo::offset_ex(over, opt.contact_expansion_mm + 0.01);
        if (!over.empty() && opt.contact_bridge_mm > 0) over = bridge_contacts(over, carried, opt);
      }
      if (!over.empty()) s.interface = intersection_near(s.S, over);
    }
  });
  progress("support", 1.0);
  return r;
}

}  // namespace curvy
