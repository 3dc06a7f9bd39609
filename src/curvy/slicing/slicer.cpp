#include "curvy/slicing/slicer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "curvy/core/error.hpp"
#include "curvy/mesh/topology.hpp"

namespace curvy {

namespace {

// Chain ends closer than this are the same point (micrometres); only used
// when joining open chains, never for the topological chaining itself.
constexpr double kSameEndUm = 1.0;

/// A segment of one triangle's cut: from the crossing of edge `from` to that of edge `to`.
struct Segment {
  uint32_t from_edge, to_edge;
  Vec2d a, b;
};

Vec2d edge_point(const Vec3d& below, const Vec3d& above, double z) {
  const double t = (z - below.z) / (above.z - below.z);
  return {below.x + t * (above.x - below.x), below.y + t * (above.y - below.y)};
}

/// The cut of face f at height z, oriented so the material is on the left
/// (outer contours counter-clockwise). A vertex at exactly z counts as above.
bool cut_face(const TriangleMesh& mesh, const MeshTopology& topo, uint32_t f, double z, Segment& s) {
  const Face& t = mesh.faces[f];
  const Vec3d* v[3] = {&mesh.vertices[t[0]], &mesh.vertices[t[1]], &mesh.vertices[t[2]]};
  const bool above[3] = {v[0]->z >= z, v[1]->z >= z, v[2]->z >= z};
  const int n_above = int(above[0]) + int(above[1]) + int(above[2]);
  if (n_above == 0 || n_above == 3) return false;
  // The lone vertex: the one whose side differs from the other two.
  int a = 0;
  for (int k = 0; k < 3; ++k)
    if ((n_above == 1) == above[k]) a = k;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  const uint32_t e_ab = topo.side_edge(f * 3 + uint32_t(a)), e_ca = topo.side_edge(f * 3 + uint32_t(c));
  // Points computed from (below, above) endpoints so both faces of an edge agree bitwise.
  auto pt = [&](int i, int j) { return above[i] ? edge_point(*v[j], *v[i], z) : edge_point(*v[i], *v[j], z); };
  const Vec2d p_ab = pt(a, b), p_ca = pt(c, a);
  if (n_above == 1) {
    s = {e_ab, e_ca, p_ab, p_ca};  // lone vertex above: from edge (a,b) to edge (c,a)
  } else {
    s = {e_ca, e_ab, p_ca, p_ab};  // lone vertex below: from edge (c,a) to edge (a,b)
  }
  return true;
}

struct Chains {
  std::vector<std::vector<Vec2d>> closed, open;
};

/// Follows segments through shared edges. `slot` is scratch of size edge count, all -1.
Chains chain_segments(const std::vector<Segment>& segs, std::vector<int32_t>& slot) {
  for (size_t i = 0; i < segs.size(); ++i) slot[segs[i].from_edge] = int32_t(i);
  std::vector<char> used(segs.size(), 0);
  std::vector<int32_t> has_pred(segs.size(), 0);
  for (const auto& s : segs)
    if (slot[s.to_edge] >= 0) has_pred[size_t(slot[s.to_edge])] = 1;
  Chains out;
  auto walk = [&](size_t start, bool from_open_start) {
    std::vector<Vec2d> pts;
    size_t i = start;
    pts.push_back(segs[i].a);
    bool closed = false;
    while (true) {
      used[i] = 1;
      pts.push_back(segs[i].b);
      const int32_t n = slot[segs[i].to_edge];
      if (n < 0) break;
      if (size_t(n) == start) { closed = true; break; }
      if (used[size_t(n)]) break;
      i = size_t(n);
    }
    if (closed && !from_open_start) {
      pts.pop_back();  // last point equals the first
      out.closed.push_back(std::move(pts));
    } else {
      out.open.push_back(std::move(pts));
    }
  };
  // Open chains first (starting where nothing leads in), then the loops.
  for (size_t i = 0; i < segs.size(); ++i)
    if (!used[i] && !has_pred[i]) walk(i, true);
  for (size_t i = 0; i < segs.size(); ++i)
    if (!used[i]) walk(i, false);
  for (const auto& s : segs) slot[s.from_edge] = -1;
  return out;
}

double dist(const Vec2d& a, const Vec2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// Joins open chains end-to-start (nearest within max_gap), closing each into a loop.
void close_open_chains(Chains& ch, double max_gap_mm, SliceReport& rep) {
  auto& open = ch.open;
  std::vector<char> done(open.size(), 0);
  for (size_t i = 0; i < open.size(); ++i) {
    if (done[i]) continue;
    done[i] = 1;
    std::vector<Vec2d> loop = open[i];
    while (true) {
      const Vec2d end = loop.back();
      if (dist(end, loop.front()) <= kSameEndUm / geo::kUnitsPerMm) break;
      size_t best = open.size();
      double best_d = max_gap_mm;
      for (size_t j = 0; j < open.size(); ++j)
        if (!done[j] && dist(end, open[j].front()) < best_d) { best_d = dist(end, open[j].front()); best = j; }
      if (best == open.size() || dist(end, loop.front()) < best_d) break;  // close on itself
      done[best] = 1;
      loop.insert(loop.end(), open[best].begin(), open[best].end());
    }
    if (loop.size() >= 3) {
      ++rep.open_chains_closed;
      ch.closed.push_back(std::move(loop));
    } else {
      ++rep.open_chains_dropped;
    }
  }
  open.clear();
}

geo::ExPolygons loops_to_regions(const std::vector<std::vector<Vec2d>>& loops, const SliceOptions& opt) {
  geo::Paths rings;
  rings.reserve(loops.size());
  for (const auto& l : loops) {
    geo::Path p;
    p.reserve(l.size());
    for (const auto& q : l) {
      const geo::Point ip = geo::to_point(q);
      if (p.empty() || p.back() != ip) p.push_back(ip);
    }
    while (p.size() > 1 && p.front() == p.back()) p.pop_back();
    if (p.size() >= 3) rings.push_back(std::move(p));
  }
  if (opt.simplify_tolerance_mm > 0) rings = geo::simplify_rings(rings, opt.simplify_tolerance_mm);
  // Positive winding: overlapping shells unite, holes (clockwise) subtract.
  geo::ExPolygons regions = geo::union_ex(rings, ClipperLib::pftPositive);
  return geo::remove_small(regions, opt.min_area_mm2);
}

}  // namespace

std::vector<SliceLayer> layer_schedule(double height_mm, const SliceOptions& opt) {
  if (!(opt.first_layer_height_mm > 0) || !(opt.layer_height_mm > 0))
    throw Error(ErrorKind::BadSettings, "layer heights must be positive");
  std::vector<SliceLayer> layers;
  if (!(height_mm > 0)) return layers;
  // PrusaSlicer's rule: a layer exists when its mid-height lies inside the object.
  double bottom = 0, top = opt.first_layer_height_mm;
  while (true) {
    const double mid = 0.5 * (bottom + top);
    if (!layers.empty() && mid >= height_mm) break;
    SliceLayer l;
    l.index = layers.size();
    l.bottom_z = bottom;
    l.print_z = top;
    l.slice_z = std::min(mid, height_mm);
    layers.push_back(std::move(l));
    bottom = top;
    top = bottom + opt.layer_height_mm;
  }
  return layers;
}

SliceResult slice_mesh(const TriangleMesh& mesh, const SliceOptions& opt, const Progress& progress) {
  SliceResult res;
  const BBox3d box = mesh.bbox();
  if (mesh.faces.empty() || box.empty()) throw Error(ErrorKind::BadInput, "cannot slice an empty mesh");
  res.layers = layer_schedule(box.max.z - std::min(0.0, box.min.z), opt);
  const size_t n_layers = res.layers.size();
  const MeshTopology topo(mesh);  // segments are chained through the mesh edges they cross

  // Bucket faces by the layers whose cutting plane they span.
  std::vector<std::vector<uint32_t>> buckets(n_layers);
  auto layer_at = [&](double z) {  // index of the first layer with slice_z >= z
    auto it = std::lower_bound(res.layers.begin(), res.layers.end(), z,
                               [](const SliceLayer& l, double zz) { return l.slice_z < zz; });
    return size_t(it - res.layers.begin());
  };
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    const double z0 = std::min({mesh.vertices[t[0]].z, mesh.vertices[t[1]].z, mesh.vertices[t[2]].z});
    const double z1 = std::max({mesh.vertices[t[0]].z, mesh.vertices[t[1]].z, mesh.vertices[t[2]].z});
    // planes z with z0 < z <= z1 (a vertex on the plane counts as above)
    for (size_t i = layer_at(std::nextafter(z0, std::numeric_limits<double>::infinity()));
         i < n_layers && res.layers[i].slice_z <= z1; ++i)
      buckets[i].push_back(f);
  }

  std::atomic<size_t> closed_chains{0}, dropped_chains{0};
  progress("slicing", 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n_layers), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<int32_t> slot(topo.edge_count(), -1);
    std::vector<Segment> segs;
    for (size_t i = r.begin(); i != r.end(); ++i) {
      if (progress.cancel && progress.cancel->cancelled()) return;
      SliceLayer& layer = res.layers[i];
      segs.clear();
      Segment s{};
      for (uint32_t f : buckets[i])
        if (cut_face(mesh, topo, f, layer.slice_z, s)) segs.push_back(s);
      Chains ch = chain_segments(segs, slot);
      SliceReport rep;
      if (!ch.open.empty()) close_open_chains(ch, opt.close_gap_mm, rep);
      closed_chains += rep.open_chains_closed;
      dropped_chains += rep.open_chains_dropped;
      layer.regions = loops_to_regions(ch.closed, opt);
    }
  });
  progress.check();
  progress("slicing", 1);
  res.report.layers = n_layers;
  res.report.open_chains_closed = closed_chains;
  res.report.open_chains_dropped = dropped_chains;
  return res;
}

}  // namespace curvy
