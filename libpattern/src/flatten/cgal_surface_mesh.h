// Private to src/flatten: a TriangleMesh as a CGAL Surface_mesh with the same vertex and face
// order, for the CGAL parameterisers (each in its own translation unit).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>

#include <chrono>
#include <string>

#include "pattern/error.h"
#include "pattern/flatten/baseline.h"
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

using UvMap = SurfaceMesh::Property_map<SurfaceMesh::Vertex_index, Kernel::Point_2>;

// What every CGAL parameteriser's caller does after `parameterize`: turn its status into our
// error, copy the UVs in vertex order, match the 3D area if asked, and move the layout to the
// origin. `method` is "lscm" or "arap"; `label` is CGAL's name for it in messages.
inline BaselineResult finish_cgal_layout(const TriangleMesh& mesh, const SurfaceMesh& sm, const UvMap& uv,
                                         CGAL::Surface_mesh_parameterization::Error_code status, const std::string& what,
                                         const char* method, const char* label, bool area_match,
                                         std::chrono::steady_clock::time_point start) {
  namespace SMP = CGAL::Surface_mesh_parameterization;
  if (status != SMP::OK)
    throw Error(ErrorCode::solver_failed,
                what + ": CGAL's " + label + " failed: " + std::string(SMP::get_error_message(status)),
                "check the mesh for degenerate triangles (mesh.validate), or remesh it");
  BaselineResult result;
  result.method = method;
  result.positions.assign(mesh.positions.size(), Vec2::Zero());
  for (auto v : sm.vertices()) {
    const auto& q = uv[v];
    result.positions[v.idx()] = Vec2(q.x(), q.y());
  }
  if (area_match) result.scale = match_area(mesh, result.positions);
  move_to_origin(mesh, result.positions);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pattern::flatten_detail
