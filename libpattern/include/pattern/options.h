// Self-describing options of a stage: each declares name, type, default, range, unit and help,
// and a scene section is checked against them strictly (unknown keys are errors).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pattern {

// `json` takes any JSON value (an object of nested settings, say); the stage checks its
// contents itself and reports errors with the option's name.
enum class OptionType { number, integer, boolean, string, choice, string_list, json };
std::string_view to_string(OptionType type);

struct OptionSpec {
  std::string name;
  OptionType type = OptionType::number;
  nlohmann::json default_value{};  // null: the option has no default and is absent unless given
  std::optional<double> min{};     // inclusive, for number and integer
  std::optional<double> max{};     // inclusive
  std::vector<std::string> choices{};  // for choice and string_list
  std::string unit{};                  // "mm", "Pa", "" for none
  std::string help{};
};

// The values of one stage's options: the scene's section checked against the specs, with
// defaults filled in.
class Options {
 public:
  Options() = default;
  // Throws Error(bad_scene) naming `where` and the key: unknown key (with the allowed names),
  // wrong type, value out of range or not among the choices.
  static Options parse(const std::vector<OptionSpec>& specs, const nlohmann::json& section, std::string_view where);

  bool has(std::string_view name) const;
  double number(std::string_view name) const;
  int integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& string(std::string_view name) const;  // also for choice
  std::vector<std::string> string_list(std::string_view name) const;
  const nlohmann::json& json(std::string_view name) const { return get(name); }
  const nlohmann::json& values() const { return values_; }

 private:
  const nlohmann::json& get(std::string_view name) const;
  nlohmann::json values_ = nlohmann::json::object();
};

}  // namespace pattern
