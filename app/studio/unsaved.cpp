// Never lose painted work: the unsaved-changes question before Quit, Open and
// closing the window (Save / Discard / Cancel, as PrusaSlicer and Meshmixer ask),
// the window title's unsaved marker, transient notices and the import advice.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "app.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"

namespace fs = std::filesystem;

namespace curvy::studio {

namespace {
constexpr double kNoticeSeconds = 4;
}  // namespace

void App::request_open(const fs::path& path) {
  if (!doc_.modified()) return open(path);
  pending_ = PendingAction::Open;
  pending_path_ = path;
  ask_unsaved_ = true;
}

void App::request_quit() {
  if (!doc_.modified()) {
    quit_ = true;
    return;
  }
  pending_ = PendingAction::Quit;
  ask_unsaved_ = true;
}

void App::answer_unsaved(UnsavedAnswer a, const fs::path& path) {
  if (!ask_unsaved_ && pending_ == PendingAction::None)
    throw Error(ErrorKind::BadInput, "unsaved: no unsaved-changes question is open");
  ask_unsaved_ = false;
  switch (a) {
    case UnsavedAnswer::Cancel: pending_ = PendingAction::None; return;
    case UnsavedAnswer::Discard: return continue_pending();
    case UnsavedAnswer::Save: {
      const fs::path target = path.empty() ? project_path_ : path;
      if (target.empty()) {  // never saved: ask where, then go on
        ask_file(kSaveProject);
        save_then_continue_ = true;
        return;
      }
      try {
        save_project(target);
      } catch (...) {
        pending_ = PendingAction::None;  // not saved: nothing is thrown away
        throw;
      }
      return continue_pending();
    }
  }
}

void App::continue_pending() {
  save_then_continue_ = false;
  switch (std::exchange(pending_, PendingAction::None)) {
    case PendingAction::Quit: quit_ = true; break;
    case PendingAction::Open: open(pending_path_); break;
    case PendingAction::None: break;
  }
}

void App::draw_unsaved_dialog() {
  if (ask_unsaved_ && !ImGui::IsPopupOpen("Save changes?")) ImGui::OpenPopup("Save changes?");
  if (!ImGui::BeginPopupModal("Save changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  const std::string name = doc_.model_path().filename().string();
  ImGui::Text("%s has unsaved changes (painting, orientation or settings).", name.c_str());
  ImGui::TextUnformatted(pending_ == PendingAction::Quit ? "Save them before quitting?"
                                                         : "Save them before opening another model?");
  UnsavedAnswer answer = UnsavedAnswer::Cancel;
  bool answered = !ask_unsaved_;  // a script answered meanwhile
  if (ImGui::Button("Save", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ENTER)) answer = UnsavedAnswer::Save, answered = true;
  ImGui::SameLine();
  if (ImGui::Button("Discard", ImVec2(120, 0))) answer = UnsavedAnswer::Discard, answered = true;
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) answered = true;
  if (answered) {
    ImGui::CloseCurrentPopup();
    if (ask_unsaved_) guarded([&] { answer_unsaved(answer); });
  }
  ImGui::EndPopup();
}

void App::update_title() {
  std::string t = "Curvy Studio";
  if (doc_.has_model()) {
    const fs::path& shown = project_path_.empty() ? doc_.model_path() : project_path_;
    t = shown.filename().string() + (doc_.modified() ? "*" : "") + " - Curvy Studio";
  }
  if (t == title_) return;
  title_ = t;
  glfwSetWindowTitle(window_, title_.c_str());
}

void App::notify(std::string message) {
  std::fprintf(stderr, "curvy-studio: %s\n", message.c_str());
  notice_ = std::move(message);
  notice_until_ = glfwGetTime() + kNoticeSeconds;
}

std::string App::notice() const { return glfwGetTime() < notice_until_ ? notice_ : std::string(); }

void App::draw_notice() {
  const double left = notice_until_ - glfwGetTime();
  if (left <= 0 || notice_.empty()) return;
  const ImVec2 disp = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2((disp.x + float(panel_w_)) / 2, ImGui::GetFrameHeight() + 12), ImGuiCond_Always,
                          ImVec2(0.5f, 0));
  ImGui::SetNextWindowBgAlpha(0.85f * float(std::min(1.0, left)));  // fades in its last second
  ImGui::Begin("##notice", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  ImGui::TextColored(ImVec4(0.55f, 0.95f, 0.55f, 1), "%s", notice_.c_str());
  ImGui::End();
}

void App::draw_advice() {
  const ModelAdvice& a = doc_.advice();
  if (!a.fit_warning.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.7f, 0.25f, 1));
    ImGui::TextWrapped("%s", a.fit_warning.c_str());
    ImGui::PopStyleColor();
    ImGui::TextDisabled("change model.scale or the rotation (Model, Orientation)");
  }
  if (a.scale_hint.empty()) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.85f, 0.35f, 1));
  ImGui::TextWrapped("%s", a.scale_hint.c_str());
  ImGui::PopStyleColor();
  for (size_t k = 0; k < a.scale_offers.size(); ++k) {
    if (k > 0) ImGui::SameLine();
    const std::string label = a.scale_offers[k].first + "##offer" + std::to_string(k);
    if (ImGui::SmallButton(label.c_str())) guarded([&, s = a.scale_offers[k].second] { accept_scale_offer(s); });
  }
  if (a.offer_y_up && ImGui::SmallButton("Y is up (graphics model)")) guarded([&] { accept_y_up(); });
}

void App::accept_scale_offer(double scale) {
  char v[64];
  std::snprintf(v, sizeof v, "%.10g", scale);
  set_setting("model.scale", v);
  fit_pending_ = true;
  fit_view();
}

void App::accept_y_up() {
  set_setting("model.up", "y");
  fit_view();
}

void App::load_recent() {
  std::ifstream in(recent_file_);
  std::vector<fs::path> files;
  for (std::string line; std::getline(in, line) && files.size() < 8;)
    if (!line.empty()) files.emplace_back(line);
  // This run's files first (a model given on the command line), then the last run's.
  for (const fs::path& f : files)
    if (std::find(recent_.begin(), recent_.end(), f) == recent_.end() && recent_.size() < 8) recent_.push_back(f);
  if (dialog_.last_dir().empty() && !recent_.empty()) dialog_.set_last_dir(recent_.front().parent_path());
}

void App::save_recent() const {
  if (recent_file_.empty()) return;
  try {
    write_file_atomically(recent_file_, [&](std::ostream& out) {
      for (const fs::path& f : recent_) out << f.string() << "\n";
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvy-studio: cannot keep the recent files: %s\n", e.what());
  }
}

std::array<int, 2> App::window_size() const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return {w, h};
}

}  // namespace curvy::studio
