// `pattern stages [NAME]`: every stage with its options, like `pdal --options`.
#include <iostream>
#include <memory>

#include "commands.h"
#include "pattern/error.h"
#include "pattern/pipeline/registry.h"

namespace pattern::tool {
namespace {

nlohmann::json stage_json(const StageInfo& info) {
  nlohmann::json j{{"name", info.name}, {"summary", info.summary}, {"section", info.section},
                   {"needs", info.needs}, {"provides", info.provides}, {"costly", info.costly},
                   {"options", nlohmann::json::array()}};
  for (const auto& o : info.options) {
    nlohmann::json opt{{"name", o.name}, {"type", to_string(o.type)}, {"default", o.default_value}, {"unit", o.unit}, {"help", o.help}};
    if (o.min) opt["min"] = *o.min;
    if (o.max) opt["max"] = *o.max;
    if (!o.choices.empty()) opt["choices"] = o.choices;
    j["options"].push_back(opt);
  }
  return j;
}

void print_stage(const StageInfo& info) {
  std::cout << info.name << ": " << info.summary << "\n";
  if (!info.needs.empty()) {
    std::cout << "  needs:";
    for (const auto& n : info.needs) std::cout << " " << n;
    std::cout << "\n";
  }
  if (!info.provides.empty()) {
    std::cout << "  provides:";
    for (const auto& n : info.provides) std::cout << " " << n;
    std::cout << "\n";
  }
  if (!info.options.empty()) std::cout << "  options (scene section \"" << info.section << "\"):\n";
  for (const auto& o : info.options) {
    std::cout << "    " << o.name << " (" << to_string(o.type);
    if (!o.unit.empty()) std::cout << ", " << o.unit;
    if (!o.default_value.is_null()) std::cout << ", default " << o.default_value.dump();
    if (o.min || o.max)
      std::cout << ", range [" << (o.min ? nlohmann::json(*o.min).dump() : "-inf") << ", " << (o.max ? nlohmann::json(*o.max).dump() : "inf") << "]";
    if (!o.choices.empty()) {
      std::cout << ", one of";
      for (const auto& c : o.choices) std::cout << " " << c;
    }
    std::cout << "): " << o.help << "\n";
  }
}

}  // namespace

void add_stages_command(CLI::App& app) {
  struct Args {
    std::string name;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("stages", "list the stages, what they need and provide, and their options");
  cmd->add_option("name", args->name, "show only this stage");
  cmd->add_flag("--json", args->json, "print as JSON");
  cmd->callback([args] {
    const Registry& registry = builtin_registry();
    nlohmann::json all = nlohmann::json::array();
    bool found = args->name.empty();
    for (const auto& stage : registry.stages()) {
      if (!args->name.empty() && stage->info().name != args->name) continue;
      found = true;
      if (args->json)
        all.push_back(stage_json(stage->info()));
      else
        print_stage(stage->info());
    }
    if (!found) throw Error(ErrorCode::bad_usage, "no stage named " + args->name, "pattern stages lists them all");
    if (args->json) std::cout << all.dump(2) << "\n";
    exit_status = 0;
  });
}

}  // namespace pattern::tool
