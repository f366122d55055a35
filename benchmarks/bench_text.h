// Small helpers the benchmark programs share: comma-separated flag values, table cells, and
// remeshing a mesh to a face count.
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pattern/mesh/remesh.h"

namespace pattern::bench {

// "1000,10000" -> {"1000", "10000"}; empty items are dropped.
inline std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// A number as a table cell ("-" for anything else, e.g. a run that was stopped).
inline std::string fmt(const nlohmann::json& v, const char* spec = "%.3g") {
  if (!v.is_number()) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, v.get<double>());
  return buffer;
}

// `mesh` remeshed to about `faces` faces, always (not skipped when already good).
inline pattern::TriangleMesh remesh_to(const pattern::TriangleMesh& mesh, int faces, const std::string& name) {
  pattern::RemeshOptions options;
  options.target_faces = faces;
  options.skip_if_good = false;
  options.iterations = 3;
  return pattern::remesh_assembly({mesh}, options, {name}).meshes.at(0);
}

}  // namespace pattern::bench
