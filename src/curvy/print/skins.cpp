#include "curvy/print/skins.hpp"

#include "curvy/geometry/culled_booleans.hpp"

namespace curvy {

namespace {

// The part of `region` not covered (`cover` null means nothing covers it).
geo::ExPolygons uncovered(const geo::ExPolygons& region, const geo::ExPolygons* cover) {
  if (cover == nullptr || cover->empty() || !geo::boxes_overlap(region, *cover)) return region;
  return geo::difference_ex(region, *cover);
}

// `base` plus the part of `region` inside `extra` (null: base unchanged).
geo::ExPolygons with_margin(geo::ExPolygons base, const geo::ExPolygons& region,
                            const geo::ExPolygons* extra) {
  if (extra == nullptr || extra->empty() || !geo::boxes_overlap(region, *extra)) return base;
  geo::ExPolygons add = geo::intersection_ex(region, *extra);
  if (add.empty()) return base;
  if (base.empty()) return add;
  return geo::union_ex(base, add);
}

geo::ExPolygons opened(const geo::ExPolygons& es, double width_mm) {
  if (es.empty()) return {};
  return geo::opening_ex(es, width_mm / 2);
}

}  // namespace

IslandSurfaces classify_surfaces(const geo::ExPolygons& infill, const SkinInputs& in,
                                 const SkinParams& p) {
  IslandSurfaces out;
  if (infill.empty()) return out;
  geo::ExPolygons bottom_solid, top_solid, exposed;
  if (in.bottom_enabled) {
    bottom_solid = with_margin(uncovered(infill, in.bottom_cover), infill, in.bottom_margin);
    if (in.below != nullptr && !bottom_solid.empty()) {
      out.bridge = geo::remove_small(opened(geo::difference_ex(bottom_solid, *in.below), p.solid_width_mm),
                                     p.min_bridge_area_mm2);
    }
  }
  if (in.top_enabled) {
    top_solid = with_margin(uncovered(infill, in.top_cover), infill, in.top_margin);
    if (!top_solid.empty()) {
      exposed = with_margin(uncovered(top_solid, in.above), infill, in.own_top_margin);
      if (!out.bridge.empty()) exposed = geo::difference_ex(exposed, out.bridge);
      out.top = opened(exposed, p.top_width_mm);
    }
  }
  geo::ExPolygons solid;
  if (!bottom_solid.empty() || !top_solid.empty()) {
    solid = bottom_solid.empty() ? top_solid
            : top_solid.empty()  ? bottom_solid
                                 : geo::union_ex(bottom_solid, top_solid);
    auto remove_bridge_and_top = [&] {
      if (!out.bridge.empty()) solid = geo::difference_ex(solid, out.bridge);
      if (!out.top.empty()) solid = geo::difference_ex(solid, out.top);
    };
    remove_bridge_and_top();
    if (p.narrow_solid_growth_mm > 0 && !solid.empty()) {
      const double g = p.narrow_solid_growth_mm;
      const geo::ExPolygons narrow = geo::difference_ex(solid, geo::opening_ex(solid, g));
      if (!narrow.empty()) {
        solid = geo::union_ex(solid, geo::intersection_ex(geo::offset_ex(narrow, g), infill));
        remove_bridge_and_top();
      }
    }
    solid = opened(solid, p.solid_width_mm);
  }
  // Everything else is sparse; small sparse pieces become solid (PrusaSlicer's
  // solid_infill_below_area).
  geo::ExPolygons taken = out.bridge;
  taken.insert(taken.end(), out.top.begin(), out.top.end());
  taken.insert(taken.end(), solid.begin(), solid.end());
  geo::ExPolygons sparse = taken.empty() ? infill : geo::difference_ex(infill, taken);
  geo::ExPolygons small;
  for (auto& e : sparse) {
    if (geo::area_mm2(e) < p.solid_infill_below_area_mm2) small.push_back(std::move(e));
    else out.sparse.push_back(std::move(e));
  }
  if (!small.empty()) solid = solid.empty() ? small : geo::union_ex(solid, small);
  out.solid = std::move(solid);
  return out;
}

}  // namespace curvy
