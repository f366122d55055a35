// Checking a piece's mesh before anything runs on it, and the repairs a scene may allow.
//
// Problems are found all at once (inspect_mesh) so that `pattern info` can count them; the
// pipeline calls validate_mesh, which applies the allowed repairs in a fixed order and throws
// Error(bad_mesh) for the first problem that remains, naming the element (face or vertex index
// and its position in mm) and the repair that would fix it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

enum class MeshProblem {
  empty,                     // no vertices or no faces
  non_finite,                // a NaN or infinite coordinate
  bad_index,                 // a face refers to a vertex that does not exist
  degenerate_face,           // a face repeats a vertex
  zero_area_face,            // three distinct vertices on a line (or coincident)
  unreferenced_vertex,       // a vertex no face uses
  non_manifold_edge,         // an edge shared by more than two faces
  inconsistent_orientation,  // two faces traverse a shared edge in the same direction
  non_manifold_vertex,       // a vertex whose faces form several fans (pinched)
  several_components,        // more than one connected component where one is expected
};
std::string_view to_string(MeshProblem problem);

enum class MeshRepair {
  drop_degenerate,    // remove degenerate and zero-area faces
  drop_unreferenced,  // remove vertices no face uses
  split_nonmanifold,  // duplicate vertices so that every edge and vertex is manifold (CGAL)
  orient,             // flip faces so that each component is consistently oriented (CGAL)
  largest_component,  // keep the component with the most faces
};
std::string_view to_string(MeshRepair repair);
std::optional<MeshRepair> parse_mesh_repair(std::string_view name);
std::string mesh_repair_names();  // "drop_degenerate, drop_unreferenced, ..." for messages

// One kind of problem: how many elements have it and the first of them.
struct MeshFinding {
  MeshProblem problem = MeshProblem::empty;
  int count = 0;     // elements affected (faces, vertices, edges, or components)
  int element = -1;  // the first face / vertex / edge-face index, -1 if none applies
  Vec3 position = Vec3::Zero();  // where it is (a vertex, a face centroid), mm
  std::string message;           // names the element, without the mesh's name
};

struct MeshInspection {
  std::vector<MeshFinding> findings;  // at most one per problem kind, in MeshProblem order
  int component_count = 0;            // faces joined through shared edges
  int coincident_vertices = 0;  // referenced vertices at exactly the position of another one
  bool has(MeshProblem problem) const;
  const MeshFinding* find(MeshProblem problem) const;
};

// Finds every problem; never throws. `expect_single_component` adds several_components;
// `zero_area_ratio` as in ValidateOptions.
MeshInspection inspect_mesh(const TriangleMesh& mesh, bool expect_single_component = false,
                            double zero_area_ratio = 1e-12);

struct ValidateOptions {
  std::vector<MeshRepair> repairs;      // allowed; applied in MeshRepair order when needed
  bool expect_single_component = true;  // a piece of fabric is one connected piece
  // A face counts as zero-area when twice its area is at most this times its longest edge
  // squared (scale-free: 1e-12 is far below any real sliver).
  double zero_area_ratio = 1e-12;
};

struct RepairRecord {
  MeshRepair repair = MeshRepair::drop_degenerate;
  int count = 0;        // faces dropped, vertices split or dropped, faces flipped, components dropped
  std::string summary;  // "dropped 56 degenerate faces"
};

struct ValidateResult {
  TriangleMesh mesh;  // repaired (a copy of the input when nothing was repaired)
  Topology topology;  // built from `mesh`
  MeshInspection inspection;  // of the input, before repairs
  std::vector<RepairRecord> repairs;  // what was done, in order
  std::vector<std::string> warnings;  // notable but harmless, e.g. coincident boundary vertices
};

// Throws Error(bad_mesh) "`what`: <problem at element>" with a hint naming the repair.
ValidateResult validate_mesh(const TriangleMesh& mesh, const ValidateOptions& options, const std::string& what);

// Zero-area test used by inspect_mesh and the drop_degenerate repair.
bool is_zero_area(const TriangleMesh& mesh, int face, double ratio = 1e-12);

// The CGAL part (its own translation unit): orient_polygon_soup on the mesh's triangles.
// Flips faces and appends duplicated vertices as needed; returns the number of vertices added.
// `reversed[f]` says whether face f was flipped; `origin[v]` is the input vertex a (possibly
// duplicated) vertex v copies. The duplicates' positions equal their origin's.
int orient_and_split_with_cgal(TriangleMesh& mesh, std::vector<std::uint8_t>& reversed, std::vector<int>& origin);

}  // namespace pattern
