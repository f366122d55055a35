#include <iostream>

#include "commands.h"

namespace pattern::tool {

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "not built yet");
  cmd->callback([] {
    std::cerr << "pattern calibrate: not built yet\n";
    exit_status = 1;
  });
}

}  // namespace pattern::tool
