// Figures describing a mesh, for `pattern info` and the import report: counts, topology (when
// the mesh is manifold), bounding box and edge-length statistics. Works on broken meshes too:
// what cannot be computed is absent, and the problems found are listed.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pattern/mesh/geometry.h"
#include "pattern/mesh/triangle_mesh.h"
#include "pattern/mesh/validate.h"

namespace pattern {

struct LengthStats {
  int count = 0;
  double min = 0.0, mean = 0.0, max = 0.0, stddev = 0.0;  // population standard deviation, mm
};

struct ComponentInfo {
  int vertices = 0, faces = 0, edges = 0, boundary_loops = 0;
  int euler_characteristic = 0;  // V - E + F
  int genus = 0;                 // (2 - chi - loops) / 2, for an orientable manifold component
};

struct MeshInfo {
  int vertices = 0;             // as stored, including unreferenced ones
  int referenced_vertices = 0;  // used by some face
  int faces = 0;
  int edges = 0;            // distinct undirected edges of non-degenerate faces
  int boundary_edges = 0;   // edges with exactly one face
  int components = 0;       // faces joined through shared edges
  int coincident_vertices = 0;
  bool manifold = false;    // build_topology succeeded: edge- and vertex-manifold and oriented
  std::string not_manifold_because;  // build_topology's message when it failed
  // Only when manifold:
  std::optional<int> boundary_loops;
  std::vector<ComponentInfo> component_info;  // by component id (smallest face first)
  std::optional<int> genus;  // of the whole mesh, when it has one component
  double area = 0.0;         // mm^2, sum over non-degenerate faces
  std::optional<Box3> box;   // absent when a coordinate is not finite
  LengthStats edge_lengths;  // over `edges`
  std::vector<MeshFinding> problems;  // inspect_mesh's findings
};

MeshInfo mesh_info(const TriangleMesh& mesh);

// Numbers as numbers; absent figures are absent keys.
nlohmann::json to_json(const MeshInfo& info);

}  // namespace pattern
