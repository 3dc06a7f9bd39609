#include "measure.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "app.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"

namespace curvy::studio {

namespace {
constexpr int kDragFrames = 6;     ///< pointer moves per stroke
constexpr double kDragStepPx = 8;  ///< per move: a 48 px stroke
constexpr double kGridPx = 10;     ///< candidate start points
}  // namespace

StrokeMeasure::StrokeMeasure(App& app, int n, std::filesystem::path out, double timeout_s)
    : out_(std::move(out)), timeout_s_(timeout_s) {
  if (n < 1) throw Error(ErrorKind::BadInput, "measure_strokes: n must be >= 1");
  if (!app.document().has_model()) throw Error(ErrorKind::BadInput, "measure_strokes: open a model first");
  const auto [w, h] = app.window_size();
  // Start points on the model whose whole drag stays on it, in reading order; n of them
  // evenly spaced through the list cover the model from top to bottom.
  std::vector<std::pair<double, double>> candidates;
  for (double y = 40; y < h - 10; y += kGridPx)
    for (double x = app.panel_width() + 10; x < w - 10 - kDragFrames * kDragStepPx; x += kGridPx)
      if (app.hits_model(x, y) && app.hits_model(x + kDragFrames * kDragStepPx, y)) candidates.emplace_back(x, y);
  if (candidates.empty()) throw Error(ErrorKind::BadInput, "measure_strokes: the model is not in view (fit the view)");
  for (int k = 0; k < n; ++k) starts_.push_back(candidates[(size_t(k) * candidates.size() + candidates.size() / 2) / size_t(n)]);
  auto_before_ = app.auto_generate();
  app.set_auto_generate(true);
}

bool StrokeMeasure::step(App& app) {
  if (stroke_ >= starts_.size()) return true;
  const auto [x, y] = starts_[stroke_];
  if (waiting_since_ < 0) {
    // The drag: pointer to the start, press, kDragFrames moves, release (one per frame).
    if (frame_ == 0) {
      q_before_ = app.document().quality_version();
      app.set_brush(Tool::Paint, 3.0f, stroke_ % 2 == 0 ? 1.0f : 0.0f, 1.0f);
    }
    const bool down = frame_ >= 1 && frame_ <= kDragFrames + 1;
    const double dx = std::clamp(frame_ - 1, 0, kDragFrames) * kDragStepPx;
    app.set_pointer(App::Pointer{x + dx, y, down});
    if (++frame_ <= kDragFrames + 3) return false;
    q_after_ = app.document().quality_version();
    if (q_after_ == q_before_) {
      ++unchanged_;  // nothing to regenerate: not a measurement
      frame_ = 0;
      ++stroke_;
      return false;
    }
    waiting_since_ = app.now();
    return false;
  }
  const bool drawn = app.drawn_quality() >= q_after_;
  const bool late = app.now() - waiting_since_ > timeout_s_;
  if (!drawn && !late) return false;
  if (drawn) latencies_.push_back(app.drawn_at() - app.stroke_ended_at());
  else ++timed_out_;
  waiting_since_ = -1;
  frame_ = 0;
  if (++stroke_ < starts_.size()) return false;
  finish(app);
  return true;
}

void StrokeMeasure::finish(App& app) {
  app.set_pointer(std::nullopt);
  app.set_auto_generate(auto_before_);
  std::vector<double> s = latencies_;
  std::sort(s.begin(), s.end());
  auto at = [&](double p) { return s.empty() ? 0.0 : s[std::min(s.size() - 1, size_t(p * double(s.size() - 1) + 0.5))]; };
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  const nlohmann::json j = {{"strokes", starts_.size()},
                            {"drawn", latencies_.size()},
                            {"unchanged", unchanged_},
                            {"timed_out", timed_out_},
                            {"median_s", at(0.5)},
                            {"p95_s", at(0.95)},
                            {"max_s", s.empty() ? 0.0 : s.back()},
                            {"latencies_s", latencies_},
                            {"load_avg_1min", load[0]},
                            {"faces", app.document().placed_mesh().faces.size()}};
  write_file_atomically(out_, [&](std::ostream& o) { o << j.dump(2) << "\n"; });
  std::fprintf(stderr, "curvy-studio: %zu strokes drawn, median %.3f s, p95 %.3f s, max %.3f s (load %.1f)\n",
               latencies_.size(), at(0.5), at(0.95), s.empty() ? 0.0 : s.back(), load[0]);
}

}  // namespace curvy::studio
