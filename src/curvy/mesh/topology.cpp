// Building the mesh topology: three counting sorts, no comparison sort, so the
// cost is O(V + F) whatever the vertex valences (a CAD fan of 1000 faces
// around one vertex costs no more than anything else).
#include "curvy/mesh/topology.hpp"

#include <algorithm>
#include <string>

#include "curvy/core/error.hpp"

namespace curvy {

namespace {

/// Stable counting sort of `items` by key(item) in [0, n_keys).
template <class Key>
std::vector<uint32_t> counting_sort(const std::vector<uint32_t>& items, size_t n_keys, Key key) {
  std::vector<uint32_t> start(n_keys + 1, 0);
  for (const uint32_t i : items) ++start[key(i) + 1];
  for (size_t k = 0; k < n_keys; ++k) start[k + 1] += start[k];
  std::vector<uint32_t> out(items.size());
  for (const uint32_t i : items) out[start[key(i)]++] = i;
  return out;
}

}  // namespace

MeshTopology::MeshTopology(const std::vector<Face>& faces, size_t vertex_count) : faces_(faces) {
  const size_t nf = faces_.size(), ns = 3 * nf;
  if (ns > UINT32_MAX) throw Error(ErrorKind::BadInput, "mesh has too many faces (" + std::to_string(nf) + ")");
  for (size_t f = 0; f < nf; ++f)
    for (const uint32_t v : faces_[f])
      if (v >= vertex_count)
        throw Error(ErrorKind::BadInput, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                                             " but the mesh has " + std::to_string(vertex_count) +
                                             " vertices; validate the mesh first");

  // Vertex -> corners (ascending, so faces in order).
  corner_start_.assign(vertex_count + 1, 0);
  for (const Face& t : faces_)
    for (const uint32_t v : t) ++corner_start_[v + 1];
  for (size_t v = 0; v < vertex_count; ++v) corner_start_[v + 1] += corner_start_[v];
  corners_.resize(ns);
  {
    std::vector<uint32_t> fill(corner_start_.begin(), corner_start_.end() - 1);
    for (uint32_t c = 0; c < ns; ++c) corners_[fill[faces_[c / 3][c % 3]]++] = c;
  }

  // Sides sorted by (lo, hi, side): by hi, then stably by lo.
  std::vector<uint32_t> lo(ns), hi(ns), sides(ns);
  for (uint32_t s = 0; s < ns; ++s) {
    lo[s] = std::min(side_tail(s), side_head(s));
    hi[s] = std::max(side_tail(s), side_head(s));
    sides[s] = s;
  }
  edge_sides_ = counting_sort(counting_sort(sides, vertex_count, [&](uint32_t s) { return hi[s]; }), vertex_count,
                              [&](uint32_t s) { return lo[s]; });

  side_edge_.resize(ns);
  edge_start_.clear();
  for (uint32_t i = 0; i < ns; ++i) {
    const uint32_t s = edge_sides_[i], p = i > 0 ? edge_sides_[i - 1] : 0;
    if (i == 0 || lo[s] != lo[p] || hi[s] != hi[p]) edge_start_.push_back(i);
    side_edge_[s] = uint32_t(edge_start_.size() - 1);
  }
  edge_start_.push_back(uint32_t(ns));
  for (uint32_t e = 0; e < edge_count(); ++e) {
    boundary_edges_ += edge_kind(e) == EdgeKind::Boundary ? 1 : 0;
    non_manifold_edges_ += edge_kind(e) == EdgeKind::NonManifold ? 1 : 0;
  }
}

size_t MeshTopology::isolated_vertex_count() const {
  size_t n = 0;
  for (size_t v = 0; v < vertex_count(); ++v) n += corner_start_[v] == corner_start_[v + 1] ? 1 : 0;
  return n;
}

std::array<uint32_t, 2> MeshTopology::edge_vertices(uint32_t e) const {
  const uint32_t s = edge_sides_[edge_start_[e]];
  const uint32_t a = side_tail(s), b = side_head(s);
  return {std::min(a, b), std::max(a, b)};
}

}  // namespace curvy
