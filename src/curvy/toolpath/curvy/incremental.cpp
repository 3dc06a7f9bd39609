#include "curvy/toolpath/curvy/incremental.hpp"

#include <algorithm>

namespace curvy::curvy_phase {

std::vector<uint8_t> layers_touched(const TriangleMesh& mesh, const std::vector<float>& old_q,
                                    const std::vector<float>& new_q, const QualitySlabs& slabs,
                                    const std::vector<size_t>& order, size_t n, bool old_uniform) {
  std::vector<uint8_t> out(n, 0);
  std::vector<uint8_t> vchanged(new_q.size(), 0);
  bool any = false;
  for (size_t v = 0; v < new_q.size(); ++v)
    if (old_q[v] != new_q[v]) vchanged[v] = 1, any = true;
  if (!any) return out;
  if (old_uniform || slabs.uniform()) {
    for (size_t i : order) out[i] = 1;
    return out;
  }
  std::vector<uint8_t> fmarked(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& fc = mesh.faces[f];
    fmarked[f] = vchanged[fc[0]] || vchanged[fc[1]] || vchanged[fc[2]];
  }
  const std::vector<uint8_t> ks = slabs.slabs_with_faces(fmarked);
  for (size_t k = 0; k < order.size(); ++k) out[order[k]] = ks[k];
  return out;
}

bool is_uniform(const std::vector<float>& q) {
  return std::all_of(q.begin(), q.end(), [&](float v) { return v == q.front(); });
}

CurvyOptions cached_options(const CurvyOptions& opt) {
  CurvyOptions o = opt;
  o.debug_layers.clear();
  return o;
}

bool same_inputs(const CurvyCache::State& old, const std::vector<size_t>& order, const TriangleMesh& mesh,
                 const std::vector<float>& q, size_t n, const CurvyOptions& opt) {
  return old.order == order && old.vertices == mesh.vertices.size() && old.faces == mesh.faces.size() &&
         old.q.size() == q.size() && old.layers.size() == n && old.opt == cached_options(opt);
}

}  // namespace curvy::curvy_phase
