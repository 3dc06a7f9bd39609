#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvy/core/error.hpp"
#include "curvy/settings/schema.hpp"

namespace curvy {

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& key) {
  const SettingInfo* best = nullptr;
  size_t best_d = 1000;
  const std::string tail = key.substr(key.find('.') == std::string::npos ? 0 : key.find('.') + 1);
  for (const auto& i : settings_schema()) {
    const std::string itail = i.key.substr(i.key.find('.') + 1);
    const size_t d = std::min(edit_distance(key, i.key), edit_distance(tail, itail) + 1);
    if (d < best_d) { best_d = d; best = &i; }
  }
  if (best && best_d <= std::max<size_t>(3, key.size() / 3)) return "; did you mean '" + best->key + "'?";
  return "; run 'curvy config --dump' to list every key";
}

std::string json_value_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

void apply_json(Settings& s, const nlohmann::json& j, const std::string& prefix, const std::string& source) {
  if (!j.is_object()) {
    throw Error(ErrorKind::BadSettings, source + ": expected a JSON object" +
                                            (prefix.empty() ? "" : " for section '" + prefix + "'"));
  }
  for (const auto& [name, value] : j.items()) {
    if (!prefix.empty() || name.find('.') != std::string::npos || !value.is_object()) {
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      if (value.is_object() && !find_setting(key)) {
        apply_json(s, value, key, source);
        continue;
      }
      try {
        apply_setting(s, key, json_value_text(value));
      } catch (const Error& e) {
        throw Error(ErrorKind::BadSettings, source + ": " + e.what());
      }
    } else {
      apply_json(s, value, name, source);
    }
  }
}

// A first pass over the text that builds nothing: refuses nesting deeper than
// kMaxJsonDepth (the DOM and apply_json recurse) and names the key of a number
// out of the double range (1e999), which nlohmann reports without the key.
constexpr int kMaxJsonDepth = 64;

std::string cut(const std::string& s, size_t n = 40) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

struct JsonChecker {
  using json = nlohmann::json;
  std::vector<std::string> path{""};  // the key at each open level
  std::string error;

  std::string where() const {
    std::string k;
    for (const auto& p : path)
      if (!p.empty()) k += (k.empty() ? "" : ".") + p;
    return k;
  }
  bool value() { return true; }
  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value(); }
  bool string(json::string_t&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool open() {
    if (path.size() > size_t(kMaxJsonDepth)) {
      error = "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels" +
              (where().empty() ? "" : " (under '" + cut(where(), 200) + "')") + "; settings files are flat sections";
      return false;
    }
    path.emplace_back();
    return true;
  }
  bool start_object(std::size_t) { return open(); }
  bool start_array(std::size_t) { return open(); }
  bool end_object() { path.pop_back(); return true; }
  bool end_array() { path.pop_back(); return true; }
  bool key(json::string_t& k) {
    path.back() = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) {
    if (e.id == 406)  // number overflow
      error = "setting '" + cut(where(), 200) + "': the number " + cut(token) + " is out of range";
    else
      error = "not valid JSON (" + cut(e.what(), 300) + ")";
    return false;
  }
};

}  // namespace

void apply_setting(Settings& s, const std::string& key, const std::string& value) {
  const SettingInfo* info = find_setting(key);
  if (!info) {
    if (key.size() > 100)  // no edit distances on a huge key, and no echo of it in full
      throw Error(ErrorKind::BadSettings, "unknown setting '" + key.substr(0, 60) + "...' (" +
                                              std::to_string(key.size()) + " characters)" + suggestion(""));
    throw Error(ErrorKind::BadSettings, "unknown setting '" + key + "'" + suggestion(key));
  }
  info->set(s, value);
}

void apply_override(Settings& s, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error(ErrorKind::BadSettings, "--set '" + cut(assignment, 60) +
                                            "': expected section.key=value, e.g. print.layer_height=0.1");
  }
  apply_setting(s, assignment.substr(0, eq), assignment.substr(eq + 1));
}

void apply_json_text(Settings& s, const std::string& text, const std::string& source) {
  {
    JsonChecker check;
    if (!nlohmann::json::sax_parse(text, &check) && !check.error.empty())
      throw Error(ErrorKind::BadSettings, source + ": " + check.error);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ErrorKind::BadSettings, source + ": not valid JSON (" + std::string(e.what()) +
                                            "); check commas and quotes near byte " + std::to_string(e.byte));
  }
  try {
    apply_json(s, j, "", source);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::BadSettings, source + ": unusable value (" + std::string(e.what()) + ")");
  }
}

void apply_json_file(Settings& s, const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw Error(ErrorKind::Io, "cannot open settings file '" + path.string() + "': check the path");
  if (fs::is_directory(st))
    throw Error(ErrorKind::BadSettings, "settings file '" + path.string() + "' is a directory, not a file");
  if (!fs::is_regular_file(st))
    throw Error(ErrorKind::BadSettings, "settings file '" + path.string() +
                                            "' is not a regular file (a device or pipe); settings are read from files");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxBytes)
    throw Error(ErrorKind::BadSettings, "settings file '" + path.string() + "' is " + std::to_string(size >> 20) +
                                            " MiB; the limit is 16 MiB (a settings file is a few KiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::Io, "cannot open settings file '" + path.string() + "': check the permissions");
  std::string text;
  char buf[1 << 16];
  while (in && text.size() <= kMaxBytes) {
    in.read(buf, sizeof buf);
    text.append(buf, size_t(in.gcount()));
  }
  if (text.size() > kMaxBytes)  // grew since file_size
    throw Error(ErrorKind::BadSettings, "settings file '" + path.string() + "' is over the limit of 16 MiB");
  apply_json_text(s, text, path.string());
}

void validate_settings(const Settings& s) {
  auto fail = [](const std::string& m) { throw Error(ErrorKind::BadSettings, m); };
  const double nozzle = s.printer.nozzle_diameter;
  if (s.print.layer_height > nozzle)
    fail("setting 'print.layer_height' (" + std::to_string(s.print.layer_height) +
         " mm) is thicker than the nozzle (" + std::to_string(nozzle) + " mm); use at most 75% of the nozzle");
  if (s.print.first_layer_height > nozzle)
    fail("setting 'print.first_layer_height' is thicker than the nozzle diameter; lower it");
  const std::pair<const char*, double> widths[] = {
      {"print.extrusion_width", s.print.extrusion_width},
      {"print.external_perimeter_width", s.print.external_perimeter_width},
      {"print.top_infill_width", s.print.top_infill_width},
      {"print.first_layer_width", s.print.first_layer_width}};
  for (const auto& [key, w] : widths) {
    if (w < std::max(s.print.layer_height, s.print.first_layer_height))
      fail(std::string("setting '") + key + "' must be at least the layer height (a bead is wider than tall)");
    if (w > 3 * nozzle) fail(std::string("setting '") + key + "' is over 3x the nozzle diameter");
  }
}

std::vector<std::pair<std::string, std::string>> settings_values(const Settings& s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& i : settings_schema()) {
    std::string v = i.get(s);
    // keep multi-line G-code templates on one comment line
    std::string esc;
    for (char c : v) esc += (c == '\n') ? std::string("\\n") : std::string(1, c);
    out.emplace_back(i.key, esc);
  }
  return out;
}

std::string describe_settings(const Settings& d) {
  std::ostringstream o;
  std::string section;
  for (const auto& i : settings_schema()) {
    const std::string sec = i.key.substr(0, i.key.find('.'));
    if (sec != section) {
      o << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    std::string v = i.get(d);
    if (v.find('\n') != std::string::npos) {
      std::string esc;
      for (char c : v) esc += (c == '\n') ? std::string("\\n") : std::string(1, c);
      v = "\"" + esc + "\"";
    }
    o << "  " << i.key << " = " << v;
    if (!i.unit.empty()) o << " " << i.unit;
    if (i.type == SettingType::Choice) {
      o << "  {";
      for (size_t k = 0; k < i.choices.size(); ++k) o << (k ? "|" : "") << i.choices[k];
      o << "}";
    } else if (i.min <= i.max) {
      o << "  [" << i.min << " .. " << i.max << "]";
    }
    o << "\n      " << i.doc << "\n";
  }
  return o.str();
}

std::string settings_to_json(const Settings& s) {
  nlohmann::ordered_json j;
  for (const auto& i : settings_schema()) {
    const std::string sec = i.key.substr(0, i.key.find('.'));
    const std::string name = i.key.substr(i.key.find('.') + 1);
    const std::string v = i.get(s);
    switch (i.type) {
      case SettingType::Number: j[sec][name] = std::stod(v); break;
      case SettingType::Integer: j[sec][name] = std::stoll(v); break;
      case SettingType::Boolean: j[sec][name] = (v == "true"); break;
      case SettingType::Vec3: j[sec][name] = nlohmann::json::parse(v); break;
      default: j[sec][name] = v; break;
    }
  }
  return j.dump(2);
}

}  // namespace curvy
