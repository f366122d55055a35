#include "pattern/options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pattern/error.h"

namespace pattern {

std::string_view to_string(OptionType type) {
  switch (type) {
    case OptionType::number: return "number";
    case OptionType::integer: return "integer";
    case OptionType::boolean: return "boolean";
    case OptionType::string: return "string";
    case OptionType::choice: return "choice";
    case OptionType::string_list: return "list of strings";
    case OptionType::json: return "JSON value";
  }
  return "?";
}

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string describe(const OptionSpec& spec) {
  std::ostringstream out;
  out << to_string(spec.type);
  if (spec.min && spec.max) out << " in [" << *spec.min << ", " << *spec.max << "]";
  else if (spec.min) out << " >= " << *spec.min;
  else if (spec.max) out << " <= " << *spec.max;
  if (!spec.choices.empty()) out << " (one of " << join(spec.choices) << ")";
  if (!spec.unit.empty()) out << ", in " << spec.unit;
  return out.str();
}

void check_value(const OptionSpec& spec, const nlohmann::json& value, const std::string& key) {
  auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::bad_scene, key + ": " + what, "expected " + describe(spec) + ": " + spec.help);
  };
  switch (spec.type) {
    case OptionType::number:
    case OptionType::integer: {
      if (!value.is_number()) fail("is " + std::string(value.type_name()) + ", not a number");
      const double x = value.get<double>();
      if (!std::isfinite(x)) fail("is not finite");
      if (spec.type == OptionType::integer && !value.is_number_integer()) fail("must be a whole number");
      if (spec.min && x < *spec.min) fail("is " + value.dump() + ", below the minimum");
      if (spec.max && x > *spec.max) fail("is " + value.dump() + ", above the maximum");
      break;
    }
    case OptionType::boolean:
      if (!value.is_boolean()) fail("is " + std::string(value.type_name()) + ", not true or false");
      break;
    case OptionType::string:
      if (!value.is_string()) fail("is " + std::string(value.type_name()) + ", not a string");
      break;
    case OptionType::choice: {
      if (!value.is_string()) fail("is " + std::string(value.type_name()) + ", not a string");
      const auto s = value.get<std::string>();
      if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end())
        fail("is \"" + s + "\", not one of " + join(spec.choices));
      break;
    }
    case OptionType::string_list: {
      if (!value.is_array()) fail("is " + std::string(value.type_name()) + ", not a list");
      for (const auto& item : value) {
        if (!item.is_string()) fail("holds " + item.dump() + ", not a string");
        if (!spec.choices.empty() &&
            std::find(spec.choices.begin(), spec.choices.end(), item.get<std::string>()) == spec.choices.end())
          fail("holds \"" + item.get<std::string>() + "\", not one of " + join(spec.choices));
      }
      break;
    }
    case OptionType::json:
      break;
  }
}

}  // namespace

Options Options::parse(const std::vector<OptionSpec>& specs, const nlohmann::json& section, std::string_view where) {
  Options options;
  const std::string prefix(where);
  if (!section.is_null() && !section.is_object())
    throw Error(ErrorCode::bad_scene, prefix + ": is " + std::string(section.type_name()) + ", not an object",
                "give the options as an object, e.g. { \"" + (specs.empty() ? std::string("option") : specs[0].name) + "\": ... }");
  if (section.is_object())
    for (const auto& [key, value] : section.items()) {
      const auto it = std::find_if(specs.begin(), specs.end(), [&](const OptionSpec& s) { return s.name == key; });
      if (it == specs.end()) {
        std::vector<std::string> names;
        for (const auto& s : specs) names.push_back(s.name);
        throw Error(ErrorCode::bad_scene, prefix + ": unknown key \"" + key + "\"",
                    names.empty() ? "this section takes no options" : "allowed keys: " + join(names));
      }
      check_value(*it, value, prefix + "." + key);
      options.values_[key] = value;
    }
  for (const auto& spec : specs)
    if (!options.values_.contains(spec.name) && !spec.default_value.is_null()) options.values_[spec.name] = spec.default_value;
  return options;
}

bool Options::has(std::string_view name) const { return values_.contains(std::string(name)); }

const nlohmann::json& Options::get(std::string_view name) const {
  const auto it = values_.find(std::string(name));
  if (it == values_.end())
    throw Error(ErrorCode::internal, "option \"" + std::string(name) + "\" was read but has no value and no default",
                "declare a default for it in the stage's OptionSpec");
  return *it;
}

double Options::number(std::string_view name) const { return get(name).get<double>(); }
int Options::integer(std::string_view name) const { return get(name).get<int>(); }
bool Options::boolean(std::string_view name) const { return get(name).get<bool>(); }
const std::string& Options::string(std::string_view name) const { return get(name).get_ref<const std::string&>(); }
std::vector<std::string> Options::string_list(std::string_view name) const { return get(name).get<std::vector<std::string>>(); }

}  // namespace pattern
