#pragma once
// Every subcommand registers itself on the app and returns how to run it.
// To add a command: write cmd_<name>.cpp with add_<name>_command, declare it
// here, and list it in main.cpp.
#include "common.hpp"

namespace curvy::cli {

Command add_slice_command(CLI::App& app);
Command add_place_command(CLI::App& app);
Command add_config_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_preview_command(CLI::App& app);
Command add_orient_command(CLI::App& app);
Command add_saliency_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_inject_command(CLI::App& app);

}  // namespace curvy::cli
