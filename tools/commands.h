// The subcommands of `pattern`, one file each. Each adds itself to the app and sets a callback
// that returns the exit status through `exit_status`.
#pragma once

#include <CLI/CLI.hpp>

namespace pattern::tool {

// Where a subcommand's callback leaves its exit status (0 ok, 1 run failed, 2 bad usage/scene).
inline int exit_status = 0;

void add_run_command(CLI::App& app);        // run_command.cpp
void add_validate_command(CLI::App& app);   // run_command.cpp
void add_stages_command(CLI::App& app);     // stages_command.cpp
void add_info_command(CLI::App& app);       // info_command.cpp
void add_generate_command(CLI::App& app);   // generate_command.cpp
void add_calibrate_command(CLI::App& app);  // calibrate_command.cpp

}  // namespace pattern::tool
