#pragma once
// Mesh saliency (Lee, Varshney, Jacobs 2005) as the starting quality field Q
// of the paper's Sec. 3.2 ("Collecting User Preferences"): salient regions are
// where the surface should print well, before the user paints over them.
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// Parameters of Lee et al.'s saliency; the defaults are the paper's.
struct SaliencyOptions {
  /// epsilon as a fraction of the bounding-box diagonal (Lee et al.: 0.3%).
  double epsilon_rel = 0.003;
  /// Centre scales sigma_i = k * epsilon; each level compares sigma_i with 2 sigma_i.
  std::vector<double> scales = {2, 3, 4, 5, 6};
  /// Gaussian window: neighbours within this many sigmas count (Lee et al.: 2).
  double window_sigmas = 2.0;
};

/// Signed mean curvature per vertex (positive on convex bumps for outward
/// normals): the cotangent Laplacian with mixed Voronoi areas (Meyer et al.
/// 2003). Isolated and degenerate vertices get 0.
std::vector<double> mean_curvature(const TriangleMesh& mesh);

/// Per-vertex saliency in [0, 1] (all 0 when the mesh has no curvature
/// variation, e.g. a box). Parallel; reports progress as "saliency".
std::vector<float> mesh_saliency(const TriangleMesh& mesh, const SaliencyOptions& opt = {},
                                 const Progress& progress = {});

}  // namespace curvy
