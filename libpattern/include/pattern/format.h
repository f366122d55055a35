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

// Figures in the files written for people (maps, compare.md, the SVG's labels), each at the
// precision its file needs: "12.346" for (12.3456, 3); "12.35" for (12.3456, 4); "12.35%" for
// (0.12346, 2).
std::string format_fixed(double value, int decimals);
std::string format_significant(double value, int digits);
std::string format_percent(double fraction, int decimals);

}  // namespace pattern
