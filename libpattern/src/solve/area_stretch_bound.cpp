#include "pattern/solve/area_stretch_bound.h"

#include <numbers>

#include "pattern/mesh/geometry.h"

namespace pattern {

std::optional<AreaStretchBound> area_stretch_bound(const Piece& piece) {
  AreaStretchBound b;
  b.surface_area = total_area(piece.mesh);
  const std::vector<double> lengths = edge_lengths(piece.mesh, piece.topology);
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.topology.is_boundary_edge(e)) b.boundary_length += lengths[e];
  if (!(b.boundary_length > 0)) return std::nullopt;
  b.pattern_area_max = b.boundary_length * b.boundary_length / (4.0 * std::numbers::pi);
  b.stretch = b.surface_area / b.pattern_area_max;
  return b;
}

}  // namespace pattern
