#pragma once
// One stable pose of `curvy orient --candidates` as JSON: the figures the CLI prints and
// the Studio's candidate list shows, in one place.
#include <cstddef>

#include <nlohmann/json.hpp>

#include "curvy/orient/orient.hpp"

namespace curvy {

/// The pose's angles, up vector, score and terms (support volume and contact, contact on
/// high Q, bed contact, height, tilt), facet area, centre-of-mass margin and tip angle.
nlohmann::ordered_json orient_candidate_json(const OrientCandidate& c, size_t rank);

}  // namespace curvy
