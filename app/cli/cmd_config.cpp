// curvy config --dump | --json: the settings schema and the effective values.
#include <iostream>

#include "commands.hpp"
#include "curvy/settings/schema.hpp"

namespace curvy::cli {

namespace {
struct ConfigArgs {
  bool dump = false, json = false;
  SettingsArgs settings;
};

int run_config(const ConfigArgs& a) {
  OutputSet io;  // writes only to stdout; the inputs are still checked
  add_settings_inputs(io, a.settings);
  const Settings s = load_settings(a.settings);
  if (a.json) std::cout << settings_to_json(s) << "\n";
  else if (a.dump) std::cout << describe_settings(s);
  else std::cout << "use --dump (every key with its value, unit, range and meaning) or --json\n";
  return 0;
}
}  // namespace

Command add_config_command(CLI::App& app) {
  auto a = std::make_shared<ConfigArgs>();
  auto* cmd = app.add_subcommand("config", "show settings: every key, default, unit, range and meaning");
  cmd->add_flag("--dump", a->dump, "list every key with its value, unit, range and meaning");
  cmd->add_flag("--json", a->json, "print the effective settings as JSON (usable with --config)");
  add_settings_args(cmd, a->settings);
  return {cmd, [a] { return run_config(*a); }};
}

}  // namespace curvy::cli
