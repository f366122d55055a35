// The indexed triangle mesh every algorithm works on, and its derived connectivity.
//
// CGAL's Surface_mesh is used where CGAL algorithms run (validation, remeshing, LSCM, ARAP),
// converted in and out inside their own translation units. Everything else sees these flat,
// CGAL-free arrays: they compile fast, they are cache friendly, and their order is fixed, which
// keeps every output bit-identical from run to run.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pattern {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

struct TriangleMesh {
  std::vector<Vec3> positions;              // #V, in mm once imported
  std::vector<std::array<int, 3>> triangles;  // #F, counter-clockwise seen from outside

  int vertex_count() const { return static_cast<int>(positions.size()); }
  int face_count() const { return static_cast<int>(triangles.size()); }
};

// Compressed rows: the items of row i are items[offsets[i] .. offsets[i+1]).
struct Adjacency {
  std::vector<int> offsets;
  std::vector<int> items;

  int size(int row) const { return offsets[row + 1] - offsets[row]; }
  const int* begin(int row) const { return items.data() + offsets[row]; }
  const int* end(int row) const { return items.data() + offsets[row + 1]; }
};

// Connectivity of an edge-manifold, consistently oriented triangle mesh.
//
// Edges are numbered in ascending (min vertex, max vertex) order, so that the numbering depends
// only on the mesh and never on hashing.
struct Topology {
  std::vector<std::array<int, 2>> edges;       // #E, edges[e] = {a, b} with a < b
  std::vector<std::array<int, 3>> face_edges;  // #F, face_edges[f][k] = edge opposite corner k
  std::vector<std::array<int, 2>> edge_faces;  // #E, {f0, f1}; f1 = -1 on the boundary
  // For edge e and its face edge_faces[e][s], the corner (0..2) of that face opposite e.
  std::vector<std::array<int, 2>> edge_opposite_corner;
  Adjacency vertex_edges;  // edges incident to each vertex, ascending edge id
  Adjacency vertex_faces;  // faces incident to each vertex, ascending face id
  std::vector<std::uint8_t> is_boundary_vertex;  // #V
  // Boundary loops as ordered vertex cycles, each following the boundary halfedges' direction.
  // Loops are sorted by their smallest vertex id; each starts at its smallest vertex.
  std::vector<std::vector<int>> boundary_loops;
  int component_count = 0;
  std::vector<int> face_component;  // #F, components numbered by smallest face id

  int edge_count() const { return static_cast<int>(edges.size()); }
  bool is_boundary_edge(int e) const { return edge_faces[e][1] < 0; }
  int other_vertex(int e, int v) const { return edges[e][0] == v ? edges[e][1] : edges[e][0]; }
  // The edge joining vertices a and b, or -1.
  int edge_between(int a, int b) const {
    for (const int* e = vertex_edges.begin(a); e != vertex_edges.end(a); ++e)
      if (other_vertex(*e, a) == b) return *e;
    return -1;
  }
  // Euler characteristic V - E + F of the whole mesh (isolated vertices not counted).
  int euler_characteristic(int referenced_vertex_count) const {
    return referenced_vertex_count - edge_count() + static_cast<int>(face_edges.size());
  }
  // Handles over all components, (2 C - chi - loops) / 2, isolated vertices not counted.
  int genus() const {
    int referenced = 0;
    for (int v = 0; v + 1 < static_cast<int>(vertex_faces.offsets.size()); ++v) referenced += vertex_faces.size(v) > 0;
    return (2 * component_count - euler_characteristic(referenced) - static_cast<int>(boundary_loops.size())) / 2;
  }
  // The boundary loops of each component (indices into boundary_loops), #components rows.
  std::vector<std::vector<int>> component_loops() const {
    std::vector<std::vector<int>> loops(component_count);
    for (size_t l = 0; l < boundary_loops.size(); ++l)
      loops[face_component[*vertex_faces.begin(boundary_loops[l][0])]].push_back(static_cast<int>(l));
    return loops;
  }
  // One component with one boundary loop and no handle: what can be laid flat as one pattern.
  bool is_disk() const { return component_count == 1 && boundary_loops.size() == 1 && genus() == 0; }
};

// Builds the connectivity. Throws Error(bad_mesh) naming the element when the mesh has an
// out-of-range or repeated index in a face, an edge with more than two faces, two faces that
// traverse an edge in the same direction (inconsistent orientation), or a non-manifold vertex
// (a vertex whose faces form more than one fan). `what` names the mesh in messages.
Topology build_topology(const TriangleMesh& mesh, const std::string& what = "mesh");

}  // namespace pattern
