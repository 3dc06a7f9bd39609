#pragma once
// Spearman's rank correlation, for comparing two per-vertex fields by their order (the
// saliency methods against the exact sums, in tests and benchmarks).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace curvy {

/// Spearman's ρ of a and b (same size); ties get their mean rank. 1 when both are constant.
inline double spearman_rho(const std::vector<float>& a, const std::vector<float>& b) {
  auto ranks = [](const std::vector<float>& x) {
    std::vector<size_t> idx(x.size());
    std::iota(idx.begin(), idx.end(), size_t(0));
    std::sort(idx.begin(), idx.end(), [&](size_t i, size_t j) { return x[i] < x[j]; });
    std::vector<double> r(x.size());
    for (size_t i = 0; i < idx.size();) {
      size_t j = i;
      while (j < idx.size() && x[idx[j]] == x[idx[i]]) ++j;
      for (size_t k = i; k < j; ++k) r[idx[k]] = 0.5 * double(i + j - 1);
      i = j;
    }
    return r;
  };
  const auto ra = ranks(a), rb = ranks(b);
  const double mean = 0.5 * (double(ra.size()) - 1);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : (saa == sbb ? 1.0 : 0.0);
}

}  // namespace curvy
