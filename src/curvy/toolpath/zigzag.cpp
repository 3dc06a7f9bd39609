#include "curvy/toolpath/zigzag.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "curvy/print/infill.hpp"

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

}  // namespace

std::vector<PathGroup> zigzag_support_layer(const SupportLayer& layer, const ZigzagOptions& opt) {
  std::vector<PathGroup> groups;
  if (layer.S.empty()) return groups;
  const double w = opt.width_mm;
  const bool first = layer.index == 0;
  ExtrusionPath base;
  base.role = ExtrusionRole::SupportMaterial;
  base.width_mm = w;
  base.height_mm = layer.height_mm;
  base.speed_mm_s = first ? std::min(opt.speed_mm_s, opt.first_layer_speed_mm_s) : opt.speed_mm_s;
  ExtrusionPath top = base;
  top.role = ExtrusionRole::SupportMaterialInterface;
  top.speed_mm_s = first ? std::min(opt.interface_speed_mm_s, opt.first_layer_speed_mm_s) : opt.interface_speed_mm_s;
  const double top_pitch = w / std::clamp(opt.interface_density, 0.05, 1.0);
  geo::Point pos{0, 0};
  for (const geo::ExPolygon& island : layer.S) {
    const geo::ExPolygons one{island};
    // Centre lines keep half a width inside S, so the bead stays in S (and xy_gap from the object).
    const geo::ExPolygons inner = geo::offset_ex(one, -w / 2);
    if (inner.empty()) continue;
    geo::ExPolygons dense, sparse = inner;
    if (!layer.interface.empty()) {
      dense = geo::intersection_ex(inner, layer.interface);
      if (!dense.empty()) sparse = geo::difference_ex(inner, dense);
    }
    PathGroup g;
    g.travel_area = one;
    append_zigzag(sparse, opt.angle_deg, opt.d_max_mm, opt.max_connect_pitches, base, pos, g.paths);
    append_zigzag(dense, opt.angle_deg + 90, top_pitch, opt.max_connect_pitches, top, pos, g.paths);
    if (!g.paths.empty()) groups.push_back(std::move(g));
  }
  return groups;
}

void add_zigzag_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                        const ZigzagOptions& opt, const Progress& progress) {
  const size_t n = std::min(layers.size(), support.layers.size());
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    progress.check();
    std::vector<PathGroup> groups = zigzag_support_layer(support.layers[i], opt);
    if (groups.empty()) return;
    auto& dst = layers[i].groups;
    // After the skirt (it opens the layer), before the object.
    auto at = std::find_if(dst.begin(), dst.end(), [](const PathGroup& pg) {
      return pg.paths.empty() || pg.paths.front().role != ExtrusionRole::Skirt;
    });
    dst.insert(at, std::make_move_iterator(groups.begin()), std::make_move_iterator(groups.end()));
  });
  progress("support", 1.0);
}

}  // namespace curvy
