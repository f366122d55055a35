// What each reader (our double-precision parsers, assimp) hands to the common import code in
// import_mesh.cpp: positions and triangles as the file has them, each triangle tagged with the
// set of names (groups) it belongs to.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/io/import_mesh.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern::detail {

struct RawMesh {
  std::vector<Vec3> positions;  // file units, after node transforms
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_label;              // #F, index into labels
  std::vector<std::vector<int>> labels;         // each a sorted set of indices into names
  std::vector<std::string> names;               // group names, first-seen order
  int polygons = 0;
  int triangulated_polygons = 0;
  int dropped_primitives = 0;
  std::string reader;
  bool indexed = true;  // vertex sharing is the file's own (OBJ/OFF/PLY by our parsers)
};

// `what` names the file in messages. Each throws Error(bad_mesh) with a line or byte position.
RawMesh read_obj(std::string_view text, const std::string& what);
RawMesh read_off(std::string_view text, const std::string& what);
RawMesh read_ply(std::string_view bytes, const std::string& what);

// Through assimp, from a file (so glTF can find its buffers) or from memory.
RawMesh read_with_assimp_file(const std::string& path, MeshFormat format, const std::string& what);
RawMesh read_with_assimp_memory(std::string_view bytes, MeshFormat format, const std::string& what);

// Adds the polygon `corners` (file indices already resolved to 0-based) fan-triangulated.
void add_polygon(RawMesh& raw, const std::vector<int>& corners, int label);

}  // namespace pattern::detail
