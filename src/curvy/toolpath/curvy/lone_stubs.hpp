#pragma once
// Lone stubs: support paths, as printed, shorter than a stub that carry nothing.
//
// A short path with nothing on it is a fin that stands alone (0.4 mm thick, a few mm
// long), and a travel of its own on every layer. The rim's notches cut such crumbs from
// the level sets, and the xy gap leaves slivers of S^i that lie under no part of the
// object (a teapot's foot, below its belly: a comb of hooks). Paths that carry the object
// (within a bead width of E^i) or a support path of the layer above stay, so a column
// that is needed is kept whole down to the bed.
//
// The pass runs over the joined layers top down, after everything else: whether a stub
// carries anything depends on what the layer above kept, and the joining runs in
// parallel. Only whole paths go, never a piece of a joined one, so no new stub appears.
// An island keeps at least its longest path (S^i holds it for a reason the bead-width
// test may not see; the zigzag prints there too).
// It reads only the layers' final paths, so an incremental run equals a fresh one.
#include <cstddef>
#include <memory>
#include <vector>

#include "curvy/path/toolpaths.hpp"
#include "curvy/support/support_regions.hpp"

namespace curvy::curvy_phase {

struct LoneStubOptions {
  double stub_mm = 3.0;   ///< a path shorter than this is a stub (ConnectOptions::stub_mm)
  double width_mm = 0.4;  ///< reach of "carries": a support bead's width
};

/// `groups[i]`: layer i's support paths (null: none). Returns, per layer, how many paths
/// were dropped; the groups of a layer that lost any are replaced.
std::vector<size_t> drop_lone_stubs(const SupportResult& support, const LoneStubOptions& opt,
                                    std::vector<std::shared_ptr<const std::vector<PathGroup>>>& groups);

}  // namespace curvy::curvy_phase
