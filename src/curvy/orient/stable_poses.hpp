#pragma once
// Build orientations a printer accepts. The paper's eq. 1-2 (Sec. 3.3) sees
// only faces steeper than phi_t and so likes a part tipped onto an edge; here
// the candidates are the part's resting poses instead: a pose rests on a facet
// of the convex hull, and it is stable when the centre of mass of the solid
// projects inside that facet's polygon with a margin. Each pose is scored by
// what a print costs: eq. 1-2's quality term, support volume, support contact,
// bed contact and build height.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/orient/convex_hull.hpp"

namespace curvy {

class OrientObjective;  // orient.hpp

/// Volume and centre of mass of the solid a closed, outward-oriented mesh
/// bounds (signed tetrahedra from one origin), not of its vertices.
struct MassProperties {
  double volume = 0;  ///< units^3 (mm^3 after placement)
  Vec3d centroid;
};
MassProperties solid_mass_properties(const TriangleMesh& mesh);

/// The part resting on one hull facet.
struct RestingPose {
  Vec3d up;                   ///< model direction that ends up +Z (the facet's inward normal)
  uint32_t facet = 0;         ///< index into RestingPoses::facets
  double facet_area = 0;      ///< contact polygon area (mm^2)
  double margin = 0;          ///< CoM projection to the polygon's edge (mm), negative outside
  double margin_fraction = 0; ///< margin / sqrt(facet_area): the margin as a fraction of the polygon's size
  double com_height = 0;      ///< CoM above the bed (mm)
  double barrier = 0;         ///< how far the CoM must rise to roll into another stable pose (mm)
  /// The tilt that tips it into another pose: acos(h / (h + barrier)), which
  /// is atan(margin / h) for a part pivoting over one edge; negative when it falls.
  double tip_angle_deg = 0;
};

/// Every hull facet as a pose, and the mass properties they were judged with.
struct RestingPoses {
  std::vector<Vec3d> hull_points;  ///< the mesh's vertices relative to `origin`
  Vec3d origin;
  std::vector<HullFacet> facets;   ///< largest first
  std::vector<RestingPose> poses;  ///< one per facet, same order
  MassProperties mass;             ///< centroid relative to `origin`
  double largest_facet_area = 0;
};

/// Hull, facets (triangles merged when within `flat_tol_mm` of one plane) and
/// each facet's stability. Empty `poses` when the mesh spans no volume.
RestingPoses resting_poses(const TriangleMesh& mesh, double flat_tol_mm);

/// What printing in one pose costs. Areas and volumes in mm (the placed mesh).
struct PoseTerms {
  double quality = 0;              ///< eq. 1-2's sum of kappa_j (fraction of the surface, weighted by Q)
  double support_volume_mm3 = 0;   ///< between the overhangs and the bed or the part below
  double overhang_area_mm2 = 0;    ///< faces needing support (the supports' top contact)
  double landing_area_mm2 = 0;     ///< where supports stand on the part (their bottom contact)
  double contact_high_q_mm2 = 0;   ///< of both, on faces with Q > 0.5
  double bed_contact_mm2 = 0;      ///< footprint within the first layer (adhesion)
  double height_mm = 0;            ///< build height (time)
  double tilt_deg = 0;             ///< between the pose's up and the model's up (+Z as placed, model.up)
  double support_contact_mm2() const { return overhang_area_mm2 + landing_area_mm2; }
};

/// Weights of the print objective; each term is made dimensionless first
/// (see PoseEvaluator::score), so the weights compare across model sizes.
struct PrintWeights {
  double quality = 1.0;          ///< eq. 1-2 (omega, p): support touching high-Q surface
  double support_volume = 1.0;   ///< support volume / part volume (material, time)
  double support_contact = 0.5;  ///< support contact / part surface (scars on the part)
  double bed_contact = 0.25;     ///< 1 - bed contact / largest hull facet (adhesion)
  double height = 0.1;           ///< build height / bounding-box diagonal (time)
  /// (1 - cos tilt) / 2, tilt from the model's up (model.up): a figurine is
  /// meant to stand as it was modelled, which no other term sees (a cow on its
  /// back needs less support than on its feet).
  double upright = 1.2;
  bool operator==(const PrintWeights&) const = default;
};

/// The terms of any pose of one mesh; precomputes what does not depend on
/// the pose. Thread-safe (evaluate poses in parallel).
class PoseEvaluator {
 public:
  /// `quality` per vertex or empty (Q = 0); omega, p and phi_t as in eq. 1.
  PoseEvaluator(const TriangleMesh& mesh, const std::vector<float>& quality, double omega, double p,
                double overhang_angle_deg, double first_layer_mm);
  PoseTerms operator()(const Vec3d& up) const;
  /// sum of weight * term, each term scale-free: volume over part volume,
  /// areas over the surface or the largest hull facet, height over the diagonal.
  double score(const PoseTerms& t, const PrintWeights& w, double largest_facet_area) const;
  double part_volume() const { return volume_; }
  double surface_area() const { return surface_; }

 private:
  const TriangleMesh* mesh_;
  std::vector<float> qface_;  ///< q_j per face (Sec. 3.3: mean of its vertices)
  std::vector<Vec3d> unit_n_;
  double sin_phi_ = 0, first_layer_ = 0.2, cell_ = 1, volume_ = 0, surface_ = 0, diagonal_ = 1;
  std::shared_ptr<const OrientObjective> eq1_;  ///< eq. 1-2, for the quality term
};

/// The stable pose (margin >= 0) whose up direction is within `max_deg` of
/// `up`, the nearest; nullopt when none is that close.
std::optional<size_t> snap_to_resting_pose(const RestingPoses& rp, const Vec3d& up, double max_deg);

}  // namespace curvy
