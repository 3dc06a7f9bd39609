#pragma once
// The orientation step of the pipeline (paper Sec. 3.3): the optimum made to fit the
// printer's build volume (the optimiser's options from settings: options.hpp).
#include "curvy/core/progress.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy {

/// For the pipeline (orient.mode = auto): optimises the placed mesh, rotates
/// it and drops and centres it again on the bed (scale 1, up z). When the
/// optimum does not fit the build volume, the lowest-cost orientation on a 5°
/// grid of (alpha, beta) that fits is taken instead and `note` says so; throws
/// Error(BadInput) only when no orientation fits.
OrientResult orient_placed_mesh(TriangleMesh& mesh, const std::vector<float>& quality, const Settings& s,
                                const Progress& progress = {});

}  // namespace curvy
