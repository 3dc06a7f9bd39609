#pragma once
// What the Document's job files share (document.cpp, document_generate.cpp,
// document_orient.cpp): the clock the jobs time themselves with, and the orientation step.
#include <array>
#include <string>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/mesh/mesh.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy::studio {

/// Seconds on a steady clock.
double now_s();

/// What an orientation step found, folded into the settings' rotation.
struct OrientOutcome {
  std::array<double, 3> rotate_deg{};
  double before = 0, after = 0;
  std::string message;
};

/// Orients `placed` per `s` (orient_placed_mesh) and composes the result with model.rotate_deg.
OrientOutcome orient_step(TriangleMesh placed, const std::vector<float>& q, const Settings& s,
                          const Progress& progress);

}  // namespace curvy::studio
