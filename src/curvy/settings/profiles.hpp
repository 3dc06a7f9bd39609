#pragma once
// Where settings come from: the bundled printer profiles (data/profiles) and
// the layering defaults -> profiles -> JSON files -> key=value overrides that
// the CLI and the Studio both apply.
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/settings/settings.hpp"

namespace curvy {

/// The settings sources of one run, in the order they apply.
struct SettingsSources {
  std::vector<std::string> profiles;   ///< bundled profile names (prusa_mk3s) or JSON file paths
  std::vector<std::string> configs;    ///< JSON settings files; later ones override earlier ones
  std::vector<std::string> overrides;  ///< "section.key=value"
};

/// The bundled profiles' folder: $CURVY_DATA_DIR/profiles when set, else
/// share/curvy/profiles or data/profiles next to the running executable
/// (install or build tree), else the source tree's data/profiles.
std::filesystem::path profiles_dir();
/// The names of the bundled profiles (file stems in profiles_dir()), sorted.
std::vector<std::string> bundled_profiles();
/// The file a profile argument names: an existing file, else the bundled
/// profile of that name; empty when neither exists.
std::filesystem::path profile_file(const std::string& name_or_path);

/// Defaults, then the profiles, then the config files, then the overrides;
/// validated. Throws Error(BadSettings) naming the profile, file or key (an
/// unknown profile lists the bundled ones).
Settings load_settings(const SettingsSources& sources);

}  // namespace curvy
