#include "pattern/flatten/baseline.h"

#include <cmath>
#include <limits>
#include <string>

#include "pattern/error.h"
#include "pattern/flatten/layout_from_lengths.h"
#include "pattern/mesh/geometry.h"

namespace pattern {

void require_disk(const TriangleMesh& mesh, const Topology& topo, std::string_view what, std::string_view method) {
  const std::string head = std::string(what) + ": " + std::string(method) + " needs a topological disk, but the mesh ";
  if (mesh.triangles.empty()) throw Error(ErrorCode::bad_mesh, head + "has no triangles", "check the piece's mesh file");
  if (topo.component_count != 1)
    throw Error(ErrorCode::bad_mesh, head + "has " + std::to_string(topo.component_count) + " connected components",
                "give each component its own piece (a group of the mesh file), or remove the stray parts");
  if (topo.boundary_loops.empty())
    throw Error(ErrorCode::bad_mesh, head + "is closed (it has no boundary)",
                "cut it open along a seam first (seams.cut), or open it where the garment has an opening");
  if (topo.boundary_loops.size() != 1)
    throw Error(ErrorCode::bad_mesh,
                head + "has " + std::to_string(topo.boundary_loops.size()) +
                    " boundary loops (a tube, or a sheet with holes)",
                "cut it along a seam that joins its boundary loops (seams.cut) so that one loop remains");
  if (const int handles = topo.genus(); handles != 0)
    throw Error(ErrorCode::bad_mesh,
                head + "has Euler characteristic " + std::to_string(1 - 2 * handles) + " (a disk has 1): it has handles",
                "cut it along seams until it is a disk (seams.cut)");
}

double match_area(const TriangleMesh& mesh, std::vector<Vec2>& positions) {
  const double area3d = total_area(mesh);
  double area2d = 0.0;
  for (const auto& t : mesh.triangles) area2d += std::abs(flat_signed_area(positions, t));
  if (!(area2d > 0) || !std::isfinite(area2d)) return 1.0;
  const double scale = std::sqrt(area3d / area2d);
  for (auto& p : positions) p *= scale;
  return scale;
}

void move_to_origin(const TriangleMesh& mesh, std::vector<Vec2>& positions) {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  for (const auto& t : mesh.triangles)
    for (int v : t) lo = lo.cwiseMin(positions[v]);
  if (!std::isfinite(lo.x())) return;
  std::vector<char> used(positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  for (size_t v = 0; v < positions.size(); ++v) positions[v] = used[v] ? Vec2(positions[v] - lo) : Vec2(Vec2::Zero());
}

}  // namespace pattern
