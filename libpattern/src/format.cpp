#include "pattern/format.h"

#include <cstdio>

namespace pattern {

std::string format_number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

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

}  // namespace pattern
