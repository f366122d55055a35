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

// A PLY header cut into lines. The header ends at the first line that is exactly `end_header`
// (trailing spaces, tabs and \r allowed), so neither a comment that mentions the word nor the
// same bytes inside the binary payload can end it early. read_ply and the check made before
// assimp reads a PLY both cut the header here, so the two never disagree on where it ends.
struct PlyHeader {
  std::vector<std::string_view> lines;  // from "ply" up to, not including, `end_header`; no line ends
  size_t end_header_at = 0;             // the byte where the `end_header` line starts
  size_t data_start = 0;                // the first byte after that line
};
// A header longer than this is refused: real ones are a few hundred bytes, and without a bound
// a file whose `end_header` line is lost would be scanned to its end for one.
inline constexpr size_t ply_header_limit = 64 * 1024;
// Throws Error(bad_mesh) naming `what` when no `end_header` line starts in the first
// ply_header_limit bytes, or when that line is indented or followed by other words.
PlyHeader split_ply_header(std::string_view bytes, const std::string& what);

// Through assimp, from a file (so glTF can find its buffers) or from memory. The caller has made
// the checks that must come before assimp trusts the bytes (import_mesh.cpp).
RawMesh read_with_assimp_file(const std::string& path, MeshFormat format, const std::string& what);
RawMesh read_with_assimp_memory(std::string_view bytes, MeshFormat format, const std::string& what);

// Adds the polygon `corners` (file indices already resolved to 0-based) fan-triangulated.
void add_polygon(RawMesh& raw, const std::vector<int>& corners, int label);

}  // namespace pattern::detail
