#pragma once
// Support volume, layer by layer, in the names of the paper (Ulu et al., arXiv:2102.10013,
// Sec. 3.4 "Generating Streamlines"): S^i the support polygons of layer i,
// T^{i+1} the slice of the object that S^i carries, C^i = S^i \ T^{i+1} (the
// part that only carries support above it) and E^i = T^{i+1} ∩ S^i (the part
// that touches the object). The patterns that fill S^i (the baseline zigzag and
// the curvy zigzag) live in toolpath/.
//
// Layers are the object's own (layer-synchronous support, like PrusaSlicer
// with max_layer_height = layer height): support layer i is printed at the
// print_z of object layer i.
//
// Overhangs, the layer rule (CuraEngine / PrusaSlicer): with h the distance
// between the slice planes of layers j-1 and j, the part of layer j farther
// than h·tan(phi_t) from layer j-1 is unsupported. A wall tilted alpha from
// horizontal steps out h·cot(alpha) per layer, so it is unsupported exactly
// when cot(alpha) > tan(phi_t), i.e. alpha < 90 - phi_t, which is the face rule
// of mesh/overhang.hpp (-n_z = cos(alpha) > sin(phi_t)). As Cura does, the
// unsupported part is then grown back by h·tan(phi_t) inside layer j, so the
// whole step of an overhanging wall is supported, not only its outer part:
// summed over layers this is the projected area of the faces the face rule flags.
#include <cstddef>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/geometry/polygon.hpp"
#include "curvy/slicing/slicer.hpp"

namespace curvy {

/// Where supports go (pipeline/options.cpp fills it from the settings support.*).
struct SupportOptions {
  double overhang_angle_deg = 45;  ///< phi_t, from the build direction
  /// Top contact distance. Rounded to whole layers: gap layers = round(z_gap / h)
  /// (h = the regular layer height), as PrusaSlicer does with synchronised layers;
  /// 0.2 mm at 0.2 mm layers leaves one empty layer between support and object.
  double z_gap_mm = 0.2;
  double bottom_z_gap_mm = 0.2;    ///< above the object's upward surfaces; rounded the same way
  double xy_gap_mm = 0.7;          ///< from the object's walls, except right under an overhang
  /// From the walls right under the object above (CuraEngine's "Minimum Support
  /// X/Y Distance" with Z overrides X/Y): at layer i, within xy_gap_mm of where
  /// the object of the layers i+1 .. i+1+top_gap_layers sticks out beyond layer
  /// i's own slice, support keeps only this distance (never more than xy_gap_mm).
  double xy_gap_overhang_mm = 0.2;
  /// Contact areas (the overhangs, before they are projected down) grow this
  /// far, so an overhang's edge is carried and not left on the last line's
  /// edge (PrusaSlicer's SUPPORT_MATERIAL_MARGIN = 1.5; CuraEngine adds none).
  /// The keep-outs (xy_gap, xy_gap_overhang, the gap layers) still apply.
  double contact_expansion_mm = 1.5;
  /// Grown contact areas of one layer up to twice this apart along the edge of
  /// the object layer they carry are joined there, within contact_expansion_mm
  /// outside that layer: the expansion runs on across a stretch the object below
  /// carries (the T's bar in front of and behind its post), so the columns on
  /// both sides are one island. Keep-outs still apply. 0: off.
  double contact_bridge_mm = 5.0;
  bool build_plate_only = false;   ///< only support that reaches the bed without meeting the object
  double min_area_mm2 = 0.5;       ///< support islands (and holes) smaller than this are dropped
  int interface_layers = 0;        ///< dense support where the object is this many layers above the top gap
  /// Gaps narrower than twice this between support columns are closed and the
  /// staircase the layer strips leave is smoothed (PrusaSlicer's
  /// support_material_closing_radius; its default is 2); never beyond the
  /// outline of the object above.
  double closing_radius_mm = 1.0;
  /// The object's external perimeter width: an island of a slice narrower than
  /// this everywhere gets no perimeter, so nothing of it is printed (the knife
  /// edge of a rim, the tip of a cone). Support treats such islands as absent:
  /// they carry nothing above them and support may pass through them. 0: every
  /// island counts.
  double min_printed_width_mm = 0.45;
  bool operator==(const SupportOptions&) const = default;
};

/// How far around E^i SupportLayer::object_under reaches (beyond, a gap is bounded by support).
inline constexpr double kObjectUnderReachMm = 5.0;

/// The support regions of one layer (index = the object layer it is printed with).
struct SupportLayer {
  size_t index = 0;
  double print_z = 0;          ///< mm, the same as the object layer
  double height_mm = 0.2;
  geo::ExPolygons S;           ///< S^i: every support polygon of this layer (base and interface)
  geo::ExPolygons T_above;     ///< T^{i+1}: the object slice resting on S^i (first layer above the top gap)
  geo::ExPolygons C;           ///< C^i = S^i \ T^{i+1}
  geo::ExPolygons E;           ///< E^i = T^{i+1} ∩ S^i
  /// E^i without what rests on the object's own slice right under T^{i+1} (within
  /// min_printed_width_mm of it: the bead above sits on the bead below there): where the
  /// object needs the support, the area over which the widest gap is measured.
  geo::ExPolygons E_free;
  /// The object's slice T^{i+1} rests on, near E^i (within kObjectUnderReachMm of its
  /// box): what carries the object above where support does not, for the widest gap.
  geo::ExPolygons object_under;
  geo::ExPolygons interface;   ///< the dense part of S^i (empty unless interface_layers > 0)
  geo::ExPolygons overhang;    ///< the part of object layer i that needs support (layer rule)
};

struct SupportResult {
  std::vector<SupportLayer> layers;  ///< one per object layer, same order (S may be empty)
  int top_gap_layers = 0;            ///< z_gap in whole layers
  int bottom_gap_layers = 0;         ///< bottom_z_gap in whole layers
  /// Whether any layer has support.
  bool empty() const;
};

/// Number of whole layers for a gap: round(gap_mm / layer_height_mm) (halves up), at least 0.
int gap_layers(double gap_mm, double layer_height_mm);

/// The layer rule: the part of `layer` that needs support when `below` is the
/// slice under it and dz_mm the distance between their slice planes (see the
/// file comment; nothing needs support when phi_t >= 90).
geo::ExPolygons layer_overhang(const geo::ExPolygons& below, const geo::ExPolygons& layer,
                               double dz_mm, double phi_t_deg);

/// The islands of `regions` the object prints anything of: those whose
/// erosion by min_width_mm / 2 is not empty (the external perimeter's centreline
/// runs half a width inside the slice; see print/perimeters.hpp). All of them when min_width_mm <= 0.
geo::ExPolygons printed_islands(const geo::ExPolygons& regions, double min_width_mm);

/// Where support of one layer may not go near the object's slice `here`:
/// `here` grown by xy_gap, except that the parts of `here` within xy_gap of
/// `overhang_above` (the object just above, where it sticks out beyond `here`)
/// are grown only by min(xy_gap_overhang, xy_gap). Pieces may overlap (use as a clip).
geo::ExPolygons wall_keep_out(const geo::ExPolygons& here, const geo::ExPolygons& overhang_above,
                              double xy_gap_mm, double xy_gap_overhang_mm);

/// Projects every overhang top-down into support regions S^i (with T^{i+1},
/// C^i, E^i and the interface part). Support stops at the bed or, unless
/// build_plate_only, bottom_z_gap above the object; it keeps xy_gap from the
/// object's walls (xy_gap_overhang right under an overhang, see wall_keep_out)
/// and stays out of the object's slices within the top and bottom gaps, so it
/// never prints inside the object. The object here is what is printed of each
/// slice: islands too thin for a perimeter are left out (printed_islands).
SupportResult generate_support_regions(const std::vector<SliceLayer>& object_layers,
                                       const SupportOptions& opt, const Progress& progress = {});

}  // namespace curvy
