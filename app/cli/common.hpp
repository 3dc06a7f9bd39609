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
#include "curvy/settings/settings.hpp"

namespace curvy::cli {

/// --profile / --config / --set, in the order they apply.
struct SettingsArgs {
  std::vector<std::string> profiles;
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
};

void add_settings_args(CLI::App* cmd, SettingsArgs& a);
/// Defaults, then profiles, then --config files, then --set; validated. Throws curvy::Error.
Settings build_settings(const SettingsArgs& a);
/// The settings files a run reads (--profile files, --config files), as inputs of `io`.
void add_settings_inputs(OutputSet& io, const SettingsArgs& a);
/// For output file options: "" is an error at parse time, before any work.
extern const CLI::Validator NonEmptyFileName;
/// For float options: NaN and infinity are errors.
extern const CLI::Validator FiniteNumber;
/// data/profiles next to the executable (build tree or install), or $CURVY_DATA_DIR/profiles.
std::filesystem::path profiles_dir();
/// Stage lines on stderr unless quiet.
Progress make_progress(bool quiet);
std::string fmt_time(double seconds);
/// The file name's extension in lower case (".stl"), for choosing output formats.
std::string lower_extension(const std::string& path);

/// A registered subcommand: run() is called when it was selected on the command line.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

}  // namespace curvy::cli
