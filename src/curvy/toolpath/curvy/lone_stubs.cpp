// Lone stubs (lone_stubs.hpp): dropped top down, after the joining.
#include "curvy/toolpath/curvy/lone_stubs.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "curvy/geometry/bucket_grid.hpp"
#include "curvy/geometry/segment_grid.hpp"

namespace curvy::curvy_phase {

namespace {

// The support paths of a layer as segments (mm) in a bucket grid: what the layer below may
// rest on.
class Above {
 public:
  explicit Above(const std::vector<PathGroup>* groups) {
    if (!groups) return;
    Vec2d lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const PathGroup& g : *groups)
      for (const ExtrusionPath& e : g.paths) {
        std::vector<Vec2d> v;
        for (const auto& p : e.points) v.push_back(geo::to_vec(p));
        if (e.closed && !v.empty()) v.push_back(v.front());
        if (v.size() == 1) v.push_back(v.front());
        for (size_t k = 1; k < v.size(); ++k) segs_.push_back({v[k - 1], v[k]});
      }
    if (segs_.empty()) return;
    for (const auto& [a, b] : segs_) {
      lo = {std::min({lo.x, a.x, b.x}), std::min({lo.y, a.y, b.y})};
      hi = {std::max({hi.x, a.x, b.x}), std::max({hi.y, a.y, b.y})};
    }
    grid_.emplace(lo, hi, kCellMm);
    for (uint32_t k = 0; k < segs_.size(); ++k) {
      const auto& [a, b] = segs_[k];
      grid_->add(k, {std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)});
    }
  }
  // Whether a segment of these paths comes within r of the polyline `stub`.
  bool near(const std::vector<Vec2d>& stub, double r) const {
    if (!grid_) return false;
    bool hit = false;
    for (size_t j = 1; j < stub.size() && !hit; ++j) {
      const Vec2d a = stub[j - 1], b = stub[j];
      grid_->visit({std::min(a.x, b.x) - r, std::min(a.y, b.y) - r}, {std::max(a.x, b.x) + r, std::max(a.y, b.y) + r},
                   [&](uint32_t k) { return hit = geo::segment_distance(a, b, segs_[k].first, segs_[k].second) < r; });
    }
    return hit;
  }

 private:
  static constexpr double kCellMm = 2.0;
  std::vector<std::pair<Vec2d, Vec2d>> segs_;
  std::optional<geo::BucketGrid<>> grid_;
};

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
    const Above above(i + 1 < n ? groups[i + 1].get() : nullptr);
    const geo::ExPolygons& E = support.layers[i].E;
    const geo::ExPolygons near_e = E.empty() ? geo::ExPolygons{} : geo::offset_ex(E, opt.width_mm);
    std::vector<std::vector<uint8_t>> drop(groups[i]->size());
    for (size_t g = 0; g < groups[i]->size(); ++g) drop[g].assign((*groups[i])[g].paths.size(), 0);
    for (const auto& [g, k] : stubs) {
      const ExtrusionPath& e = (*groups[i])[g].paths[k];
      // On its segments, not its vertices: a straight stub of two points may cross a thin
      // part of E^i with both ends outside it.
      if (!near_e.empty() && !geo::intersection_polylines({e.points}, near_e).empty()) continue;
      std::vector<Vec2d> v;
      for (const auto& p : e.points) v.push_back(geo::to_vec(p));
      if (above.near(v, opt.width_mm)) continue;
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
