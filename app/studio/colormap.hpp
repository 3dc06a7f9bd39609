#pragma once
// Colours of per-vertex values in the 3D view and its legend: a blue -> cyan ->
// green -> yellow -> red ramp for Q in [0, 1], and the saliency display scale
// (gamma or percentile) that makes mid-level saliency visible, not only its peaks.
#include <vector>

#include "curvy/core/image.hpp"

namespace curvy::studio {

/// The ramp at t in [0, 1] (clamped).
Rgb ramp(float t);

enum class SaliencyScale { Linear, Gamma, Percentile };

/// Maps raw saliency to [0, 1] for display: Linear as is; Gamma s^gamma (gamma < 1 lifts the
/// mid levels); Percentile the rank of each value among all (histogram equalisation).
std::vector<float> display_saliency(const std::vector<float>& s, SaliencyScale scale, float gamma);

}  // namespace curvy::studio
