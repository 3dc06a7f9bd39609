#pragma once
// B^i, the bidirectional field of one support layer (Ulu et al., arXiv:2102.10013, Sec. 3.4.1
// "Bidirectional Field"): aligned with the boundary normals of E^i on its
// boundary, with d ⊥ f inside the effective infill region O^i (E^i offset
// inwards by the transition width), interpolated linearly across the band
// between them; where C^i ≠ ∅ the boundary normals of S^i are used too, so the
// field covers all of S^i and streamlines run on into C^i.
//
// Two representations of a line direction (a direction and its opposite):
// - Paper: the angle θ ∈ [0, π) the line makes with a fixed axis Γ, Γ along f
//   ("we select Γ along the infill direction f"); θ is interpolated as a scalar,
//   so the field jumps where θ wraps from π back to 0 (lines along Γ).
// - Doubled angle (geometry-central's line fields, Knöppel et al.): the line at
//   angle φ is stored as (cos 2φ, sin 2φ); a direction and its opposite map to
//   the same vector, interpolation is linear in the plane, and the field is
//   singular only where the interpolated vector vanishes (|v| small), which the
//   integrator reports as "near-singular".
// The field is sampled on a grid (cell ≈ 0.2 mm) and read bilinearly.
#include <cstdint>
#include <vector>

#include "curvy/geometry/polygon.hpp"
#include "curvy/geometry/raster_grid.hpp"

namespace curvy {

enum class FieldRepresentation { Paper, DoubledAngle };

struct FieldOptions {
  double transition_width_mm = 3.0;  ///< the band between ∂E^i and O^i (support.transition_width)
  FieldRepresentation representation = FieldRepresentation::DoubledAngle;
  /// In C^i, a narrow band along ∂S^i where the lines turn to its normals (so streamlines
  /// traced along the rim leave it). The stripes placement turns it off: its lines reach the
  /// rim at any angle and are joined along it, and a band that turns the field faster than
  /// lines d_sep apart can follow is where the level set breaks up.
  bool s_normal_band = true;
  bool operator==(const FieldOptions&) const = default;
};

/// f per island of E^i: the object's line direction (radians, mod π) above it.
struct InfillDirections {
  std::vector<double> per_island_rad;  ///< one per E island (same order as E)
  double fallback_rad = kPi / 2;       ///< for islands with no object line over them
  /// For C^i (no object right above): one angle for every layer, not the
  /// object's alternating infill, so lines carried down keep their course.
  double c_rad = kPi / 2;
};

class BidirectionalField {
 public:
  BidirectionalField() = default;
  /// Builds B over `g` for the support polygons S (the field's domain) and E ⊆ S.
  BidirectionalField(const geo::RasterGrid& g, const geo::ExPolygons& S, const geo::ExPolygons& E,
                     const InfillDirections& f, const FieldOptions& opt);

  /// The line direction at p as a unit vector (sign arbitrary) and a strength in
  /// [0, 1] (|v| of the doubled-angle sum; 1 for the paper's representation).
  Vec2d direction(const Vec2d& p, double* strength = nullptr) const;
  /// The line angle (radians, mod π) stored at cell i, for pictures and tests.
  double cell_angle(size_t i) const;
  const geo::RasterGrid& grid() const { return g_; }
  /// Which E island (index) each cell belongs to, -1 outside E.
  const std::vector<int>& island() const { return island_; }

 private:
  geo::RasterGrid g_;
  FieldRepresentation rep_ = FieldRepresentation::DoubledAngle;
  std::vector<float> a_, b_;  // doubled: cos 2φ, sin 2φ; paper: θ from Γ, Γ's angle
  std::vector<int> island_;
};

/// The dominant direction (radians, mod π) of object segments inside each E
/// island: the length-weighted mean of their doubled angles (f of the paper,
/// from the object's own lines). Islands with no segment get `fallback_rad`.
InfillDirections infill_directions(const geo::ExPolygons& E, const std::vector<geo::Path>& object_lines,
                                   double fallback_rad, double c_rad);

}  // namespace curvy
