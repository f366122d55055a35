// CGAL's LSCM with CHOLMOD: the only CGAL algorithm in this translation unit.
#include "pattern/flatten/lscm.h"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <Eigen/CholmodSupport>
#include <chrono>

#include "flatten/cgal_surface_mesh.h"

namespace pattern {

BaselineResult lscm_layout(const TriangleMesh& mesh, const Topology& topo, const LscmOptions& options,
                           const std::string& what) {
  namespace SMP = CGAL::Surface_mesh_parameterization;
  using flatten_detail::Kernel;
  using flatten_detail::SurfaceMesh;
  require_disk(mesh, topo, what, "LSCM");
  const auto start = std::chrono::steady_clock::now();

  SurfaceMesh sm = flatten_detail::to_surface_mesh(mesh, what);
  const auto border = flatten_detail::first_border_halfedge(sm);
  using UvMap = SurfaceMesh::Property_map<SurfaceMesh::Vertex_index, Kernel::Point_2>;
  UvMap uv = sm.add_property_map<SurfaceMesh::Vertex_index, Kernel::Point_2>("v:uv").first;

  using Matrix = CGAL::Eigen_sparse_symmetric_matrix<double>::EigenType;
  using Solver = CGAL::Eigen_solver_traits<Eigen::CholmodSupernodalLLT<Matrix>>;
  using Parameterizer = SMP::LSCM_parameterizer_3<SurfaceMesh, SMP::Two_vertices_parameterizer_3<SurfaceMesh>, Solver>;
  const SMP::Error_code status = SMP::parameterize(sm, Parameterizer(), border, uv);
  if (status != SMP::OK)
    throw Error(ErrorCode::solver_failed,
                what + ": CGAL's LSCM failed: " + std::string(SMP::get_error_message(status)),
                "check the mesh for degenerate triangles (mesh.validate), or remesh it");

  BaselineResult result;
  result.method = "lscm";
  result.positions.assign(mesh.positions.size(), Vec2::Zero());
  for (auto v : sm.vertices()) {
    const auto& q = uv[v];
    result.positions[v.idx()] = Vec2(q.x(), q.y());
  }
  if (options.match_area) result.scale = match_area(mesh, result.positions);
  move_to_origin(mesh, result.positions);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pattern
