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
#include "curvy/mesh/overhang.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/orient/stable_poses.hpp"

namespace curvy {

/// What the optimiser minimises.
enum class OrientObjectiveKind {
  Print,  ///< stable poses on hull facets: quality (eq. 1-2), support volume and contact, bed contact, height
  Paper   ///< eq. 1-2 alone over all (alpha, beta), as in the paper (Sec. 3.3)
};

enum class OrientMethod {
  Anneal,  ///< simulated annealing, as in the paper (plus the resting-face directions)
  Global,  ///< deterministic: Fibonacci sphere + resting faces, then pattern search
  Both     ///< both, the lower cost wins
};

/// Options of the orientation optimiser; defaults follow the settings schema.
struct OrientOptions {
  OrientObjectiveKind objective = OrientObjectiveKind::Print;
  PrintWeights weights;             ///< print objective only
  double min_margin = 0.05;         ///< CoM margin / sqrt(contact polygon area) a stable pose needs
  double min_tip_angle_deg = 3;     ///< tilt that must not tip it over (a sphere's facets fail this)
  double min_bed_contact_mm2 = 0.5; ///< less is a part on a point: refused
  double first_layer_mm = 0.2;      ///< bed contact = footprint within this of the bed
  double flat_tol_mm = kOnBedTolMm; ///< hull triangles this close to one plane form one facet
  double snap_deg = 5;              ///< the placed pose within this of a stable facet counts as on it
  int max_candidates = 64;          ///< stable poses scored in full (the most stable first)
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
  bool operator==(const OrientOptions&) const = default;
};

/// d = R^T e_z: the model direction that ends up pointing +Z.
Vec3d orient_up_direction(double alpha, double beta);
/// Angles (alpha in [-pi, pi], beta in [0, pi]) whose up direction is `up` (normalised here).
void orient_angles_from_up(const Vec3d& up, double& alpha, double& beta);
/// R_x(beta) R_z(alpha) p.
Vec3d orient_rotate(double alpha, double beta, const Vec3d& p);
/// Rotates every vertex (about the origin; re-place the mesh afterwards).
void orient_rotate_mesh(TriangleMesh& mesh, double alpha, double beta);

/// Eq. 1-2 precomputed for fast evaluation. Only the up direction d changes
/// between evaluations, and the cost is a sum over faces of a test on d . n plus
/// the on-bed exception, so faces are grouped twice:
///  - by normal (cones on the unit sphere): a cone entirely inside or outside
///    the overhang threshold adds its precomputed weight sum or nothing, and only
///    the faces of cones that straddle the threshold circle are tested one by one;
///  - by position (bounding spheres of Morton-ordered vertex blocks): the lowest
///    point and the vertices at the bed are looked for only in blocks whose
///    sphere reaches that low, and resting faces only around those vertices.
/// Every per-face decision is the exact double test of the shared rule, so the
/// value is the objective, not an approximation. Thread-safe; deterministic.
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
  /// A group of faces (or vertices) with a bound: a normal cone or a bounding sphere.
  struct Group {
    double x = 0, y = 0, z = 0;  ///< cone axis or sphere centre
    double a = 0, b = 0;         ///< cone: cos bounds (all in above a, all out below b); sphere: radius in a
    double sum = 0;              ///< cone: weight sum of its faces
    uint32_t begin = 0, end = 0; ///< range in the sorted arrays
  };
  void build_normal_cones(double overhang_angle_deg);
  void build_position_blocks();
  double lowest(const Vec3d& d) const;
  void faces_on_bed(const Vec3d& d, double zmin, std::vector<uint32_t>& pos) const;
  void faces_at_low_vertices(const Vec3d& d, double zmin, const Group& block, std::vector<uint32_t>& pos) const;

  const TriangleMesh* mesh_;
  MeshTopology topo_;  ///< vertex -> corners, for the faces around the lowest vertices
  // Positions relative to the bounding-box centre (translation does not
  // change the cost), per original vertex.
  std::vector<double> vx_, vy_, vz_;
  std::vector<double> nx_, ny_, nz_, w_, area_;  // per original face
  double sin_phi_ = 0;
  // Normal cones; faces in cone order: normal and weight, and each face's position.
  std::vector<Group> cones_;
  std::vector<double> snx_, sny_, snz_, sw_;
  std::vector<uint32_t> cone_pos_;  // original face -> position in cone order
  // Position blocks over Morton-ordered vertex copies (svid_: original index).
  std::vector<Group> vblocks_, vsupers_;  // super-blocks: ranges of blocks
  std::vector<double> svx_, svy_, svz_;
  std::vector<uint32_t> svid_;
};

/// One stable pose of the print objective, scored.
struct OrientCandidate {
  double alpha = 0, beta = 0;  ///< radians: the pose as eq. 2's angles
  RestingPose pose;
  PoseTerms terms;
  double score = 0;            ///< weighted sum of the scale-free terms (lower is better)
  bool within_limits = false;  ///< stable (margin, tip angle) and standing on more than a point
  std::string refused;         ///< why not within limits ("" when it is)
};

/// The stable poses of the print objective, best first: those within the
/// limits by score, then the others by score. At most opt.max_candidates, the
/// most stable facets (largest tip angle) chosen for scoring; empty only for
/// a mesh without volume.
std::vector<OrientCandidate> orientation_candidates(const TriangleMesh& mesh, const std::vector<float>& quality,
                                                    const OrientOptions& opt, const Progress& progress = {});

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
  /// Set when the optimum did not fit the build volume and the best
  /// orientation that fits was taken instead (orient_placed_mesh), or when
  /// no pose is stable within the limits (print objective).
  std::string note;
  /// Print objective: the chosen pose and its terms (stable: within limits),
  /// and every candidate scored (best first).
  bool print_objective = false;
  bool stable = false;
  OrientCandidate chosen;
  std::vector<OrientCandidate> candidates;
};

/// Paper objective: minimises eq. 2 over alpha in [-pi, pi], beta in [0, pi];
/// never returns a cost above cost_initial. Print objective: the best
/// orientation_candidates() pose; cost is its score and cost_initial the
/// score of the placed pose (snapped onto a stable facet within snap_deg).
/// Reports progress as "orient".
OrientResult optimize_orientation(const TriangleMesh& mesh, const std::vector<float>& quality,
                                  const OrientOptions& opt, const Progress& progress = {});

/// The note for a pose outside the stability limits, for the user.
std::string orient_unstable_note(const OrientCandidate& c);


/// "orient: rotated alpha=12.0 beta=90.0 deg (cost 0.1234 -> 0.0123)".
std::string orient_message(const OrientResult& r);

}  // namespace curvy
