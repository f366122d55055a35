// How numbers with units appear in messages: six significant digits, unit named.
#pragma once

#include <string>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// "12.3457"
std::string format_number(double value);
// "12.3457 mm"
std::string format_mm(double value);
// "(1.5, 0, -2.25) mm"
std::string format_point(const Vec3& p);

}  // namespace pattern
