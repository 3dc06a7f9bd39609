#include "curvy/settings/profiles.hpp"

#include <algorithm>
#include <cstdlib>

#include "curvy/core/error.hpp"
#include "curvy/settings/schema.hpp"

#ifndef CURVY_SOURCE_DATA_DIR
#define CURVY_SOURCE_DATA_DIR ""
#endif

namespace fs = std::filesystem;

namespace curvy {

fs::path profiles_dir() {
  if (const char* env = std::getenv("CURVY_DATA_DIR")) return fs::path(env) / "profiles";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& cand :
         {exe.parent_path() / "../share/curvy/profiles", exe.parent_path() / "../../data/profiles"})
      if (fs::is_directory(cand, ec)) return cand;
  }
  return fs::path(CURVY_SOURCE_DATA_DIR) / "profiles";
}

std::vector<std::string> bundled_profiles() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(profiles_dir(), ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

fs::path profile_file(const std::string& p) {
  std::error_code ec;
  if (fs::exists(p, ec)) return p;
  const fs::path bundled = profiles_dir() / (p + ".json");
  if (fs::exists(bundled, ec)) return bundled;
  return {};
}

Settings load_settings(const SettingsSources& src) {
  Settings s;
  for (const auto& p : src.profiles) {
    const fs::path file = profile_file(p);
    if (file.empty()) {
      std::string names;
      for (const auto& n : bundled_profiles()) names += " " + n;
      throw Error(ErrorKind::BadSettings, "unknown profile '" + p + "'; bundled profiles:" + names);
    }
    apply_json_file(s, file);
  }
  for (const auto& c : src.configs) apply_json_file(s, c);
  for (const auto& o : src.overrides) apply_override(s, o);
  validate_settings(s);
  return s;
}

}  // namespace curvy
