#include "pattern/units.h"

namespace pattern {

std::optional<LengthUnit> parse_length_unit(std::string_view name) {
  if (name == "mm") return LengthUnit::mm;
  if (name == "cm") return LengthUnit::cm;
  if (name == "dm") return LengthUnit::dm;
  if (name == "m") return LengthUnit::m;
  return std::nullopt;
}

std::optional<PressureUnit> parse_pressure_unit(std::string_view name) {
  if (name == "Pa") return PressureUnit::pa;
  if (name == "mmHg") return PressureUnit::mmhg;
  return std::nullopt;
}

std::string_view to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::mm: return "mm";
    case LengthUnit::cm: return "cm";
    case LengthUnit::dm: return "dm";
    case LengthUnit::m: return "m";
  }
  return "?";
}

std::string_view to_string(PressureUnit unit) {
  switch (unit) {
    case PressureUnit::pa: return "Pa";
    case PressureUnit::mmhg: return "mmHg";
  }
  return "?";
}

double millimetres_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::mm: return 1.0;
    case LengthUnit::cm: return 10.0;
    case LengthUnit::dm: return 100.0;
    case LengthUnit::m: return 1000.0;
  }
  return 1.0;
}

double pascals_per(PressureUnit unit) {
  switch (unit) {
    case PressureUnit::pa: return 1.0;
    case PressureUnit::mmhg: return pascal_per_mmhg;
  }
  return 1.0;
}

}  // namespace pattern
