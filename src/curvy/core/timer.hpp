#pragma once
// Wall-clock stage timings, reported in --stats.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace curvy {

/// Named stage durations in seconds, in the order the stages ran (or started: some
/// run side by side, so the durations may add up to more than the time taken).
struct StageTimings {
  std::vector<std::pair<std::string, double>> stages;
  double wall_s = 0;  ///< the time all of them took, when measured (0: their sum is)
  double total() const {
    if (wall_s > 0) return wall_s;
    double t = 0;
    for (const auto& s : stages) t += s.second;
    return t;
  }
};

/// Measures from construction until stop(), appending to a StageTimings.
class ScopedStage {
 public:
  ScopedStage(StageTimings& t, std::string name)
      : timings_(t), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStage() { stop(); }
  void stop() {
    if (done_) return;
    done_ = true;
    const auto dt = std::chrono::steady_clock::now() - start_;
    timings_.stages.emplace_back(name_, std::chrono::duration<double>(dt).count());
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimings& timings_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
  bool done_ = false;
};

}  // namespace curvy
