#pragma once
// The settings schema: every key with its type, default, unit, range and
// meaning, and the only code that maps key strings to Settings fields.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "curvy/settings/settings.hpp"

namespace curvy {

enum class SettingType { Number, Integer, Boolean, String, Choice, Vec3 };

/// One key of the schema.
struct SettingInfo {
  std::string key;      ///< "section.name"
  SettingType type;
  std::string unit;     ///< "mm", "mm/s", "deg", "" ...
  std::string doc;      ///< one line of meaning
  double min = 0, max = 0;          ///< inclusive range for numbers (ignored when min > max)
  std::vector<std::string> choices; ///< for Choice
  std::function<std::string(const Settings&)> get;          ///< value as text (JSON-like)
  std::function<void(Settings&, const std::string&)> set;   ///< parse text and assign; throws
};

/// All keys, in documentation order.
const std::vector<SettingInfo>& settings_schema();
/// The key's entry, or nullptr.
const SettingInfo* find_setting(const std::string& key);

/// Applies `key=value` (value in the key's text form: 0.2, true, "y", [0,0,90]).
/// Throws Error(BadSettings) naming the key for unknown keys, bad values and
/// out-of-range values (with the allowed range).
void apply_override(Settings& s, const std::string& assignment);
void apply_setting(Settings& s, const std::string& key, const std::string& value);
/// The key's current value in its text form ("y", "uniform", 0.2), as apply_setting reads it.
/// Throws Error(BadSettings) for an unknown key.
std::string setting_text(const Settings& s, const std::string& key);

/// Loads a JSON file of nested sections ({"print": {"layer_height": 0.1}}) or
/// flat keys ({"print.layer_height": 0.1}) on top of `s`. Throws naming the file and key.
void apply_json_file(Settings& s, const std::filesystem::path& path);
void apply_json_text(Settings& s, const std::string& text, const std::string& source);

/// Checks relations between keys (first layer not thicker than the nozzle, ...).
void validate_settings(const Settings& s);

/// Every key with its current value, for G-code footers and `config --dump`.
std::vector<std::pair<std::string, std::string>> settings_values(const Settings& s);
/// Human-readable table: key, default, unit, range, meaning.
std::string describe_settings(const Settings& defaults);
/// Nested JSON of every key's current value.
std::string settings_to_json(const Settings& s);

}  // namespace curvy
