#pragma once
// Per-layer parallel loops for the stages (TBB), with progress reported from
// the calling thread only (a GUI's callback need not be thread-safe) and
// cancellation polled before every item.
#include <atomic>
#include <string_view>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "curvy/core/progress.hpp"

namespace curvy {

/// Runs body(i) for i in [0, n) in parallel; reports `stage` progress as
/// base + weight * (fraction done). Throws Cancelled when the token is set.
template <class Body>
void parallel_for_layers(size_t n, const Progress& progress, std::string_view stage, double base, double weight,
                         Body body) {
  const auto caller = std::this_thread::get_id();
  std::atomic<size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      progress.check();
      body(i);
      const size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (std::this_thread::get_id() == caller) progress(stage, base + weight * double(d) / double(n));
    }
  });
}

}  // namespace curvy
