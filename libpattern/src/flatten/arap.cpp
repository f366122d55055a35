// CGAL's ARAP parameteriser: the only CGAL algorithm in this translation unit.
#include "pattern/flatten/arap.h"

#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <chrono>

#include "flatten/cgal_surface_mesh.h"

namespace pattern {

BaselineResult arap_layout(const TriangleMesh& mesh, const Topology& topo, const ArapOptions& options,
                           const std::string& what) {
  namespace SMP = CGAL::Surface_mesh_parameterization;
  using flatten_detail::Kernel;
  using flatten_detail::SurfaceMesh;
  require_disk(mesh, topo, what, "ARAP");
  const auto start = std::chrono::steady_clock::now();

  SurfaceMesh sm = flatten_detail::to_surface_mesh(mesh, what);
  const auto border = flatten_detail::first_border_halfedge(sm);
  auto uv = sm.add_property_map<SurfaceMesh::Vertex_index, Kernel::Point_2>("v:uv").first;

  using Parameterizer = SMP::ARAP_parameterizer_3<SurfaceMesh>;
  Parameterizer parameterizer(Parameterizer::Border_parameterizer(), Parameterizer::Solver_traits(), options.lambda,
                              static_cast<unsigned int>(options.max_iterations), options.tolerance);
  const SMP::Error_code status = SMP::parameterize(sm, parameterizer, border, uv);
  // ARAP keeps the mesh's scale, except where CGAL's post-processing re-embeds a folded result
  // with a fixed convex border of arbitrary size; matching the area is then needed, and is a
  // no-op (scale 1) otherwise.
  return flatten_detail::finish_cgal_layout(mesh, sm, uv, status, what, "arap", "ARAP", options.match_area, start);
}

}  // namespace pattern
