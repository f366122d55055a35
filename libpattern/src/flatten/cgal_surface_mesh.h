// Private to src/flatten: a TriangleMesh as a CGAL Surface_mesh with the same vertex and face
// order, for the CGAL parameterisers (each in its own translation unit).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <string>

#include "pattern/error.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern::flatten_detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

inline SurfaceMesh to_surface_mesh(const TriangleMesh& mesh, const std::string& what) {
  SurfaceMesh sm;
  sm.reserve(mesh.positions.size(), 3 * mesh.triangles.size() / 2 + 3, mesh.triangles.size());
  for (const auto& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const auto face = sm.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                                  SurfaceMesh::Vertex_index(t[2]));
    if (face == SurfaceMesh::null_face())
      throw Error(ErrorCode::bad_mesh, what + ": face " + std::to_string(f) + " is non-manifold",
                  "validate the mesh first (mesh.validate)");
  }
  return sm;
}

// The first border halfedge in index order (deterministic), or a null halfedge.
inline SurfaceMesh::Halfedge_index first_border_halfedge(const SurfaceMesh& sm) {
  for (auto h : sm.halfedges())
    if (sm.is_border(h)) return h;
  return SurfaceMesh::null_halfedge();
}

}  // namespace pattern::flatten_detail
