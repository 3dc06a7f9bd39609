#include "curvy/toolpath/zigzag.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "curvy/path/path_helpers.hpp"

namespace curvy {

namespace {

// Lines of `region` at `angle_deg` and `pitch_mm`, zigzagged along its boundary,
// appended as open paths with `style`; `pos` is where the nozzle is.
void append_zigzag(const geo::ExPolygons& region, double angle_deg, double pitch_mm, double connect_pitches,
                   const ExtrusionPath& style, geo::Point& pos, std::vector<ExtrusionPath>& out) {
  if (region.empty()) return;
  const auto lines = rectilinear_lines(region, angle_deg, pitch_mm);
  if (lines.empty()) return;
  ChainParams cp;
  cp.line_spacing_mm = pitch_mm;
  cp.max_connect_factor = connect_pitches;
  for (auto& pts : chain_lines(lines, region, cp, pos)) {
    ExtrusionPath p = style;
    p.points = std::move(pts);
    out.push_back(std::move(p));
  }
}

// Thin parts (see zigzag.hpp): narrower than this they are numerical slivers
// of the booleans, not support; smaller in area than kThinMinAreaWidths line
// widths squared they are the chips an acute corner leaves beside the zigzag.
constexpr double kThinMinWidthMm = 0.04;
constexpr double kThinMinAreaWidths = 1.0;
// The part the zigzag covers is grown this much more than the half width it
// was shrunk by, so the seam between it and a thin part leaves no hairline.
constexpr double kThinSlackMm = 0.01;

// The parts of `island` too thin for a zigzag line (its opening by w/2 misses
// them), each dropped if thinner than kThinMinWidthMm or smaller than the chip area.
geo::ExPolygons thin_parts(const geo::ExPolygons& island, const geo::ExPolygons& inner, double w) {
  geo::ExPolygons thin = inner.empty() ? island : geo::difference_ex(island, geo::offset_ex(inner, w / 2 + kThinSlackMm));
  geo::ExPolygons keep;
  for (auto& piece : geo::remove_small(thin, kThinMinAreaWidths * w * w))
    if (!geo::offset_ex(geo::ExPolygons{piece}, -kThinMinWidthMm / 2).empty()) keep.push_back(std::move(piece));
  return keep;
}

// One line along a thin part's middle, without a medial axis: the part shrunk
// until it is almost a line (by w/4, else w/8, ... while it vanishes) and its
// outline printed as closed loops at half width. A strip of width t < w shrunk
// by s leaves t - 2s < w/2, so the loop's two sides run that close and two
// half-width beads make one line of width w over the strip's middle (the
// material of one line, as CuraEngine prints a region too thin for its pattern).
void append_thin(const geo::ExPolygons& thin, double w, const ExtrusionPath& style, const ExtrusionPath& dense_style,
                 const geo::ExPolygons& interface, std::vector<ExtrusionPath>& out) {
  for (const auto& piece : thin) {
    const geo::ExPolygons one{piece};
    geo::ExPolygons core;
    for (double s = w / 4; s >= kThinMinWidthMm / 4 && core.empty(); s /= 2) core = geo::offset_ex(one, -s);
    if (core.empty()) core = one;
    const bool dense = !interface.empty() &&
                       2 * geo::area_mm2(geo::intersection_ex(one, interface)) > geo::area_mm2(one);
    for (const auto& e : core) {
      geo::Paths rings{e.contour};
      rings.insert(rings.end(), e.holes.begin(), e.holes.end());
      for (auto& ring : rings) {
        if (ring.size() < 2) continue;
        ExtrusionPath p = dense ? dense_style : style;
        p.width_mm = w / 2;
        p.closed = true;
        p.points = std::move(ring);
        out.push_back(std::move(p));
      }
    }
  }
}

}  // namespace

void append_zigzag_lines(const geo::ExPolygons& region, double angle_deg, double pitch_mm, double connect_pitches,
                         const ExtrusionPath& style, geo::Point& pos, std::vector<ExtrusionPath>& out) {
  append_zigzag(region, angle_deg, pitch_mm, connect_pitches, style, pos, out);
}

std::pair<ExtrusionPath, ExtrusionPath> support_styles(const SupportLayer& layer, const ZigzagOptions& opt) {
  const bool first = layer.index == 0;
  ExtrusionPath base;
  base.role = ExtrusionRole::SupportMaterial;
  base.width_mm = opt.width_mm;
  base.height_mm = layer.height_mm;
  base.speed_mm_s = first ? std::min(opt.speed_mm_s, opt.first_layer_speed_mm_s) : opt.speed_mm_s;
  ExtrusionPath top = base;
  top.role = ExtrusionRole::SupportMaterialInterface;
  top.speed_mm_s = first ? std::min(opt.interface_speed_mm_s, opt.first_layer_speed_mm_s) : opt.interface_speed_mm_s;
  return {base, top};
}

void append_interface_lines(const geo::ExPolygons& dense, const ZigzagOptions& opt, const ExtrusionPath& top,
                            geo::Point& pos, std::vector<ExtrusionPath>& out) {
  const double top_pitch = opt.width_mm / std::clamp(opt.interface_density, 0.05, 1.0);
  append_zigzag(dense, opt.angle_deg + 90, top_pitch, opt.max_connect_pitches, top, pos, out);
}

void append_thin_support(const geo::ExPolygon& island, const geo::ExPolygons& inner, const SupportLayer& layer,
                         double w, const ExtrusionPath& base, const ExtrusionPath& top, std::vector<ExtrusionPath>& out) {
  const geo::ExPolygons one{island};
  append_thin(thin_parts(one, inner, w), w, base, top, layer.interface, out);
}

void insert_support_groups(LayerToolpaths& layer, std::vector<PathGroup> groups) {
  if (groups.empty()) return;
  auto& dst = layer.groups;
  auto at = std::find_if(dst.begin(), dst.end(), [](const PathGroup& pg) {
    return pg.paths.empty() || pg.paths.front().role != ExtrusionRole::Skirt;
  });
  dst.insert(at, std::make_move_iterator(groups.begin()), std::make_move_iterator(groups.end()));
}

std::vector<PathGroup> zigzag_support_layer(const SupportLayer& layer, const ZigzagOptions& opt) {
  std::vector<PathGroup> groups;
  if (layer.S.empty()) return groups;
  const double w = opt.width_mm;
  const auto [base, top] = support_styles(layer, opt);
  geo::Point pos{0, 0};
  for (const geo::ExPolygon& island : layer.S) {
    const geo::ExPolygons one{island};
    // Centre lines keep half a width inside S, so the bead stays in S (and xy_gap from the object).
    const geo::ExPolygons inner = geo::offset_ex(one, -w / 2);
    geo::ExPolygons dense, sparse = inner;
    if (!inner.empty() && !layer.interface.empty()) {
      dense = geo::intersection_ex(inner, layer.interface);
      if (!dense.empty()) sparse = geo::difference_ex(inner, dense);
    }
    PathGroup g;
    g.travel_area = one;
    append_zigzag(sparse, opt.angle_deg, opt.d_max_mm, opt.max_connect_pitches, base, pos, g.paths);
    append_interface_lines(dense, opt, top, pos, g.paths);
    append_thin_support(island, inner, layer, w, base, top, g.paths);
    if (!g.paths.empty()) groups.push_back(std::move(g));
  }
  return groups;
}

std::vector<std::vector<PathGroup>> zigzag_support(const SupportResult& support, const ZigzagOptions& opt,
                                                   const Progress& progress) {
  std::vector<std::vector<PathGroup>> out(support.layers.size());
  tbb::parallel_for(size_t(0), out.size(), [&](size_t i) {
    progress.check();
    out[i] = zigzag_support_layer(support.layers[i], opt);
  });
  progress("support", 1.0);
  return out;
}

void add_zigzag_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                        const ZigzagOptions& opt, const Progress& progress) {
  std::vector<std::vector<PathGroup>> groups = zigzag_support(support, opt, progress);
  const size_t n = std::min(layers.size(), groups.size());
  for (size_t i = 0; i < n; ++i) insert_support_groups(layers[i], std::move(groups[i]));
}

}  // namespace curvy
