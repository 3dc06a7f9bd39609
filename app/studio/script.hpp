#pragma once
// Scripted runs (`curvy-studio --script SCRIPT.json`): a JSON list of UI
// actions performed one after another in the real window, waiting for jobs and
// frames as a user would. Relative paths are relative to the script's folder. Exit 0 when every action succeeded; otherwise the
// first failing action is named on stderr and the exit code is 1.
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace curvy::studio {

class App;
class StrokeMeasure;

class ScriptRunner {
 public:
  /// Reads the script; throws Error(BadInput) naming the file and what is wrong.
  explicit ScriptRunner(const std::filesystem::path& script);
  ~ScriptRunner();
  /// Called once a frame: starts the next action or checks the running one.
  void step(App& app);
  bool finished() const { return finished_; }
  int exit_code() const { return code_; }

 private:
  enum class Wait { None, Job, Screenshot, Fps, Frames, LayerView, Autosave, ExpectError, Strokes, File, Seconds };
  /// The actions about unsaved work, the window and notices (quit, unsaved, ui_state, ...).
  bool start_window_action(App& app, const std::string& name, const nlohmann::json& arg,
                           const std::filesystem::path& base);
  void start(App& app, const std::string& name, const nlohmann::json& arg);
  /// The stable-pose actions (script_orient.cpp); false when `name` is another action.
  bool start_orient_action(App& app, const std::string& name, const nlohmann::json& arg,
                           const std::filesystem::path& base);
  void fail(const std::string& message);
  std::string current() const;

  std::filesystem::path file_;
  std::function<void()> after_job_;  ///< runs once the awaited job has finished (its output files)
  nlohmann::json actions_;
  size_t next_ = 0;
  Wait wait_ = Wait::None;
  int frames_left_ = 0;
  std::string expect_text_;  ///< expect_error: what the dialog must say
  std::chrono::steady_clock::time_point wait_started_;
  std::filesystem::path fps_out_;
  std::unique_ptr<StrokeMeasure> strokes_;
  std::filesystem::path wait_file_;
  double wait_until_ = 0;
  bool fps_painting_ = false;
  bool finished_ = false;
  int code_ = 0;
};

}  // namespace curvy::studio
