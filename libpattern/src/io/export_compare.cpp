#include "pattern/io/export_compare.h"

#include "pattern/format.h"

namespace pattern {
namespace {

std::string g4(double v) { return format_significant(v, 4); }

std::string pct(double v) { return format_percent(v, 2); }

}  // namespace

std::string compare_markdown(const std::vector<ComparePiece>& pieces, const Material& material,
                             const std::vector<CompareRegion>& regions) {
  std::string out = "# Patterns compared\n\n";
  out += "What each flat pattern gives when worn on the 3D mesh: strain per bar = 3D length / flat length - 1; ";
  out += "E_P = mean |p - p0| over the pressure anchors (paper eq. 21) under the ";
  switch (material.pressure_model) {
    case PressureModel::membrane: out += "membrane model (stiffness " + g4(material.stiffness) + " N/m)"; break;
    case PressureModel::paper: out += "paper's eq. 5 (s = " + g4(material.s) + ")"; break;
  }
  out += "; E_L = mean |l0 - l*| / l0 (paper eq. 25) against the relaxed lengths (against the 3D lengths when the ";
  out += "piece has none). The pressure map is that model at every vertex off the openings: its area-weighted ";
  out += "median, and in brackets the 5 % and 95 % quantiles. The friction needed is the tangential traction over the "
         "pressure there (membrane model), the skin's share of holding the patterns in place: its median, and in brackets "
         "its 95 % quantile. \"ours\" is flatten.lengths; its seconds are the ";
  out += "flattening's only.\n";
  if (!regions.empty()) {
    out += "\n## Pressure regions\n\n";
    out += "The mean pressure each region asks, and what each method's patterns give over it (area-weighted, off the ";
    out += "openings, every piece it spans at once).\n\n";
    out += "| region | asked (Pa) | method | mean (Pa) | median (5 % to 95 %), Pa | area pulling away |\n";
    out += "|---|---|---|---|---|---|\n";
    for (const auto& region : regions)
      for (const auto& [method, map] : region.methods)
        out += "| " + region.name + " | " + g4(region.asked) + " | " + method + " | " +
               (map.vertices > 0 ? g4(map.mean) + " | " + g4(map.median) + " (" + g4(map.p05) + " to " + g4(map.p95) +
                                       ") | " + pct(map.negative_area_fraction)
                                 : std::string("- | - | -")) +
               " |\n";
  }
  for (const auto& piece : pieces) {
    out += "\n## " + piece.piece + "\n\n";
    out += "| method | E_P (Pa) | pressure median (5 % to 95 %), Pa | friction needed median (95 %) | strain min | strain mean | strain max | bars in compression | E_L | flipped | boundary crossings | seconds |\n";
    out += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& row : piece.rows) {
      if (row.missing) {
        out += "| " + row.method + " | " + row.note + " | | | | | | | | | | |\n";
        continue;
      }
      const auto& w = row.wear;
      const PressureMapSummary& map = w.pressure_map;
      out += "| " + row.method + " | " + (w.pressure_error ? g4(*w.pressure_error) : std::string("-")) + " | " +
             (map.vertices > 0 ? g4(map.median) + " (" + g4(map.p05) + " to " + g4(map.p95) + ")" : std::string("-")) +
             " | " +
             // Tangential traction over pressure (wear.h): what the skin must hold for the patterns to stay put.
             (w.friction.vertices > 0 ? g4(w.friction.median) + " (" + g4(w.friction.p95) + ")" : std::string("-")) +
             " | " + pct(w.strain.min) + " | " + pct(w.strain.mean) + " | " + pct(w.strain.max) + " | " +
             pct(w.strain.compressed_fraction) + " | " + g4(w.length_error) + " | " +
             std::to_string(w.validity.flipped_triangles) + " | " + std::to_string(w.validity.boundary_crossings) + " | " +
             (row.seconds ? g4(*row.seconds) : std::string("-")) + " |\n";
    }
  }
  return out;
}

}  // namespace pattern
