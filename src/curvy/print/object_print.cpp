#include "curvy/core/parallel.hpp"
#include "curvy/print/object_print.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "curvy/path/path_helpers.hpp"
#include "curvy/print/detail/geom.hpp"
#include "curvy/print/infill.hpp"
#include "curvy/print/ordering.hpp"
#include "curvy/print/perimeters.hpp"
#include "curvy/print/skins.hpp"

namespace curvy {

namespace {

using print_detail::flow_spacing_mm;

// Bridge line ends within this many bead widths of the layer below count as anchored.
constexpr double kBridgeAnchorWidths = 1.0;

/// Widths and speeds of one layer (the first layer overrides all of them).
struct LayerStyle {
  double h = 0.2;
  double w_ext = 0.45, w_per = 0.45, w_inf = 0.45, w_solid = 0.45, w_top = 0.40, w_skirt = 0.45;
  double v_ext = 30, v_per = 45, v_inf = 60, v_solid = 50, v_top = 30, v_bridge = 30, v_skirt = 30;
};

LayerStyle layer_style(const PrintOptions& o, size_t index, double height) {
  LayerStyle s;
  s.h = height;
  if (index == 0) {
    const double w = o.first_layer_width_mm, v = o.first_layer_speed;
    s.w_ext = s.w_per = s.w_inf = s.w_solid = s.w_top = s.w_skirt = w;
    s.v_ext = s.v_per = s.v_inf = s.v_solid = s.v_top = s.v_bridge = s.v_skirt = v;
    return s;
  }
  s.w_ext = o.external_perimeter_width_mm; s.w_per = o.perimeter_width_mm;
  s.w_inf = o.infill_width_mm; s.w_solid = o.solid_infill_width_mm;
  s.w_top = o.top_infill_width_mm; s.w_skirt = o.first_layer_width_mm;
  s.v_ext = o.external_perimeter_speed; s.v_per = o.perimeter_speed; s.v_inf = o.infill_speed;
  s.v_solid = o.solid_infill_speed; s.v_top = o.top_solid_infill_speed;
  s.v_bridge = o.bridge_speed; s.v_skirt = o.skirt_speed;
  return s;
}

ExtrusionPath style_path(ExtrusionRole role, double width, double height, double speed) {
  ExtrusionPath p;
  p.role = role; p.width_mm = width; p.height_mm = height; p.speed_mm_s = speed;
  return p;
}

/// Everything computed for the whole object, shared read-only by the per-layer work.
struct ObjectData {
  const std::vector<SliceLayer>* layers = nullptr;
  std::vector<std::vector<IslandPerimeters>> perimeters;  ///< per layer, per island
  std::vector<geo::ExPolygons> top_window, bottom_window;  ///< window intersections of slices
  /// Per layer, the exposed top / bottom grown by the external infill margin
  /// into the layer's fill area, and the unions over the top / bottom windows
  /// (all empty when the margin is 0).
  std::vector<geo::ExPolygons> top_grown, top_margin, bottom_margin;
};


// W[j] = slices j .. j+size-1 intersected (defined for j + size <= n).
std::vector<geo::ExPolygons> window_intersections(const std::vector<SliceLayer>& layers, int size,
                                                  const Progress& progress, double base, double weight) {
  const size_t n = layers.size();
  std::vector<geo::ExPolygons> w(n);
  if (size <= 0 || size_t(size) > n) return w;
  const size_t count = n - size_t(size) + 1;
  parallel_for_layers(count, progress, "toolpaths", base, weight, [&](size_t j) {
    geo::ExPolygons acc = layers[j].regions;
    for (int m = 1; m < size && !acc.empty(); ++m) acc = geo::intersection_ex(acc, layers[j + size_t(m)].regions);
    w[j] = std::move(acc);
  });
  return w;
}

// PrusaSlicer drops exposed slivers thinner than a tenth of the external
// perimeter width before growing the surfaces (detect_surfaces_type).
constexpr double kExposedOpeningWidths = 0.1;

// The layer's fill area (its islands' infill regions; islands are disjoint).
geo::ExPolygons fill_area(const std::vector<IslandPerimeters>& islands) {
  geo::ExPolygons out;
  for (const auto& ip : islands) out.insert(out.end(), ip.infill_area.begin(), ip.infill_area.end());
  return out;
}

// The part of fill_j not covered by `neighbour` (null: all of it), opened
// slightly, grown by margin_mm and clipped to fill_j again.
geo::ExPolygons grown_exposure(const geo::ExPolygons& fill, const geo::ExPolygons* neighbour,
                               double margin_mm, double opening_mm) {
  if (fill.empty()) return {};
  if (neighbour == nullptr) return fill;
  geo::ExPolygons exposed = geo::difference_ex(fill, *neighbour);
  if (!exposed.empty() && opening_mm > 0) exposed = geo::opening_ex(exposed, opening_mm / 2);
  if (exposed.empty()) return {};
  return geo::intersection_ex(geo::offset_ex(exposed, margin_mm, ClipperLib::jtSquare), fill);
}

// out[i] = union of grown[j] for j in [i - before, i + after] (clamped to the layers).
std::vector<geo::ExPolygons> window_unions(const std::vector<geo::ExPolygons>& grown, size_t before,
                                           size_t after, const Progress& progress, double base,
                                           double weight) {
  const size_t n = grown.size();
  std::vector<geo::ExPolygons> out(n);
  parallel_for_layers(n, progress, "toolpaths", base, weight, [&](size_t i) {
    geo::ExPolygons all;
    size_t pieces = 0;
    for (size_t j = i >= before ? i - before : 0; j <= std::min(n - 1, i + after); ++j) {
      if (grown[j].empty()) continue;
      all.insert(all.end(), grown[j].begin(), grown[j].end());
      ++pieces;
    }
    out[i] = pieces > 1 ? geo::union_ex(all) : std::move(all);
  });
  return out;
}

// Fills the margin fields of `d` (PrusaSlicer's process_external_surfaces).
void compute_margins(ObjectData& d, const PrintOptions& o, const Progress& progress) {
  const auto& L = *d.layers;
  const size_t n = L.size();
  const double margin = o.external_infill_margin_mm;
  if (!(margin > 0) || n == 0) return;
  const double opening = kExposedOpeningWidths * o.external_perimeter_width_mm;
  std::vector<geo::ExPolygons> bottom_grown;
  d.top_grown.resize(n);
  if (o.bottom_layers > 0) bottom_grown.resize(n);
  parallel_for_layers(n, progress, "toolpaths", 0.5, 0.05, [&](size_t j) {
    const geo::ExPolygons fill = fill_area(d.perimeters[j]);
    if (o.top_layers > 0) d.top_grown[j] = grown_exposure(fill, j + 1 < n ? &L[j + 1].regions : nullptr, margin, opening);
    // The first layer is solid throughout anyway.
    if (o.bottom_layers > 0 && j > 0) bottom_grown[j] = grown_exposure(fill, &L[j - 1].regions, margin, opening);
  });
  if (o.top_layers > 0) d.top_margin = window_unions(d.top_grown, 0, size_t(o.top_layers - 1), progress, 0.55, 0.05);
  else d.top_grown.clear();
  if (o.bottom_layers > 0)
    d.bottom_margin = window_unions(bottom_grown, size_t(o.bottom_layers - 1), 0, progress, 0.6, 0.05);
}

SkinInputs skin_inputs(const ObjectData& d, const PrintOptions& o, size_t i) {
  const auto& L = *d.layers;
  const size_t n = L.size();
  SkinInputs in;
  in.top_enabled = o.top_layers > 0;
  in.bottom_enabled = o.bottom_layers > 0;
  in.above = i + 1 < n ? &L[i + 1].regions : nullptr;
  in.below = i > 0 ? &L[i - 1].regions : nullptr;
  const size_t T = size_t(std::max(o.top_layers, 0)), B = size_t(std::max(o.bottom_layers, 0));
  in.top_cover = (T > 0 && i + 1 + T <= n) ? &d.top_window[i + 1] : nullptr;
  in.bottom_cover = (B > 0 && i >= B) ? &d.bottom_window[i - B] : nullptr;
  if (!d.top_margin.empty()) {
    in.top_margin = &d.top_margin[i];
    in.own_top_margin = &d.top_grown[i];
  }
  if (!d.bottom_margin.empty()) in.bottom_margin = &d.bottom_margin[i];
  return in;
}

/// Fills one region with chained rectilinear lines at pitch spacing_mm. Like
/// PrusaSlicer's FillRectilinear the lines end half a bead spacing (flow_spacing_mm)
/// inside the region, whose boundary already overlaps the perimeters.
void emit_fill(const geo::ExPolygons& region, const ExtrusionPath& style, double angle_deg,
               double spacing_mm, double flow_spacing, geo::Point& pos,
               std::vector<ExtrusionPath>& out) {
  if (region.empty()) return;
  const geo::ExPolygons inner = geo::offset_ex(region, -0.5 * flow_spacing);
  if (inner.empty()) return;
  const auto lines = rectilinear_lines(inner, angle_deg, spacing_mm);
  ChainParams cp;
  cp.line_spacing_mm = spacing_mm;
  for (auto& chain : chain_lines(lines, inner, cp, pos)) {
    ExtrusionPath p = style;
    p.points = std::move(chain);
    p.closed = false;
    out.push_back(std::move(p));
  }
}

/// The group of one island: perimeters (inner first, external last), then solid, bridge, sparse.
PathGroup island_group(const ObjectData& d, const PrintOptions& o, size_t i, const IslandPerimeters& ip,
                       const LayerStyle& st, geo::Point& pos) {
  PathGroup g;
  g.travel_area = ip.travel_area;
  for (size_t k = ip.loops.size(); k-- > 0;) {
    const bool ext = k == 0;
    append_loops(ip.loops[k],
                 style_path(ext ? ExtrusionRole::ExternalPerimeter : ExtrusionRole::Perimeter,
                            ext ? st.w_ext : st.w_per, st.h, ext ? st.v_ext : st.v_per),
                 pos, g.paths);
  }
  if (ip.infill_area.empty()) return g;
  SkinParams sp;
  sp.solid_width_mm = st.w_solid;
  sp.top_width_mm = st.w_top;
  sp.min_bridge_area_mm2 = o.min_bridge_area_mm2;
  sp.solid_infill_below_area_mm2 = o.solid_infill_below_area_mm2;
  sp.narrow_solid_growth_mm = std::max(0.0, o.narrow_solid_growth_widths) * st.w_solid;
  const IslandSurfaces s = classify_surfaces(ip.infill_area, skin_inputs(d, o, i), sp);
  const double turn = (i % 2 == 1) ? 90.0 : 0.0;
  const double s_solid = flow_spacing_mm(st.w_solid, st.h);
  emit_fill(s.solid, style_path(ExtrusionRole::SolidInfill, st.w_solid, st.h, st.v_solid),
            o.solid_infill_angle_deg + turn, s_solid, s_solid, pos, g.paths);
  const double s_top = flow_spacing_mm(st.w_top, st.h);
  emit_fill(s.top, style_path(ExtrusionRole::TopSolidInfill, st.w_top, st.h, st.v_top),
            o.solid_infill_angle_deg + turn, s_top, s_top, pos, g.paths);
  if (!s.bridge.empty()) {
    const auto& below = (*d.layers)[i - 1].regions;
    for (const auto& piece : s.bridge) {
      const geo::ExPolygons one{piece};
      // Only the layer below near this piece matters; clipping keeps the anchor tests cheap.
      geo::BBox2 b = geo::bbox(piece);
      const geo::Coord m = geo::scaled(2 * st.w_solid);
      geo::Path box{{b.min_x - m, b.min_y - m}, {b.max_x + m, b.min_y - m}, {b.max_x + m, b.max_y + m},
                    {b.min_x - m, b.max_y + m}};
      const geo::ExPolygons near_below = geo::intersection_ex(below, {geo::ExPolygon{box, {}}});
      const double ang = best_bridge_angle(one, near_below, s_solid, kBridgeAnchorWidths * st.w_solid);
      emit_fill(one, style_path(ExtrusionRole::BridgeInfill, st.w_solid, st.h, st.v_bridge), ang,
                s_solid, s_solid, pos, g.paths);
    }
  }
  if (o.infill_density > 0) {
    const double s_flow = flow_spacing_mm(st.w_inf, st.h);
    emit_fill(s.sparse, style_path(ExtrusionRole::InternalInfill, st.w_inf, st.h, st.v_inf),
              o.infill_angle_deg + turn, s_flow / std::min(o.infill_density, 1.0), s_flow, pos,
              g.paths);
  }
  return g;
}

/// Skirt loops around the convex hull of the first layer, outermost first.
PathGroup skirt_group(const std::vector<SliceLayer>& layers, const PrintOptions& o, const LayerStyle& st,
                      geo::Point& pos) {
  PathGroup g;
  const geo::Path hull = print_detail::convex_hull(layers.front().regions);
  if (hull.size() < 3) return g;
  const geo::ExPolygons base{geo::ExPolygon{hull, {}}};
  const double s = flow_spacing_mm(st.w_skirt, st.h);
  for (int k = o.skirt_loops - 1; k >= 0; --k) {
    const double dist = o.skirt_distance_mm + st.w_skirt / 2 + double(k) * s;
    append_loops(geo::offset_ex(base, dist, ClipperLib::jtRound),
                 style_path(ExtrusionRole::Skirt, st.w_skirt, st.h, st.v_skirt), pos, g.paths);
  }
  return g;
}

LayerToolpaths build_layer(const ObjectData& d, const PrintOptions& o, size_t i) {
  const SliceLayer& L = (*d.layers)[i];
  LayerToolpaths out;
  out.index = L.index;
  out.print_z = L.print_z;
  out.height_mm = L.height();
  const LayerStyle st = layer_style(o, i, L.height());
  // Layers are built in parallel, so each starts from the bed origin (seams
  // then line up on the side nearest it, like an aligned seam).
  geo::Point pos{0, 0};
  if (o.skirt_loops > 0 && int(i) < o.skirt_height_layers) {
    PathGroup sk = skirt_group(*d.layers, o, layer_style(o, 0, (*d.layers)[0].height()), pos);
    for (auto& p : sk.paths) { p.height_mm = st.h; p.speed_mm_s = st.v_skirt; }
    if (!sk.paths.empty()) out.groups.push_back(std::move(sk));
  }
  const auto& islands = d.perimeters[i];
  std::vector<char> done(islands.size(), 0);
  for (size_t n = 0; n < islands.size(); ++n) {
    size_t best = 0;
    double bd = 1e300;
    for (size_t k = 0; k < islands.size(); ++k) {
      if (done[k]) continue;
      const double dd = distance2_to_contour(L.regions[k], pos);
      if (dd < bd) { bd = dd; best = k; }
    }
    done[best] = 1;
    PathGroup g = island_group(d, o, i, islands[best], st, pos);
    if (!g.paths.empty()) out.groups.push_back(std::move(g));
  }
  return out;
}

}  // namespace

std::vector<LayerToolpaths> generate_object_toolpaths(const std::vector<SliceLayer>& layers,
                                                      const PrintOptions& opt,
                                                      const Progress& progress) {
  const size_t n = layers.size();
  std::vector<LayerToolpaths> out(n);
  if (n == 0) return out;
  ObjectData d;
  d.layers = &layers;
  d.perimeters.resize(n);
  parallel_for_layers(n, progress, "toolpaths", 0.0, 0.3, [&](size_t i) {
    PerimeterParams pp;
    pp.loops = opt.perimeters;
    const LayerStyle st = layer_style(opt, i, layers[i].height());
    pp.external_width_mm = st.w_ext;
    pp.width_mm = st.w_per;
    pp.solid_infill_width_mm = st.w_solid;
    pp.height_mm = st.h;
    pp.infill_overlap = opt.infill_overlap;
    auto& islands = d.perimeters[i];
    islands.reserve(layers[i].regions.size());
    for (const auto& e : layers[i].regions) islands.push_back(make_island_perimeters(e, pp));
  });
  d.top_window = window_intersections(layers, opt.top_layers, progress, 0.3, 0.1);
  d.bottom_window = opt.bottom_layers == opt.top_layers
                        ? d.top_window
                        : window_intersections(layers, opt.bottom_layers, progress, 0.4, 0.1);
  compute_margins(d, opt, progress);
  parallel_for_layers(n, progress, "toolpaths", 0.65, 0.35, [&](size_t i) { out[i] = build_layer(d, opt, i); });
  progress("toolpaths", 1.0);
  return out;
}

}  // namespace curvy
