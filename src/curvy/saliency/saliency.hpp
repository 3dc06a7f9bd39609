#pragma once
// Mesh saliency (Lee, Varshney, Jacobs 2005) as the starting quality field Q
// of the paper's Sec. 3.2 ("Collecting User Preferences"): salient regions are
// where the surface should print well, before the user paints over them.
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// How the Gaussian averages are computed.
enum class SaliencyMethod {
  Auto,   ///< Proxy on dense meshes (see SaliencyOptions::auto_proxy_neighbours), else Exact
  Exact,  ///< Every vertex sums over every vertex within its windows (work grows with density)
  Proxy,  ///< Every vertex sums over cell clusters a fixed share of each sigma (bounded work)
};

/// Parameters of Lee et al.'s saliency; the defaults are the paper's.
struct SaliencyOptions {
  /// epsilon as a fraction of the bounding-box diagonal (Lee et al.: 0.3%).
  double epsilon_rel = 0.003;
  /// Centre scales sigma_i = k * epsilon; each level compares sigma_i with 2 sigma_i.
  std::vector<double> scales = {2, 3, 4, 5, 6};
  /// Gaussian window: neighbours within this many sigmas count (Lee et al.: 2).
  double window_sigmas = 2.0;
  SaliencyMethod method = SaliencyMethod::Auto;
  /// Proxy: vertices are merged into cubic cells of this many sigmas per level
  /// (each cluster at its centroid, weighted by its vertex count), so a window
  /// holds about pi (window_sigmas / proxy_cell_sigmas)^2 clusters whatever the density.
  double proxy_cell_sigmas = 0.25;
  /// Auto takes the proxy when the exact sums would visit more than this many
  /// vertices per vertex (saliency_exact_neighbours). The proxy visits ~7000
  /// clusters per vertex (8 sigmas), in long vectorised runs, whatever the
  /// density; measured break-even: ~2000 (a 300k-face icosphere: exact 4.9 s,
  /// proxy 3.2 s CPU). The bunny (~1400) keeps the exact sums.
  double auto_proxy_neighbours = 2000;
};

/// Signed mean curvature per vertex (positive on convex bumps for outward
/// normals): the cotangent Laplacian with mixed Voronoi areas (Meyer et al.
/// 2003). Isolated and degenerate vertices get 0.
std::vector<double> mean_curvature(const TriangleMesh& mesh);

/// About how many vertices the exact sums visit per vertex: those in the widest
/// window's disc (radius window_sigmas * 2 * max(scales) * epsilon) on the surface.
double saliency_exact_neighbours(const TriangleMesh& mesh, const SaliencyOptions& opt = {});

/// Whether mesh_saliency computes on the proxy (Proxy, or Auto on a dense mesh).
bool saliency_uses_proxy(const TriangleMesh& mesh, const SaliencyOptions& opt = {});

/// Per-vertex saliency in [0, 1] (all 0 when the mesh has no curvature
/// variation, e.g. a box). Parallel; reports progress as "saliency".
std::vector<float> mesh_saliency(const TriangleMesh& mesh, const SaliencyOptions& opt = {},
                                 const Progress& progress = {});

}  // namespace curvy
