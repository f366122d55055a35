// Units at the library's interface. Inside the library everything is mm, Pa and N/m.
#pragma once

#include <optional>
#include <string_view>

namespace pattern {

inline constexpr double pascal_per_mmhg = 133.322;

enum class LengthUnit { mm, cm, dm, m };
enum class PressureUnit { pa, mmhg };

std::optional<LengthUnit> parse_length_unit(std::string_view name);
std::optional<PressureUnit> parse_pressure_unit(std::string_view name);
std::string_view to_string(LengthUnit unit);
std::string_view to_string(PressureUnit unit);

// Millimetres in one `unit`.
double millimetres_per(LengthUnit unit);
// Pascals in one `unit`.
double pascals_per(PressureUnit unit);

}  // namespace pattern
