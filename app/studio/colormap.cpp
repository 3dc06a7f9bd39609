#include "colormap.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace curvy::studio {

Rgb ramp(float t) {
  static constexpr float stops[5][3] = {
      {0.18f, 0.25f, 0.75f}, {0.15f, 0.70f, 0.85f}, {0.30f, 0.78f, 0.35f}, {0.95f, 0.85f, 0.20f}, {0.90f, 0.20f, 0.15f}};
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * 4.0f;
  const int i = std::min(3, int(t));
  const float f = t - float(i);
  Rgb c;
  for (int k = 0; k < 3; ++k)
    c[size_t(k)] = uint8_t(std::lround(255.0f * (stops[i][k] + f * (stops[i + 1][k] - stops[i][k]))));
  return c;
}

std::vector<float> display_saliency(const std::vector<float>& s, SaliencyScale scale, float gamma) {
  std::vector<float> out(s.size());
  if (scale == SaliencyScale::Linear) return s;
  if (scale == SaliencyScale::Gamma) {
    for (size_t i = 0; i < s.size(); ++i) out[i] = std::pow(std::clamp(s[i], 0.0f, 1.0f), gamma);
    return out;
  }
  std::vector<uint32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return s[a] < s[b]; });
  const float denom = float(std::max<size_t>(1, s.size() - 1));
  // Equal values share the rank of their first occurrence, so a flat field stays flat.
  size_t first = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && s[order[k]] != s[order[k - 1]]) first = k;
    out[order[k]] = float(first) / denom;
  }
  return out;
}

}  // namespace curvy::studio
