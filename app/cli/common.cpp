#include "common.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "curvy/core/error.hpp"

namespace fs = std::filesystem;

namespace curvy::cli {

void add_settings_args(CLI::App* cmd, SettingsArgs& a) {
  cmd->add_option("--profile", a.profiles,
                  "bundled printer profile name (see data/profiles) or a JSON file; applied first");
  cmd->add_option("--config", a.configs, "JSON settings file; later files override earlier ones");
  cmd->add_option("--set", a.overrides, "override one key: section.key=value (repeatable)");
  cmd->add_option_function<std::string>(
         "--max-triangles",
         [&a](const std::string& n) { a.overrides.push_back("model.max_triangles=" + n); },
         "refuse mesh files with more triangles (default 20000000); the same as --set model.max_triangles=N")
      ->type_name("N");
}

const CLI::Validator NonEmptyFileName(
    [](std::string& s) { return s.empty() ? std::string("the file name is empty") : std::string(); }, "");

const CLI::Validator FiniteNumber(
    [](std::string& s) {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end != s.c_str() && !std::isfinite(v)) return "must be a finite number, not '" + s + "'";
      return std::string();
    },
    "");

void add_settings_inputs(OutputSet& io, const SettingsArgs& a) {
  for (const auto& p : a.profiles) io.add_input(profile_file(p), "the profile");
  for (const auto& c : a.configs) io.add_input(c, "the --config file");
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  auto hex = [&](unsigned char c) {
    static const char kHex[] = "0123456789abcdef";
    out += "\\x";
    out += kHex[c >> 4];
    out += kHex[c & 15];
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const bool c1 = c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
                    static_cast<unsigned char>(text[i + 1]) <= 0x9f;  // U+0080..U+009F
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      hex(c);
    } else if (c1) {
      hex(c);
      hex(static_cast<unsigned char>(text[++i]));
    } else {
      out += char(c);
    }
  }
  return out;
}

void print_note(const std::string& message) { std::fprintf(stderr, "curvy: %s\n", printable(message).c_str()); }

std::string fmt_time(double s) {
  const long t = std::lround(s);
  char buf[64];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh %ldm %lds", t / 3600, (t % 3600) / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ldm %lds", t / 60, t % 60);
  return buf;
}

Progress make_progress(bool quiet) {
  Progress p;
  if (quiet) return p;
  // A closed or full stderr (`2>&1 | head -1`) only ends the progress lines: the
  // job itself goes on (SIGPIPE is ignored, see install_signal_cleanup).
  p.report = [last = std::string(), lost = false](std::string_view stage, double) mutable {
    if (stage != last && !lost) {
      lost = std::fprintf(stderr, "curvy: %.*s...\n", int(stage.size()), stage.data()) < 0 || std::fflush(stderr) != 0;
      last = std::string(stage);
    }
  };
  return p;
}

}  // namespace curvy::cli
