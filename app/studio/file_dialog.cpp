#include "file_dialog.hpp"

#include "native_dialog.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>

namespace fs = std::filesystem;

namespace curvy::studio {

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

void FileDialog::open(const std::string& title, std::vector<std::string> extensions, bool save,
                      const fs::path& start) {
  title_ = title;
  ext_ = std::move(extensions);
  save_ = save;
  visible_ = popup_pending_ = true;
  enter_armed_ = false;
  error_.clear();
  std::error_code ec;
  // The folder of the last file chosen, as desktop dialogs remember it.
  fs::path dir = !start.empty() ? start : !last_dir_.empty() ? last_dir_ : fs::current_path(ec);
  if (!fs::is_directory(dir, ec)) {
    path_text_ = dir.string();
    dir = dir.parent_path();
  } else {
    path_text_ = (dir / "").string();
  }
  list(dir.empty() ? fs::path("/") : dir);
}

void FileDialog::list(const fs::path& dir) {
  std::error_code ec;
  dirs_.clear();
  files_.clear();
  dir_ = fs::weakly_canonical(dir, ec);
  if (ec) dir_ = dir;
  for (fs::directory_iterator it(dir_, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
       it.increment(ec)) {
    const fs::path p = it->path();
    if (p.filename().string().rfind('.', 0) == 0) continue;  // hidden
    if (it->is_directory(ec)) {
      dirs_.push_back(p);
    } else if (ext_.empty() || std::find(ext_.begin(), ext_.end(), lower(p.extension().string())) != ext_.end()) {
      files_.push_back(p);
    }
  }
  if (ec) error_ = "cannot list " + dir_.string() + ": " + ec.message();
  std::sort(dirs_.begin(), dirs_.end());
  std::sort(files_.begin(), files_.end());
}

bool FileDialog::draw_native(fs::path& chosen) {
  visible_ = false;
  NativeDialogRequest r{title_, ext_, save_, dir_, {}};
  if (save_ && !path_text_.empty() && path_text_.back() != '/') r.file_name = fs::path(path_text_).filename().string();
  const auto got = run_native_dialog(r);
  if (!got) return false;
  chosen = *got;
  last_dir_ = got->parent_path();
  return true;
}

bool FileDialog::draw(fs::path& chosen) {
  if (!visible_) return false;
  if (native_ && native_dialog_available()) return draw_native(chosen);
  if (popup_pending_) {
    ImGui::OpenPopup(title_.c_str());
    popup_pending_ = false;
  }
  bool done = false;
  ImGui::SetNextWindowSize(ImVec2(640, 460), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal(title_.c_str(), nullptr)) {
    ImGui::TextUnformatted(dir_.string().c_str());
    ImGui::SetNextItemWidth(-1);
    // The path field has the keyboard when the dialog opens and after Enter went to a
    // folder, all of it selected as in a location bar: a path or a name typed replaces it
    // (a name is taken in the folder shown), Enter takes what is offered.
    if (ImGui::IsWindowAppearing() || refocus_) ImGui::SetKeyboardFocusHere();
    refocus_ = false;
    if (!ImGui::IsKeyDown(ImGui::GetKeyIndex(ImGuiKey_Enter)) && !ImGui::IsKeyDown(ImGui::GetKeyIndex(ImGuiKey_KeyPadEnter)))
      enter_armed_ = true;
    const bool typed_enter = ImGui::InputText("##path", &path_text_,
                                              ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    const bool enter = typed_enter && enter_armed_;
    if (typed_enter && !enter_armed_) refocus_ = true;  // Enter let go of the field: it keeps the keyboard
    ImGui::BeginChild("listing", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 1.6f), true);
    fs::path go;
    if (dir_.has_parent_path() && dir_ != dir_.root_path() && ImGui::Selectable("[..]")) go = dir_.parent_path();
    for (const auto& d : dirs_)
      if (ImGui::Selectable(("[" + d.filename().string() + "]").c_str())) go = d;
    for (const auto& f : files_) {
      const bool selected = path_text_ == f.string();
      if (ImGui::Selectable(f.filename().string().c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
        path_text_ = f.string();
        if (ImGui::IsMouseDoubleClicked(0)) done = true;
      }
    }
    ImGui::EndChild();
    if (!go.empty()) {
      list(go);
      path_text_ = (dir_ / "").string();
    }
    if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", error_.c_str());
    if (ImGui::Button(save_ ? "Save" : "Open", ImVec2(100, 0)) || enter) done = true;
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      visible_ = false;
      ImGui::CloseCurrentPopup();
    }
    if (done) {
      std::error_code ec;
      fs::path p = path_text_;
      if (p.is_relative()) p = dir_ / p;
      if (fs::is_directory(p, ec)) {  // a folder typed in: go there
        list(p);
        path_text_ = (dir_ / "").string();
        done = false;
        refocus_ = true;
      } else if (!save_ && !fs::exists(p, ec)) {
        error_ = "no such file: " + p.string();
        done = false;
      } else {
        chosen = p;
        last_dir_ = p.parent_path();
        visible_ = false;
        ImGui::CloseCurrentPopup();
      }
    }
    ImGui::EndPopup();
  }
  return done;
}

}  // namespace curvy::studio
