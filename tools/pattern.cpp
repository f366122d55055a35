// `pattern`: the command-line tool. The only place that prints or exits: library errors
// arrive as pattern::Error and become a message with a hint and an exit status
// (0 ok, 1 the run failed, 2 bad usage or bad scene).
#include <iostream>

#include "commands.h"
#include "pattern/error.h"
#include "print_error.h"

int main(int argc, char** argv) {
  CLI::App app{"pattern: sewing patterns for compression garments, from 3D body meshes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pattern ") + PATTERN_TOOL_VERSION);
  pattern::tool::add_run_command(app);
  pattern::tool::add_validate_command(app);
  pattern::tool::add_stages_command(app);
  pattern::tool::add_info_command(app);
  pattern::tool::add_generate_command(app);
  pattern::tool::add_calibrate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const pattern::Error& e) {
    pattern::tool::print_error(e);
    return pattern::exit_status(e.code());
  } catch (const std::exception& e) {
    std::cerr << "pattern: internal error: " << e.what() << "\n";
    return 1;
  }
  return pattern::tool::exit_status;
}
