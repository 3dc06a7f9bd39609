#pragma once
// Line tests shared by the reader of their G-code and the removal of their support: the
// lines the G-code reader gives no move for, or that mark features and layers.
#include <cctype>
#include <cstdlib>
#include <string>
#include <string_view>

namespace curvy::inject_detail {

inline bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

inline std::string_view trim_left(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

/// A feature comment line (;TYPE:, ; FEATURE:, Simplify3D's ; feature).
inline bool is_type_line(std::string_view l) {
  if (!starts_with(l, ";")) return false;
  const std::string_view t = trim_left(l.substr(1));
  return starts_with(t, "TYPE:") || starts_with(t, "FEATURE:") || starts_with(t, "feature ");
}

/// G10 (retract) / G11 (recover): 1 / 2; 0 otherwise.
inline int firmware_retraction(std::string_view l) {
  l = trim_left(l);
  if (l.size() < 3 || (l[0] != 'G' && l[0] != 'g') || l[1] != '1') return 0;
  if (l[2] != '0' && l[2] != '1') return 0;
  if (l.size() > 3 && std::isdigit(static_cast<unsigned char>(l[3]))) return 0;
  return l[2] == '0' ? 1 : 2;
}

/// "G1 F600" (a feed rate and nothing else): the feed in mm/s, else a negative value.
inline double feed_only(std::string_view l) {
  const size_t c = l.find(';');
  if (c != std::string_view::npos) l = l.substr(0, c);
  l = trim_left(l);
  if (l.size() < 3 || (l[0] != 'G' && l[0] != 'g') || (l[1] != '0' && l[1] != '1') || (l[2] != ' ' && l[2] != '\t'))
    return -1;
  l = trim_left(l.substr(2));
  if (l.empty() || (l[0] != 'F' && l[0] != 'f')) return -1;
  const std::string word(l.substr(1));
  char* end = nullptr;
  const double f = std::strtod(word.c_str(), &end);
  if (end == word.c_str()) return -1;
  for (const char* p = end; *p; ++p)
    if (*p != ' ' && *p != '\t') return -1;
  return f / 60;
}

/// "G92 ... E<v>": the E register it sets (true and `e`), else false.
inline bool g92_e(std::string_view l, double& e) {
  const size_t c = l.find(';');
  if (c != std::string_view::npos) l = l.substr(0, c);
  l = trim_left(l);
  if (l.size() < 3 || (l[0] != 'G' && l[0] != 'g') || l.substr(1, 2) != "92") return false;
  if (l.size() > 3 && l[3] != ' ' && l[3] != '\t') return false;
  for (size_t i = 3; i < l.size(); ++i)
    if ((l[i] == 'E' || l[i] == 'e') && (l[i - 1] == ' ' || l[i - 1] == '\t')) {
      const std::string word(l.substr(i + 1));
      char* end = nullptr;
      e = std::strtod(word.c_str(), &end);
      return end != word.c_str();
    }
  return false;
}

inline bool is_marker_line(std::string_view l) {
  if (l.empty() || l[0] != ';') return false;
  const std::string_view t = trim_left(l.substr(1));
  return t == "LAYER_CHANGE" || t == "CHANGE_LAYER" || starts_with(t, "LAYER:") || starts_with(t, "layer ");
}

/// The feature name of a feature comment line ("Support material", "SUPPORT", "Support").
inline std::string_view feature_name(std::string_view l) {
  std::string_view t = trim_left(l.substr(1));
  if (starts_with(t, "TYPE:")) t = t.substr(5);
  else if (starts_with(t, "FEATURE:")) t = t.substr(8);
  else if (starts_with(t, "feature ")) t = t.substr(8);
  return trim_left(t);
}

/// Whether a feature comment names support (any slicer's spelling, interface included).
inline bool is_support_feature(std::string_view l) {
  const std::string_view n = feature_name(l);
  std::string lower(n);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower.find("support") != std::string::npos;
}

}  // namespace curvy::inject_detail
