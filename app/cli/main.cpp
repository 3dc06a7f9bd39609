// curvy: command-line front end. Arguments -> Settings -> pipeline; no
// algorithms here. Exit codes: 0 ok, 1 bad input or settings, 2 internal error.
#include <CLI/CLI.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/settings/schema.hpp"

#ifndef CURVY_SOURCE_DATA_DIR
#define CURVY_SOURCE_DATA_DIR ""
#endif

namespace fs = std::filesystem;
using namespace curvy;

namespace {

struct SettingsArgs {
  std::vector<std::string> profiles;
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
};

void add_settings_args(CLI::App* cmd, SettingsArgs& a) {
  cmd->add_option("--profile", a.profiles,
                  "bundled printer profile name (see data/profiles) or a JSON file; applied first");
  cmd->add_option("--config", a.configs, "JSON settings file; later files override earlier ones");
  cmd->add_option("--set", a.overrides, "override one key: section.key=value (repeatable)");
}

fs::path profiles_dir() {
  if (const char* env = std::getenv("CURVY_DATA_DIR")) return fs::path(env) / "profiles";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& cand : {exe.parent_path() / "../share/curvy/profiles", exe.parent_path() / "../../data/profiles"})
      if (fs::is_directory(cand, ec)) return cand;
  }
  return fs::path(CURVY_SOURCE_DATA_DIR) / "profiles";
}

Settings build_settings(const SettingsArgs& a) {
  Settings s;
  for (const auto& p : a.profiles) {
    fs::path file = p;
    if (!fs::exists(file)) file = profiles_dir() / (p + ".json");
    if (!fs::exists(file)) {
      std::string names;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(profiles_dir(), ec))
        if (e.path().extension() == ".json") names += " " + e.path().stem().string();
      throw Error(ErrorKind::BadSettings, "unknown profile '" + p + "'; bundled profiles:" + names);
    }
    apply_json_file(s, file);
  }
  for (const auto& c : a.configs) apply_json_file(s, c);
  for (const auto& o : a.overrides) apply_override(s, o);
  validate_settings(s);
  return s;
}

std::string fmt_time(double s) {
  const long t = std::lround(s);
  char buf[64];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh %ldm %lds", t / 3600, (t % 3600) / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ldm %lds", t / 60, t % 60);
  return buf;
}

/// Progress on stderr, one line per stage (and a final newline), unless quiet.
Progress make_progress(bool quiet) {
  Progress p;
  if (quiet) return p;
  p.report = [last = std::string()](std::string_view stage, double fraction) mutable {
    if (stage != last) {
      std::fprintf(stderr, "curvy: %.*s...\n", int(stage.size()), stage.data());
      last = std::string(stage);
    }
    (void)fraction;
  };
  return p;
}

int cmd_slice(const std::string& model, const std::string& out, const std::string& stats, const SettingsArgs& a,
              bool quiet) {
  const Settings s = build_settings(a);
  const SliceJobResult r = run_slice_job(model, s, out, make_progress(quiet));
  if (!quiet)
    for (const auto& m : r.messages) std::fprintf(stderr, "curvy: %s\n", m.c_str());
  if (!stats.empty()) {
    const std::string json = slice_stats_json(r);
    write_file_atomically(stats, [&](std::ostream& o) { o << json << "\n"; });
  }
  if (!quiet) {
    std::printf("%s: %zu layers, %.1f x %.1f x %.1f mm\n", out.c_str(), r.gcode.layers, r.placement.size_mm.x,
                r.placement.size_mm.y, r.placement.size_mm.z);
    std::printf("  filament %.2f m (%.2f cm3, %.1f g), estimated time %s\n", r.gcode.filament_mm / 1000,
                r.gcode.filament_cm3, r.gcode.filament_g, fmt_time(r.gcode.print_time_s).c_str());
    std::printf("  sliced in %.2f s (", r.timings.total());
    for (size_t i = 0; i < r.timings.stages.size(); ++i)
      std::printf("%s%s %.2f", i ? ", " : "", r.timings.stages[i].first.c_str(), r.timings.stages[i].second);
    std::printf(")\n");
  }
  return 0;
}

int cmd_place(const std::string& model, const std::string& out, const SettingsArgs& a, bool quiet) {
  const Settings s = build_settings(a);
  SliceJobResult r;
  const TriangleMesh mesh = load_placed_mesh(model, s, r);
  std::string ext = fs::path(out).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".stl") write_stl(mesh, out);
  else if (ext == ".ply") write_ply(mesh, out);
  else throw Error(ErrorKind::BadInput, "output '" + out + "': use a .stl or .ply file name");
  if (!quiet) {
    for (const auto& m : r.messages) std::fprintf(stderr, "curvy: %s\n", m.c_str());
    std::printf("%s: %zu faces, %.1f x %.1f x %.1f mm\n", out.c_str(), mesh.faces.size(), r.placement.size_mm.x,
                r.placement.size_mm.y, r.placement.size_mm.z);
  }
  return 0;
}

int cmd_config(bool dump, bool json, const SettingsArgs& a) {
  const Settings s = build_settings(a);
  if (json) std::cout << settings_to_json(s) << "\n";
  else if (dump) std::cout << describe_settings(s);
  else std::cout << "use --dump (every key with its value, unit, range and meaning) or --json\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Curvy: varying-density support structures for FFF printing (and the slicer around them)"};
  app.set_version_flag("--version", "curvy 0.1.0");
  app.require_subcommand(1);

  auto* slice = app.add_subcommand("slice", "slice a mesh (STL, OBJ, PLY, 3MF) into G-code");
  std::string model, out, stats;
  bool quiet = false;
  SettingsArgs slice_args;
  slice->add_option("model", model, "mesh file")->required();
  slice->add_option("-o,--output", out, "G-code file to write (written atomically)")->required();
  slice->add_option("--stats", stats, "write statistics (layers, filament, time, timings) as JSON");
  slice->add_flag("-q,--quiet", quiet, "no progress or summary");
  add_settings_args(slice, slice_args);

  auto* place = app.add_subcommand("place", "load, repair, scale, rotate and drop a mesh on the bed; write STL or PLY");
  std::string place_model, place_out;
  SettingsArgs place_args;
  place->add_option("model", place_model, "mesh file")->required();
  place->add_option("-o,--output", place_out, "mesh file to write (.stl or .ply)")->required();
  place->add_flag("-q,--quiet", quiet, "no summary");
  add_settings_args(place, place_args);

  auto* config = app.add_subcommand("config", "show settings: every key, default, unit, range and meaning");
  bool dump = false, json = false;
  SettingsArgs config_args;
  config->add_flag("--dump", dump, "list every key with its value, unit, range and meaning");
  config->add_flag("--json", json, "print the effective settings as JSON (usable with --config)");
  add_settings_args(config, config_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    if (*slice) return cmd_slice(model, out, stats, slice_args, quiet);
    if (*place) return cmd_place(place_model, place_out, place_args, quiet);
    if (*config) return cmd_config(dump, json, config_args);
  } catch (const Error& e) {
    std::fprintf(stderr, "curvy: error: %s\n", e.what());
    return e.kind() == ErrorKind::Internal ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvy: internal error: %s\nplease report this with the command line and the model\n",
                 e.what());
    return 2;
  }
  return 0;
}
