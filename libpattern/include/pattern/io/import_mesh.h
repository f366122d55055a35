// Reading body and garment meshes from files (or bytes) into a TriangleMesh in mm.
//
// OBJ, OFF and PLY are read by our own parsers in double precision (assimp stores float32);
// STL, glTF/GLB, FBX, DAE and 3DS go through assimp. Polygons are fan-triangulated, points and
// lines are dropped (and counted). Welding policy (docs/import.md):
//  - indexed formats (OBJ, OFF, PLY) keep the file's vertex sharing: two vertices at the same
//    position stay two vertices, because files use that on purpose (a seam between two patches,
//    holes that touch);
//  - formats that store one vertex per corner or split vertices at UV/normal seams (STL, glTF,
//    FBX, DAE, 3DS, and OBJ read through assimp) are welded by exact position, over all the
//    meshes that make up the selected piece. Pieces are imported one at a time: two pieces never
//    merge.
// The importer does not validate beyond what it needs to build a mesh (indices in range, finite
// coordinates); mesh/validate.h checks the rest.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

enum class MeshFormat { obj, off, ply, stl, gltf, glb, fbx, dae, three_ds };
std::string_view to_string(MeshFormat format);  // "obj", ..., "3ds"
// From an extension with or without the dot, case-insensitive ("STL", ".fbx"); nullopt if unknown.
std::optional<MeshFormat> format_from_extension(std::string_view extension);
// The accepted extensions, for messages: "obj, off, ply, stl, gltf, glb, fbx, dae, 3ds".
std::string supported_mesh_extensions();

enum class ImportReader {
  automatic,  // double-precision parsers for OBJ/OFF/PLY, assimp for the rest
  assimp,     // assimp for every format (float32 positions; for comparison and fallback)
};

enum class WeldPolicy {
  automatic,    // as_indexed for OBJ/OFF/PLY read by our parsers, by_position otherwise
  by_position,  // merge vertices with bit-identical positions (after the node transforms)
  as_indexed,   // keep the file's (or assimp's) vertex indexing
};

struct ImportOptions {
  double scale = 1.0;  // mm per file unit, e.g. millimetres_per(LengthUnit::dm) = 100
  // Keep only the faces of this OBJ group (`g`), OBJ object (`o`) or assimp mesh/node name.
  // Unknown names are an error that lists the names the file has.
  std::optional<std::string> group;
  ImportReader reader = ImportReader::automatic;
  WeldPolicy weld = WeldPolicy::automatic;
};

struct ImportResult {
  TriangleMesh mesh;  // mm; vertices in order of first appearance in the file
  MeshFormat format = MeshFormat::obj;
  std::string reader;  // "obj (double)", "assimp 5.2.4"
  std::string source;  // the file, with "#group" appended when a group was selected
  bool welded_by_position = false;
  int file_vertices = 0;      // vertices as the reader delivered them (STL: one per corner)
  int welded_vertices = 0;    // vertices removed by the position weld
  int file_polygons = 0;      // faces in the file (all of them, before group selection)
  int triangulated_polygons = 0;  // polygons with more than three corners, fan-triangulated
  int dropped_primitives = 0;     // points and lines skipped
  int unselected_vertices = 0;    // vertices dropped because only other groups used them
  std::vector<std::string> groups;  // group / mesh / node names in the file, first-seen order
};

// Reads `file`; the format comes from its extension. Throws Error(bad_mesh) naming the file
// (and line or element) when the file is empty, malformed, truncated, has no triangles, or holds
// NaN/infinite coordinates; Error(io_failed) when it cannot be opened.
ImportResult import_mesh(const std::filesystem::path& file, const ImportOptions& options = {});

// The same from bytes in memory (for fuzzing and tests). `name` stands for the file in messages.
// glTF with external buffers cannot be read this way.
ImportResult import_mesh_from_memory(std::string_view bytes, MeshFormat format, const ImportOptions& options = {},
                                     std::string_view name = "<memory>");

}  // namespace pattern
