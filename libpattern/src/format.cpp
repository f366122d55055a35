#include "pattern/format.h"

#include <cstdio>

namespace pattern {

std::string format_number(double value) { return format_significant(value, 6); }

std::string format_mm(double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.6g mm", value);
  return buffer;
}

std::string format_point(const Vec3& p) {
  char buffer[112];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g) mm", p.x(), p.y(), p.z());
  return buffer;
}

std::string format_fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string format_significant(double value, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string format_percent(double fraction, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f%%", decimals, 100.0 * fraction);
  return buffer;
}

}  // namespace pattern
