#pragma once
// Figures of a generated support, for comparing patterns side by side (the
// Studio's stats panel): how much support material and print time, how much
// of the support touches the object, and how much of that touches surfaces
// the user wants to be of high quality. The paper's aim (Ulu et al., arXiv:2102.10013, Sec. 3.3
// eq. 2 and Sec. 3.4) is support contact kept off high-Q surfaces by the
// orientation, and dense where it cannot be avoided; these figures show what a
// pattern did. The baseline is the plain zigzag over the same support regions.
//
// Definitions, written down:
// - Contact: the support of layer i that lies in E^i = T^{i+1} ∩ S^i (the part
//   of the support the object rests on, support_regions.hpp). Its area is the
//   length of support path centreline inside E^i times the bead width.
// - High quality: the contact centreline is sampled every sample_mm; a sample
//   is under a high-quality surface when the first face of the mesh straight
//   above it (within the top gap and one layer, i.e. the surface it carries)
//   has Q > q_threshold, Q interpolated linearly (barycentric) across the face.
//   Samples whose ray meets no face within that height (the rim of E^i, where
//   the slice polygon and the mesh differ by the slicing tolerance) count as
//   contact but not as high quality.
#include <memory>
#include <vector>

#include "curvy/gcode/writer.hpp"
#include "curvy/pipeline/session.hpp"

namespace curvy {

struct SupportContactOptions {
  double q_threshold = 0.5;  ///< "high quality": Q above this
  double sample_mm = 0.25;   ///< pitch of the samples along the contact centreline
};

struct SupportContact {
  double support_length_mm = 0;  ///< every support path's centreline (base and interface)
  double contact_length_mm = 0;  ///< the part inside E^i
  double contact_area_mm2 = 0;   ///< contact length × bead width
  double high_q_area_mm2 = 0;    ///< the part of contact_area_mm2 under a surface with Q > q_threshold
  size_t contact_layers = 0;     ///< layers with contact
};

/// The contact figures of `groups` (per layer index, as SupportPaths::groups)
/// over `regions` (the same schedule), `mesh` the sliced mesh (build
/// coordinates) and `quality` its Q per vertex (empty: Q = 0). Parallel over layers.
SupportContact support_contact(const SupportResult& regions,
                               const std::vector<std::shared_ptr<const std::vector<PathGroup>>>& groups,
                               const TriangleMesh& mesh, const std::vector<float>& quality,
                               const SupportContactOptions& opt = {});

/// How a pattern's support is broken up (the figures `curvy analyze` reads off a G-code,
/// from the paths themselves): each path is reached by a travel, so paths are travels too.
struct SupportPathFigures {
  size_t layers = 0;              ///< layers with support
  size_t paths = 0;
  double length_mm = 0;
  size_t short_paths = 0;         ///< paths shorter than short_mm
  double short_length_mm = 0;
  double paths_per_layer() const { return layers ? double(paths) / double(layers) : 0; }
  double mean_path_mm() const { return paths ? length_mm / double(paths) : 0; }
  double short_fraction() const { return length_mm > 0 ? short_length_mm / length_mm : 0; }
};
SupportPathFigures support_path_figures(const std::vector<std::shared_ptr<const std::vector<PathGroup>>>& groups,
                                        double short_mm = 3.0);

/// Material and time of a G-code's print, from its stats and the filament it was written for.
struct PrintFigures {
  double support_filament_mm = 0, support_filament_g = 0;  ///< "Support material" and its interface
  double total_filament_mm = 0, total_filament_g = 0;
  double print_time_s = 0;  ///< the G-code's own estimate (gcode/estimate.hpp)
  double support_time_s = 0;  ///< the support's part of it: its extrusion and the travel into it
};
PrintFigures print_figures(const GcodeStats& stats, const GcodeOptions& gcode);

/// The support of a session's last run, with the plain zigzag (support.mode = zigzag)
/// in place of the session's pattern, and the G-code figures of that print.
struct ZigzagBaseline {
  std::shared_ptr<const SupportPaths> paths;
  GcodeStats stats;  ///< of the whole print with the zigzag (the text is not kept)
};
/// The zigzag of `regions` merged with `object` into G-code as the session's
/// G-code step does (settings as the session's, support.mode aside). Q is not read.
ZigzagBaseline zigzag_baseline(const Settings& settings, const ObjectPaths& object, const SupportRegions& regions,
                               const Progress& progress = {});

}  // namespace curvy
