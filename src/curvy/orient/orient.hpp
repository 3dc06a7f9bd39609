#pragma once
// Quality-aware build orientation, the paper's Sec. 3.3 ("Selecting the Build
// Orientation"), eq. 1-2: rotate the placed model by V_r = R_x(beta) R_z(alpha) V
// and minimise sum_j kappa_j, where kappa_j = 0 for faces that need no support
// (mesh/overhang.hpp: -n_z <= sin phi_t, or resting on the bed) and
// (1 - omega) A_j + omega A_j q_j^(1/p) otherwise.
//
// The cost depends on the angles only through the model's "up" direction
// d = R^T e_z = (sin b sin a, sin b cos a, cos b): every rotated z is d . v.
#include <cstdint>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy {

enum class OrientMethod {
  Anneal,  ///< simulated annealing, as in the paper (plus the resting-face directions)
  Global,  ///< deterministic: Fibonacci sphere + resting faces, then pattern search
  Both     ///< both, the lower cost wins
};

/// Options of the orientation optimiser; defaults follow the settings schema.
struct OrientOptions {
  double omega = 1.0;               ///< eq. 1 weight: 0 = support area only, 1 = quality only
  double p = 1.0;                   ///< eq. 1 penalty exponent (q^(1/p))
  double overhang_angle_deg = 45;   ///< phi_t, from the build direction
  OrientMethod method = OrientMethod::Anneal;
  int iterations = 4000;            ///< annealing evaluations
  uint64_t seed = 1;                ///< annealing random seed
  int sphere_directions = 1000;     ///< global stage: Fibonacci sphere size
  int resting_faces = 256;          ///< directions that put the largest flat faces down
  int threshold_clusters = 32;      ///< heaviest normal clusters whose threshold circles are intersected
  int refine_starts = 6;            ///< global stage: best candidates refined by pattern search
};

/// The optimiser's options from settings (orient.*, support.overhang_angle_deg).
OrientOptions orient_options(const Settings& s);

/// d = R^T e_z: the model direction that ends up pointing +Z.
Vec3d orient_up_direction(double alpha, double beta);
/// Angles (alpha in [-pi, pi], beta in [0, pi]) whose up direction is `up` (normalised here).
void orient_angles_from_up(const Vec3d& up, double& alpha, double& beta);
/// R_x(beta) R_z(alpha) p.
Vec3d orient_rotate(double alpha, double beta, const Vec3d& p);
/// Rotates every vertex (about the origin; re-place the mesh afterwards).
void orient_rotate_mesh(TriangleMesh& mesh, double alpha, double beta);

/// Eq. 1-2 precomputed for fast evaluation: unit normals, centroids and face
/// weights (1 - omega) A_j + omega A_j q_j^(1/p); each evaluation takes one dot
/// product per vertex (lowest point) and per face. Thread-safe; deterministic.
class OrientObjective {
 public:
  /// `quality` per vertex in [0, 1]; empty means Q = 0 everywhere. Throws
  /// Error(BadInput) when its size is not the vertex count.
  OrientObjective(const TriangleMesh& mesh, const std::vector<float>& quality, double omega, double p,
                  double overhang_angle_deg);
  /// sum_j kappa_j(alpha, beta), eq. 2's objective.
  double operator()(double alpha, double beta) const;
  /// The same for an up direction (unit vector).
  double at_up(const Vec3d& up) const;
  size_t faces() const { return w_.size(); }
  /// Unit normals and areas, shared with the candidate search.
  const std::vector<double>& weights() const { return w_; }
  Vec3d unit_normal(size_t f) const { return {nx_[f], ny_[f], nz_[f]}; }
  double area(size_t f) const { return area_[f]; }

 private:
  double eval_chunk(size_t b, size_t e, const Vec3d& d, double zmin) const;
  const TriangleMesh* mesh_;
  // Exact data in double, positions relative to the bounding-box centre
  // (translation does not change the cost; it keeps float copies precise).
  std::vector<double> vx_, vy_, vz_;             // vertices (SoA)
  std::vector<double> nx_, ny_, nz_, cx_, cy_, cz_, w_, area_;  // per face
  // Float copies for the fast pass (half the memory traffic); faces near a
  // decision boundary are re-tested exactly in double.
  std::vector<float> fnx_, fny_, fnz_, fcx_, fcy_, fcz_;
  double sin_phi_ = 0;
};

/// What the optimiser found.
struct OrientResult {
  double alpha = 0, beta = 0;    ///< radians; cost = objective(alpha, beta)
  double cost = 0;               ///< objective at the returned angles
  double cost_initial = 0;       ///< objective at alpha = beta = 0 (the placed orientation)
  size_t evaluations = 0;        ///< objective evaluations
  double seconds = 0;
  std::string method;            ///< "anneal", "global", or "both:<winner>"
  double anneal_cost = -1, global_cost = -1;        ///< per method when run (-1: not run)
  double anneal_seconds = 0, global_seconds = 0;
};

/// Minimises eq. 2 over alpha in [-pi, pi], beta in [0, pi]. Never returns a
/// cost above cost_initial. Reports progress as "orient".
OrientResult optimize_orientation(const TriangleMesh& mesh, const std::vector<float>& quality,
                                  const OrientOptions& opt, const Progress& progress = {});

/// For the pipeline (orient.mode = auto): optimises the placed mesh, rotates
/// it and drops and centres it again on the bed (scale 1, up z). Throws
/// Error(BadInput) when the rotated model does not fit the build volume.
OrientResult orient_placed_mesh(TriangleMesh& mesh, const std::vector<float>& quality, const Settings& s,
                                const Progress& progress = {});

/// "orient: rotated alpha=12.0 beta=90.0 deg (cost 0.1234 -> 0.0123)".
std::string orient_message(const OrientResult& r);

}  // namespace curvy
