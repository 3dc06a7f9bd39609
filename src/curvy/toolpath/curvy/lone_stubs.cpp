// Lone stubs (lone_stubs.hpp): dropped top down, after the joining.
#include "curvy/toolpath/curvy/lone_stubs.hpp"

#include <algorithm>

#include "curvy/geometry/segment_grid.hpp"

namespace curvy::curvy_phase {

namespace {

struct Box {
  Vec2d lo, hi;
  bool near(const Box& o, double r) const {
    return lo.x - r <= o.hi.x && o.lo.x - r <= hi.x && lo.y - r <= o.hi.y && o.lo.y - r <= hi.y;
  }
};

Box box_of(const std::vector<Vec2d>& pts) {
  Box b{pts.front(), pts.front()};
  for (const Vec2d& p : pts) {
    b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y)};
    b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y)};
  }
  return b;
}

// A layer's paths in mm, with their boxes: what the layer below may rest on.
struct Polylines {
  std::vector<std::vector<Vec2d>> pts;
  std::vector<Box> boxes;
  void add(const ExtrusionPath& e) {
    if (e.points.empty()) return;
    std::vector<Vec2d> v;
    v.reserve(e.points.size() + 1);
    for (const auto& p : e.points) v.push_back(geo::to_vec(p));
    if (e.closed) v.push_back(v.front());
    boxes.push_back(box_of(v));
    pts.push_back(std::move(v));
  }
};

bool rests_under(const std::vector<Vec2d>& stub, const Box& b, const Polylines& above, double r) {
  for (size_t k = 0; k < above.pts.size(); ++k) {
    if (!b.near(above.boxes[k], r)) continue;
    const auto& a = above.pts[k];
    if (a.size() == 1) {
      for (size_t j = 1; j < stub.size(); ++j)
        if (geo::segment_distance(stub[j - 1], stub[j], a[0], a[0]) < r) return true;
      continue;
    }
    for (size_t q = 1; q < a.size(); ++q)
      for (size_t j = 1; j < stub.size(); ++j)
        if (geo::segment_distance(stub[j - 1], stub[j], a[q - 1], a[q]) < r) return true;
  }
  return false;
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
    Polylines above;
    if (i + 1 < n && groups[i + 1])
      for (const PathGroup& g : *groups[i + 1])
        for (const ExtrusionPath& e : g.paths) above.add(e);
    const geo::ExPolygons& E = support.layers[i].E;
    const geo::ExPolygons near_e = E.empty() ? geo::ExPolygons{} : geo::offset_ex(E, opt.width_mm);
    std::vector<std::vector<uint8_t>> drop(groups[i]->size());
    for (size_t g = 0; g < groups[i]->size(); ++g) drop[g].assign((*groups[i])[g].paths.size(), 0);
    for (const auto& [g, k] : stubs) {
      const ExtrusionPath& e = (*groups[i])[g].paths[k];
      if (std::any_of(e.points.begin(), e.points.end(), [&](const geo::Point& p) { return geo::contains(near_e, p); }))
        continue;
      std::vector<Vec2d> v;
      for (const auto& p : e.points) v.push_back(geo::to_vec(p));
      if (rests_under(v, box_of(v), above, opt.width_mm)) continue;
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
