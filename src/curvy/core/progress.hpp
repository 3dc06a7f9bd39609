#pragma once
// Progress reporting and cancellation for long operations (PrusaSlicer's
// throw_on_cancel idea): stages poll the token and report a fraction done.
#include <atomic>
#include <functional>
#include <string_view>

#include "curvy/core/error.hpp"

namespace curvy {

/// Shared flag a caller (GUI button, signal handler) sets to stop work.
class CancelToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  /// Throws Cancelled if set; call at safe points in loops.
  void check() const {
    if (cancelled()) throw Cancelled();
  }

 private:
  std::atomic<bool> cancelled_{false};
};

/// Receives (stage name, fraction in [0, 1]). May be empty.
using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

/// What a stage gets to report progress and observe cancellation. Cheap to copy.
struct Progress {
  ProgressFn report;
  const CancelToken* cancel = nullptr;

  void operator()(std::string_view stage, double fraction) const {
    if (cancel) cancel->check();
    if (report) report(stage, fraction);
  }
  void check() const {
    if (cancel) cancel->check();
  }
};

}  // namespace curvy
