// Garments built directly from generated meshes, without a scene or the pipeline, for the tests
// of every area (the robustness stress cases, export, flatten, remesh).
#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"

namespace pattern::testing {

// How many of the piece's edges are of `kind`.
inline int count_kind(const Piece& piece, EdgeKind kind) {
  return static_cast<int>(std::count(piece.edge_kind.begin(), piece.edge_kind.end(), kind));
}

// One piece per mesh, named "piece0", "piece1", ... (the name also labels topology errors),
// every boundary edge free; then, unless `sew` is false, sewn wherever boundaries coincide
// exactly (SewOptions{}).
inline Garment make_garment(const std::vector<TriangleMesh>& meshes, bool sew = true) {
  Garment g;
  for (size_t i = 0; i < meshes.size(); ++i) g.pieces.push_back(make_piece("piece" + std::to_string(i), meshes[i]));
  if (sew) sew_coincident_boundaries(g, SewOptions{});
  return g;
}

// The vertex of `mesh` nearest to `point`.
inline int nearest_vertex(const TriangleMesh& mesh, const Vec3& point) {
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const double dv = (mesh.positions[v] - point).norm();
    if (dv < d) {
      d = dv;
      best = v;
    }
  }
  return best;
}

// A pressure (or strain) anchor at the vertex nearest to `point`, snapped as the scene's anchors are.
inline void add_anchor(Garment& g, int piece, const Vec3& point, double value,
                       AnchorTarget target = AnchorTarget::pressure) {
  Anchor a;
  a.target = target;
  a.value = value;
  a.point = point;
  a.vertex = nearest_vertex(g.pieces[piece].mesh, point);
  a.snap_distance = (g.pieces[piece].mesh.positions[a.vertex] - point).norm();
  g.pieces[piece].anchors.push_back(a);
}

// A pressure region asking a mean of `value` Pa between heights `from` and `to` (mm) along +z.
inline void add_band(Garment& g, std::string name, double from, double to, double value) {
  PressureRegion r;
  r.name = std::move(name);
  r.shape = RegionShape::band;
  r.up = Vec3::UnitZ();
  r.from = from;
  r.to = to;
  r.value = value;
  g.pressure_regions.push_back(std::move(r));
}

// The tube of `spec` as the two half-shells of make_cylinder_half_shells, "front" and "back",
// sewn on their two generator seams: each cuff is then one opening split between the pieces.
inline Garment sewn_half_shells(const CylinderSpec& spec = {}) {
  const auto shells = make_cylinder_half_shells(spec);
  Garment g;
  g.pieces.push_back(make_piece("front", shells[0]));
  g.pieces.push_back(make_piece("back", shells[1]));
  sew_coincident_boundaries(g, SewOptions{});
  return g;
}

// A truncated cone cut open along one generator and sewn there: a sleeve on a tapered limb,
// open at both ends. Its taper: tan(alpha) = (bottom - top) / height.
inline Garment tapered_sleeve(double bottom = 60.0, double top = 45.0, double height = 100.0, double edge = 8.0) {
  ConeSpec spec;
  spec.bottom_radius = bottom;
  spec.top_radius = top;
  spec.height = height;
  spec.edge_length = edge;
  spec.cut_open = true;
  return make_garment({make_truncated_cone(spec)});
}

}  // namespace pattern::testing
