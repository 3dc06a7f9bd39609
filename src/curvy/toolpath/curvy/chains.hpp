#pragma once
// Lines joined end to end into chains, as both the joining (connect_streamlines.cpp) and
// the healing of tracks (streamlines.cpp) assemble them.
#include <cstddef>
#include <vector>

namespace curvy::detail {

/// Line l has the ends 2l (front) and 2l + 1 (back); next_end[e] is the end joined to e,
/// or -1. Returns each chain as the ends its lines are entered by, in order (a line
/// entered by its back end runs reversed). Every line is in exactly one chain; a chain
/// that closes on itself is opened where the walk came back.
std::vector<std::vector<size_t>> chains_of(size_t n, const std::vector<long>& next_end);

}  // namespace curvy::detail
