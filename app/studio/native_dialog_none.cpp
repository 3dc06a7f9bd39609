// Built without GTK 3 (libgtk-3-dev missing): the built-in dialog is the only one.
#include "native_dialog.hpp"

namespace curvy::studio {

bool native_dialog_available() { return false; }

std::optional<std::filesystem::path> run_native_dialog(const NativeDialogRequest&) { return std::nullopt; }

}  // namespace curvy::studio
