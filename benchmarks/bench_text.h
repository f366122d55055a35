// Small helpers the benchmark programs share: writing their JSON whole, table cells, and
// remeshing a mesh to a face count (their command lines: bench_args.h).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "pattern/mesh/remesh.h"

namespace pattern::bench {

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
