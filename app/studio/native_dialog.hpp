#pragma once
// The desktop's own file chooser: GTK 3's, where the build found Debian's libgtk-3-dev
// and a display is open. Without it (or with CURVY_STUDIO_FILE_DIALOG=builtin, and in
// scripted runs, which have no user to answer it) the Studio's built-in dialog is used.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace curvy::studio {

/// What to ask for.
struct NativeDialogRequest {
  std::string title;
  std::vector<std::string> extensions;  ///< like {".stl", ".obj"}; empty: all files
  bool save = false;                    ///< a new name may be typed (overwriting is confirmed)
  std::filesystem::path folder;         ///< where it opens
  std::string file_name;                ///< offered as the name (save)
};

/// Whether this build has a native dialog and the desktop can show it.
bool native_dialog_available();
/// Shows it and waits for the answer, as a modal dialog does: the chosen file, or none
/// when cancelled.
std::optional<std::filesystem::path> run_native_dialog(const NativeDialogRequest& r);

}  // namespace curvy::studio
