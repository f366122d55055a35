// The comparison of our pattern with the baselines: DIR/compare.md, a table per piece of what
// each layout gives when worn (E_P at the anchors, strain min/mean/max, fraction of bars in
// compression, E_L, validity, seconds).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pattern/flatten/wear.h"
#include "pattern/garment.h"

namespace pattern {

struct CompareRow {
  std::string method;  // "ours", "lscm", ...
  WearFigures wear;
  std::optional<double> seconds;
  std::string note;  // e.g. why a baseline is missing; the row then has no figures
  bool missing = false;
};

struct ComparePiece {
  std::string piece;
  std::vector<CompareRow> rows;
};

// A pressure region's map as each method's patterns give it (summarize_region_pressure_map).
struct CompareRegion {
  std::string name;
  double asked = 0.0;  // Pa
  std::vector<std::pair<std::string, PressureMapSummary>> methods;  // "ours" first
};

// The Markdown text of compare.md. `material` says which pressure model E_P used. With
// `regions`, a table of them leads: the mean each asks against each method's.
std::string compare_markdown(const std::vector<ComparePiece>& pieces, const Material& material,
                             const std::vector<CompareRegion>& regions = {});

}  // namespace pattern
