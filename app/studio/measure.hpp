#pragma once
// measure_strokes: n short painting drags spread over the model, through the
// window's own input path (App::set_pointer stands in for the mouse), with
// regeneration after each change on; for each, the time from mouse-up to the
// support layers of the new Q drawn. The figures of the live feedback.
#include <filesystem>
#include <utility>
#include <vector>

namespace curvy::studio {

class App;

class StrokeMeasure {
 public:
  /// Chooses the strokes (needs an open model in view); throws Error(BadInput).
  StrokeMeasure(App& app, int n, std::filesystem::path out, double timeout_s);
  /// Once a frame; true when all strokes are done and the figures written.
  bool step(App& app);

 private:
  void finish(App& app);
  std::filesystem::path out_;
  double timeout_s_;
  std::vector<std::pair<double, double>> starts_;  ///< window pixels
  size_t stroke_ = 0;
  int frame_ = 0;          ///< within the current stroke's drag
  uint64_t q_before_ = 0, q_after_ = 0;
  double waiting_since_ = -1;
  std::vector<double> latencies_;
  size_t unchanged_ = 0, timed_out_ = 0;
  bool auto_before_ = false;
};

}  // namespace curvy::studio
