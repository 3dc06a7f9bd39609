// GTK 3's file chooser (libgtk-3), shown from the GLFW window's thread: gtk_dialog_run
// spins GTK's own loop until the answer, then the pending GTK events are let through so
// the dialog is gone before the Studio draws its next frame.
#include <gtk/gtk.h>

#include <cctype>

#include "native_dialog.hpp"

namespace curvy::studio {

bool native_dialog_available() {
  static const bool ok = gtk_init_check(nullptr, nullptr);
  return ok;
}

std::optional<std::filesystem::path> run_native_dialog(const NativeDialogRequest& r) {
  if (!native_dialog_available()) return std::nullopt;
  GtkWidget* d = gtk_file_chooser_dialog_new(
      r.title.c_str(), nullptr, r.save ? GTK_FILE_CHOOSER_ACTION_SAVE : GTK_FILE_CHOOSER_ACTION_OPEN, "_Cancel",
      GTK_RESPONSE_CANCEL, r.save ? "_Save" : "_Open", GTK_RESPONSE_ACCEPT, nullptr);
  // No GTK parent window to be transient for (the Studio's is GLFW's): kept above it.
  gtk_window_set_keep_above(GTK_WINDOW(d), TRUE);
  GtkFileChooser* c = GTK_FILE_CHOOSER(d);
  gtk_file_chooser_set_do_overwrite_confirmation(c, TRUE);
  gtk_file_chooser_set_local_only(c, TRUE);
  if (!r.folder.empty()) gtk_file_chooser_set_current_folder(c, r.folder.c_str());
  if (r.save && !r.file_name.empty()) gtk_file_chooser_set_current_name(c, r.file_name.c_str());
  if (!r.extensions.empty()) {
    GtkFileFilter* f = gtk_file_filter_new();
    std::string name;
    for (const std::string& e : r.extensions) {
      std::string upper = e;
      for (char& ch : upper) ch = char(std::toupper(static_cast<unsigned char>(ch)));
      gtk_file_filter_add_pattern(f, ("*" + e).c_str());
      gtk_file_filter_add_pattern(f, ("*" + upper).c_str());
      name += (name.empty() ? "" : ", ") + e;
    }
    gtk_file_filter_set_name(f, name.c_str());
    gtk_file_chooser_add_filter(c, f);
    GtkFileFilter* all = gtk_file_filter_new();
    gtk_file_filter_add_pattern(all, "*");
    gtk_file_filter_set_name(all, "All files");
    gtk_file_chooser_add_filter(c, all);
  }
  std::optional<std::filesystem::path> chosen;
  if (gtk_dialog_run(GTK_DIALOG(d)) == GTK_RESPONSE_ACCEPT) {
    if (char* name = gtk_file_chooser_get_filename(c)) {
      chosen = std::filesystem::path(name);
      g_free(name);
    }
  }
  gtk_widget_destroy(d);
  while (gtk_events_pending()) gtk_main_iteration();
  return chosen;
}

}  // namespace curvy::studio
