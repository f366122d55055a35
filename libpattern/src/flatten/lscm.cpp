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
  using flatten_detail::UvMap;
  UvMap uv = sm.add_property_map<SurfaceMesh::Vertex_index, Kernel::Point_2>("v:uv").first;

  using Matrix = CGAL::Eigen_sparse_symmetric_matrix<double>::EigenType;
  using Solver = CGAL::Eigen_solver_traits<Eigen::CholmodSupernodalLLT<Matrix>>;
  using Parameterizer = SMP::LSCM_parameterizer_3<SurfaceMesh, SMP::Two_vertices_parameterizer_3<SurfaceMesh>, Solver>;
  const SMP::Error_code status = SMP::parameterize(sm, Parameterizer(), border, uv);
  return flatten_detail::finish_cgal_layout(mesh, sm, uv, status, what, "lscm", "LSCM", options.match_area, start);
}

}  // namespace pattern
