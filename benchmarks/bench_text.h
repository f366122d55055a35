// Small helpers the benchmark programs share: comma-separated flag values and the numbers in
// them, table cells, and remeshing a mesh to a face count.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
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

// `text`, whole, as a finite number above zero (or zero too, with `allow_zero`); none where it
// is anything else.
inline std::optional<double> positive_number(const std::string& text, bool allow_zero = false) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v) && (v > 0 || (allow_zero && v == 0))) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// `text`, whole, as an integer of at least `least`; none where it is anything else.
inline std::optional<int> whole_number(const std::string& text, int least) {
  try {
    size_t used = 0;
    const int v = std::stoi(text, &used);
    if (used == text.size() && v >= least) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// `value` written to `path` whole or not at all (a file beside it, then renamed), so that a kill
// never leaves half a file; false where it could not be written. An unchecked stream had let
// bench_acceptance end as if it had written its results over a file it could not open.
inline bool write_json(const std::string& path, const nlohmann::json& value) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << value.dump(1) << "\n";
    out.close();
    if (!out) {
      std::remove(partial.c_str());
      return false;
    }
  }
  if (std::rename(partial.c_str(), path.c_str()) == 0) return true;
  std::remove(partial.c_str());
  return false;
}

// write_json, or the program `program` ends with a message and exit code 1.
inline void write_json_or_exit(const char* program, const std::string& path, const nlohmann::json& value) {
  if (write_json(path, value)) return;
  std::cerr << program << ": could not write " << path << "\n  check that its folder exists and is writable\n";
  std::exit(1);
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
