// Pieces of SVG text shared by the pattern drawings (export_svg.cpp) and the garment maps
// (export_map_svg.cpp).
#pragma once

#include <string>

#include "pattern/io/export_mesh.h"

namespace pattern {

// "rgb(r,g,b)".
std::string rgb(const Rgb& c);
// The XML declaration, the <svg> element of `width` by `height` mm (1 user unit = 1 mm), its
// title and a white background.
std::string svg_header(double width, double height, const std::string& title);
// The strain ramp's gradient `id` (blue to red, the colours of strain_colour), the legend's
// group opened (the caller closes it) and the ramp's bar at (x, y), `width` by `height` mm.
std::string ramp_legend_start(double x, double y, double width, double height, const std::string& id);

}  // namespace pattern
