#pragma once
// The curvy support pattern's work, estimated before it runs, and its budget
// (support.max_work): every setting in range must give a job whose time and
// memory follow from its size, and a pitch of 15 um over a castle's support
// is half a billion streamline points, hours of work. Such a job is refused at
// once with what to change, not left running.
//
// Its streamlines fill each layer's support area at pitch d_sep and are traced
// in steps of h = min(0.2, d_min / 4) mm (as the tracer, curvy_zigzag.cpp), so
// they hold about (area / d_sep) / h points. d_sep is the narrowest pitch Q
// allows, d_min + (1 - max Q)(d_max - d_min) with d_min = d_min_ratio x d_max.
#include <cstddef>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/support/support_regions.hpp"

namespace curvy {

struct CurvyWorkEstimate {
  double points = 0;    ///< streamline points over every layer
  double area_mm2 = 0;  ///< support area summed over the layers
  double d_sep_mm = 0;  ///< the narrowest line pitch
  double max_q = 1;     ///< the largest Q of the mesh (1 when there is none)
  size_t layers = 0;    ///< layers with support
};

/// From the support regions (S^i of every layer): the areas the pattern fills.
CurvyWorkEstimate estimate_curvy_work(const SupportResult& support, const Settings& settings,
                                      const std::vector<float>& quality);
/// From the placed mesh, before slicing: each face that needs support (the face
/// rule) carries a column down to the surface below it or the bed, its projected
/// area times that height over the layer height in layer area. Close to the
/// regions' figure (contact expansion adds, the gaps take away).
CurvyWorkEstimate estimate_curvy_work(const TriangleMesh& mesh, const Settings& settings,
                                      const std::vector<float>& quality);

/// Throws Error(BadSettings) naming the estimate and the settings that lower it when
/// it exceeds support.max_work.
void check_curvy_work(const CurvyWorkEstimate& work, const Settings& settings);

}  // namespace curvy
