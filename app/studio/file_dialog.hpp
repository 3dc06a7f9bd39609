#pragma once
// A small file browser in ImGui: a path field and a listing of the current
// folder (folders first, then files with the wanted extensions).
#include <filesystem>
#include <string>
#include <vector>

namespace curvy::studio {

class FileDialog {
 public:
  /// Opens the dialog; `extensions` like {".stl", ".obj"} (empty: all files). `save` allows new names.
  /// `start`: a folder, or a file whose name is offered; empty: the folder last chosen from.
  void open(const std::string& title, std::vector<std::string> extensions, bool save,
            const std::filesystem::path& start = {});
  /// Draws it (once a frame); returns true on the frame a file was chosen, set in `chosen`.
  bool draw(std::filesystem::path& chosen);
  bool visible() const { return visible_; }
  const std::filesystem::path& last_dir() const { return last_dir_; }
  void set_last_dir(std::filesystem::path d) { last_dir_ = std::move(d); }
  /// What the dialog is for (set by the caller with open()).
  int purpose = 0;

 private:
  void list(const std::filesystem::path& dir);
  std::string title_;
  std::vector<std::string> ext_;
  bool save_ = false, visible_ = false, popup_pending_ = false;
  std::filesystem::path dir_, last_dir_;
  std::string path_text_, error_;
  std::vector<std::filesystem::path> dirs_, files_;
};

}  // namespace curvy::studio
