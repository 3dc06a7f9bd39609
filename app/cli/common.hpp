#pragma once
// Pieces every curvy command shares: settings arguments, progress, formatting.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/progress.hpp"
#include "curvy/settings/profiles.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy::cli {

/// --profile / --config / --set, in the order they apply; load_settings (settings/profiles.hpp) applies them.
using SettingsArgs = SettingsSources;

void add_settings_args(CLI::App* cmd, SettingsArgs& a);
/// The settings files a run reads (--profile files, --config files), as inputs of `io`.
void add_settings_inputs(OutputSet& io, const SettingsArgs& a);
/// For output file options: "" is an error at parse time, before any work.
extern const CLI::Validator NonEmptyFileName;
/// For float options: NaN and infinity are errors.
extern const CLI::Validator FiniteNumber;
/// Stage lines on stderr unless quiet.
Progress make_progress(bool quiet);
std::string fmt_time(double seconds);
/// `text` with control characters (C0 but newline and tab, DEL, and UTF-8 C1)
/// written as \xHH, so no message echoing a file name, a --set key or a file's
/// content can drive the terminal (an ESC[31m, a carriage return).
std::string printable(std::string_view text);
/// "curvy: <printable message>" on stderr.
void print_note(const std::string& message);
/// The file name's extension in lower case (".stl"), for choosing output formats.
std::string lower_extension(const std::string& path);

/// A registered subcommand: run() is called when it was selected on the command line.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

}  // namespace curvy::cli
