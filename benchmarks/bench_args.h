// The benchmark programs' command lines, read by CLI11 as the tool's are: lists are
// comma-separated ("--edges 8,4,2"), --help prints every option with its default, and a bad
// flag or value ends the program with CLI11's message and exit code 2. An option given twice
// takes its last value, a list too (benchmarks/run gives its presets, --out and --sizes, before
// the user's own flags).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdlib>

namespace pattern::bench {

inline void parse_or_exit(CLI::App& app, int argc, char** argv) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_items_expected_max() == 1) option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    // A list's every occurrence replaces what the one before it gave (CLI11 would append).
    if (option->get_items_expected_max() > 1) option->trigger_on_parse();
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::exit(app.exit(e) == 0 ? 0 : 2);
  }
}

}  // namespace pattern::bench
