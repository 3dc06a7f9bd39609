// Lone stubs (lone_stubs.hpp): dropped top down, after the joining.
#include "curvy/toolpath/curvy/lone_stubs.hpp"

#include <algorithm>
#include <utility>

#include "curvy/geometry/polyline_segments.hpp"
#include "curvy/toolpath/curvy/layer_state.hpp"

namespace curvy::curvy_phase {

namespace {

// The paths of a layer as polylines (mm; loops closed): what the layer below may rest on.
Lines polylines_of(const std::vector<PathGroup>* groups) {
  Lines out;
  if (!groups) return out;
  for (const PathGroup& g : *groups)
    for (const ExtrusionPath& e : g.paths) {
      if (e.points.empty()) continue;
      out.push_back(to_lines({e.points}).front());
      if (e.closed) out.back().push_back(out.back().front());
    }
  return out;
}

// Whether a segment of `above` comes within r of the polyline `stub`.
bool rests_under(const std::vector<Vec2d>& stub, const geo::PolylineSegments& above, double r) {
  bool hit = false;
  for (size_t j = 1; j < stub.size() && !hit; ++j)
    above.grid.visit(stub[j - 1], stub[j], r, [&](uint32_t k) {
      const auto& s = above.segments[k];
      return hit = geo::segment_distance(stub[j - 1], stub[j], s.a, s.b) < r;
    });
  return hit;
}

}  // namespace

std::vector<size_t> drop_lone_stubs(const SupportResult& support, const LoneStubOptions& opt,
                                    std::vector<std::shared_ptr<const std::vector<PathGroup>>>& groups) {
  const size_t n = std::min(groups.size(), support.layers.size());
  std::vector<size_t> dropped(n, 0);
  for (size_t i = n; i-- > 0;) {
    if (!groups[i]) continue;
    // The stubs of this layer: base support paths (not interface), open, short.
    std::vector<std::pair<size_t, size_t>> stubs;  // (group, path)
    for (size_t g = 0; g < groups[i]->size(); ++g)
      for (size_t k = 0; k < (*groups[i])[g].paths.size(); ++k) {
        const ExtrusionPath& e = (*groups[i])[g].paths[k];
        if (e.role == ExtrusionRole::SupportMaterial && !e.closed && e.points.size() >= 2 && e.length_mm() < opt.stub_mm)
          stubs.push_back({g, k});
      }
    if (stubs.empty()) continue;
    const geo::PolylineSegments above(polylines_of(i + 1 < n ? groups[i + 1].get() : nullptr));
    const geo::ExPolygons& E = support.layers[i].E;
    const geo::ExPolygons near_e = E.empty() ? geo::ExPolygons{} : geo::offset_ex(E, opt.width_mm);
    std::vector<std::vector<uint8_t>> drop(groups[i]->size());
    for (size_t g = 0; g < groups[i]->size(); ++g) drop[g].assign((*groups[i])[g].paths.size(), 0);
    for (const auto& [g, k] : stubs) {
      const ExtrusionPath& e = (*groups[i])[g].paths[k];
      // On its segments, not its vertices: a straight stub of two points may cross a thin
      // part of E^i with both ends outside it.
      if (!near_e.empty() && !geo::intersection_polylines({e.points}, near_e).empty()) continue;
      if (rests_under(to_lines({e.points}).front(), above, opt.width_mm)) continue;
      drop[g][k] = 1;
      ++dropped[i];
    }
    // An island keeps at least its longest path: S^i holds it because something above
    // needs it, if not within a bead's width (the zigzag prints there too).
    for (size_t g = 0; g < groups[i]->size(); ++g) {
      const auto& paths = (*groups[i])[g].paths;
      if (paths.empty() || std::find(drop[g].begin(), drop[g].end(), uint8_t(0)) != drop[g].end()) continue;
      size_t longest = 0;
      for (size_t k = 1; k < paths.size(); ++k)
        if (paths[k].length_mm() > paths[longest].length_mm()) longest = k;
      drop[g][longest] = 0;
      --dropped[i];
    }
    if (dropped[i] == 0) continue;
    auto kept = std::make_shared<std::vector<PathGroup>>();
    for (size_t g = 0; g < groups[i]->size(); ++g) {
      PathGroup out;
      out.travel_area = (*groups[i])[g].travel_area;
      for (size_t k = 0; k < (*groups[i])[g].paths.size(); ++k)
        if (!drop[g][k]) out.paths.push_back((*groups[i])[g].paths[k]);
      if (!out.paths.empty()) kept->push_back(std::move(out));
    }
    groups[i] = std::move(kept);
  }
  return dropped;
}

}  // namespace curvy::curvy_phase
