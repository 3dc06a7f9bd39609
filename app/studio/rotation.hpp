#pragma once
// Folding an orientation found by the optimiser (paper Sec. 3.3: V_r = R_x(beta)
// R_z(alpha) V, applied to the placed model) into model.rotate_deg (rotations
// about X, then Y, then Z, after the up-axis turn), so that the slice job and a
// saved project reproduce it without optimising again.
#include <array>

namespace curvy::studio {

/// The model.rotate_deg that places the model as `rotate_deg` followed by
/// R_x(beta) R_z(alpha) (radians) does.
std::array<double, 3> compose_orientation(const std::array<double, 3>& rotate_deg, double alpha, double beta);

}  // namespace curvy::studio
