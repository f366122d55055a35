#include "pattern/garment.h"

namespace pattern {

std::string_view to_string(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::interior: return "interior";
    case EdgeKind::free: return "free";
    case EdgeKind::sewn: return "sewn";
  }
  return "?";
}

std::string_view to_string(PressureModel model) {
  switch (model) {
    case PressureModel::membrane: return "membrane";
    case PressureModel::paper: return "paper";
  }
  return "?";
}

void Piece::reset_edge_kinds() {
  const int ne = topology.edge_count();
  edge_kind.assign(ne, EdgeKind::interior);
  edge_seam.assign(ne, -1);
  for (int e = 0; e < ne; ++e)
    if (topology.is_boundary_edge(e)) edge_kind[e] = EdgeKind::free;
}

void Piece::set_mesh(TriangleMesh new_mesh, const std::string& what) {
  mesh = std::move(new_mesh);
  topology = build_topology(mesh, what.empty() ? name : what);
  reset_edge_kinds();
  rest_lengths.clear();
  strains.clear();
  flat_positions.clear();
  baselines.clear();
}

Piece make_piece(std::string name, TriangleMesh mesh, std::string source) {
  Piece piece;
  piece.name = std::move(name);
  piece.source = std::move(source);
  piece.set_mesh(std::move(mesh), piece.source.empty() ? piece.name : piece.source);
  return piece;
}

bool PressureRegion::contains(const Vec3& position) const {
  if (shape == RegionShape::ball) return (position - center).norm() <= radius;
  // Half-open, so that bands given end to end ([a, b], [b, c]) share no vertex, which they would
  // each ask their own pressure.
  const double height = position.dot(up);
  return height >= from && height < to;
}

int Garment::piece_index(std::string_view name) const {
  for (size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace pattern
