#include "pattern/solve/pressure_regions.h"

namespace pattern {

std::vector<std::uint8_t> pressure_map_vertices(const Piece& piece) {
  const Topology& topo = piece.topology;
  const int nv = piece.mesh.vertex_count();
  const bool kinds = piece.edge_kind.size() == topo.edges.size();
  std::vector<std::uint8_t> counted(nv, 0);
  for (int v = 0; v < nv && v + 1 < static_cast<int>(topo.vertex_edges.offsets.size()); ++v)
    counted[v] = topo.vertex_edges.size(v) > 0;
  for (int e = 0; e < topo.edge_count(); ++e)
    if (kinds ? piece.edge_kind[e] == EdgeKind::free : topo.is_boundary_edge(e))
      counted[topo.edges[e][0]] = counted[topo.edges[e][1]] = 0;
  return counted;
}

std::vector<std::vector<std::uint8_t>> region_vertices(const Garment& garment, const PressureRegion& region) {
  std::vector<std::vector<std::uint8_t>> out;
  out.reserve(garment.pieces.size());
  for (const Piece& piece : garment.pieces) {
    std::vector<std::uint8_t> in = pressure_map_vertices(piece);
    for (size_t v = 0; v < in.size(); ++v)
      if (in[v] && !region.contains(piece.mesh.positions[v])) in[v] = 0;
    out.push_back(std::move(in));
  }
  return out;
}

}  // namespace pattern
