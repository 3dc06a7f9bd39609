#pragma once
// Incremental runs of the curvy pattern (curvy_zigzag.hpp, "Incremental runs"): what a
// run keeps for the next, and which layers a change of Q reaches.
#include <memory>
#include <vector>

#include "curvy/toolpath/curvy/layer_state.hpp"
#include "curvy/toolpath/density.hpp"

namespace curvy {

struct CurvyCache::State {
  std::vector<float> q;              // the Q the layers were made with (zero-filled like the run's)
  std::vector<size_t> order;         // the support layers, bottom up
  size_t vertices = 0, faces = 0;
  std::vector<size_t> debug_layers;
  double phase_h = 0;                // the stripes placement's lattice
  CurvyOptions opt;                  // the options the layers were made with (debug_layers empty)
  std::vector<std::shared_ptr<const curvy_phase::LayerState>> layers;   // per layer index
  std::vector<std::shared_ptr<const curvy_phase::LayerFields>> fields;  // per layer index
  std::vector<std::shared_ptr<const std::vector<float>>> density;       // D^i per layer index, for the fields' grid
  std::shared_ptr<const curvy_phase::StackOwners> stack;               // the stripes placement's lookahead (reads no Q)
};

namespace curvy_phase {

/// The layers (by index) a change from `old_q` to `new_q` reaches directly: those whose
/// slab holds a face with a changed vertex; every layer when Q was or becomes uniform
/// (D ≡ Q then, with or without faces in the slab).
std::vector<uint8_t> layers_touched(const TriangleMesh& mesh, const std::vector<float>& old_q,
                                    const std::vector<float>& new_q, const QualitySlabs& slabs,
                                    const std::vector<size_t>& order, size_t n, bool old_uniform);

bool is_uniform(const std::vector<float>& q);

/// Whether `old` was made on the same inputs as a run over `order` (bottom up) on `mesh`
/// with `q` and `opt` (the options compared whole but for the debug layers, which only
/// choose what is kept for pictures; the geometry by sizes only: whoever holds the cache
/// clears it when the geometry changes).
bool same_inputs(const CurvyCache::State& old, const std::vector<size_t>& order, const TriangleMesh& mesh,
                 const std::vector<float>& q, size_t n, const CurvyOptions& opt);
/// `opt` as a cache keeps it: without its debug layers.
CurvyOptions cached_options(const CurvyOptions& opt);

}  // namespace curvy_phase
}  // namespace curvy
