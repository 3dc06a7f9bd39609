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
  Auto,     ///< Exact while it is cheap (SaliencyOptions::auto_exact_visits), else Bounded
  Exact,    ///< Every vertex sums over every vertex within its windows (work grows with density)
  Proxy,    ///< Every vertex sums over cell clusters a fixed share of each sigma (work per vertex bounded)
  Bounded,  ///< Proxy's sums, evaluated once per cell cluster of vertices and carried to each
            ///< vertex by the sums' gradient (work bounded per area, not per vertex)
};

/// Lee et al.'s centre scales {2, 3, 4, 5, 6} (out of line: GCC 12 at -O3 takes an
/// inlined initializer list here for a dangling pointer).
std::vector<double> default_saliency_scales();

/// Parameters of Lee et al.'s saliency; the defaults are the paper's.
struct SaliencyOptions {
  /// epsilon as a fraction of the bounding-box diagonal (Lee et al.: 0.3%).
  double epsilon_rel = 0.003;
  /// Centre scales sigma_i = k * epsilon; each level compares sigma_i with 2 sigma_i.
  std::vector<double> scales = default_saliency_scales();
  /// Gaussian window: neighbours within this many sigmas count (Lee et al.: 2).
  double window_sigmas = 2.0;
  SaliencyMethod method = SaliencyMethod::Auto;
  /// Proxy and Bounded: vertices are merged into cubic cells of this many sigmas per level
  /// (each cluster at its centroid, weighted by its vertex count), so a window
  /// holds about pi (window_sigmas / proxy_cell_sigmas)^2 clusters whatever the density.
  double proxy_cell_sigmas = 0.25;
  /// Bounded: vertices are merged into cubic cells of this many sigmas per level;
  /// the Gaussian average and its gradient are evaluated at each cell's centroid
  /// and each vertex of the cell gets value + gradient . offset. A cell holds
  /// (target_cell_sigmas * sigma / edge length)^2 vertices or so: where the mesh is
  /// dense, one evaluation serves many vertices. 0: every vertex on its own (Proxy).
  /// 0.35: Spearman's rho >= 0.99 against the exact sums on the shared models but
  /// the arc and the umbrella (0.95, 0.98); 0.5 is a fifth faster and 0.5% less close.
  double target_cell_sigmas = 0.35;
  /// Auto keeps the exact sums while they visit at most this many vertices in all
  /// (vertices x saliency_exact_neighbours; the umbrella's 45k vertices visit 96M,
  /// about 1 s of one core, 3x the bounded method's time), else takes Bounded.
  double auto_exact_visits = 1.5e8;
};

/// Signed mean curvature per vertex (positive on convex bumps for outward
/// normals): the cotangent Laplacian with mixed Voronoi areas (Meyer et al.
/// 2003). Isolated and degenerate vertices get 0.
std::vector<double> mean_curvature(const TriangleMesh& mesh);

/// How many vertices the exact sums visit per vertex, on average: those within the
/// widest window (radius window_sigmas * 2 * max(scales) * epsilon), counted around
/// 1024 vertices spread over the mesh (so a locally dense part counts as it costs).
double saliency_exact_neighbours(const TriangleMesh& mesh, const SaliencyOptions& opt = {});

/// Whether mesh_saliency computes on clusters (Proxy or Bounded; Auto unless the exact
/// sums are cheap, see auto_exact_visits).
bool saliency_uses_proxy(const TriangleMesh& mesh, const SaliencyOptions& opt = {});

/// Per-vertex saliency in [0, 1] (all 0 when the mesh has no curvature
/// variation, e.g. a box). Parallel; reports progress as "saliency".
std::vector<float> mesh_saliency(const TriangleMesh& mesh, const SaliencyOptions& opt = {},
                                 const Progress& progress = {});

}  // namespace curvy
