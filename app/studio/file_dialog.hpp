#pragma once
// The file dialog: the desktop's own (native_dialog.hpp) when it is on, else a small
// browser in ImGui: a path field and a listing of the current folder (folders first,
// then files with the wanted extensions). Enter in the field opens a typed folder, a
// click on a folder goes there, a double click or Enter on a file takes it.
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
  /// Uses the desktop's dialog (when there is one) instead of the built-in one.
  void set_native(bool on) { native_ = on; }
  bool native() const { return native_; }
  // What the built-in dialog shows (scripts read it back): its folder and the path field.
  const std::string& title() const { return title_; }
  const std::filesystem::path& folder() const { return dir_; }
  const std::string& path_text() const { return path_text_; }

 private:
  void list(const std::filesystem::path& dir);
  std::string title_;
  std::vector<std::string> ext_;
  /// The desktop's dialog, on the frame after open(); true when a file was chosen.
  bool draw_native(std::filesystem::path& chosen);
  bool save_ = false, visible_ = false, popup_pending_ = false, native_ = false, refocus_ = false;
  /// Enter counts only once it has been up since the dialog opened: the Enter that closed
  /// the dialog before (Inject's two in a row), held a moment, must not confirm this one.
  bool enter_armed_ = false;
  std::filesystem::path dir_, last_dir_;
  std::string path_text_, error_;
  std::vector<std::filesystem::path> dirs_, files_;
};

}  // namespace curvy::studio
