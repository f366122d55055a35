// Garments built directly from generated meshes, for the solver's tests.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"
#include "support/garment_fixtures.h"

namespace pattern::testing {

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

inline Garment half_shell_cylinder(double radius, double edge, double pressure) {
  CylinderSpec spec;
  spec.radius = radius;
  spec.height = 100.0;
  spec.edge_length = edge;
  const auto shells = make_cylinder_half_shells(spec);
  Garment g = make_garment({shells[0], shells[1]});
  // One anchor, mid-height on the first half-shell (angle pi/2).
  add_anchor(g, 0, Vec3(0, radius, 50.0), pressure);
  return g;
}

// The same cylinder as one tube cut open along the generator at angle 0 and sewn to itself
// there (one self-seam), with the anchor at the same place.
inline Garment cut_tube_cylinder(double radius, double edge, double pressure) {
  CylinderSpec spec;
  spec.radius = radius;
  spec.height = 100.0;
  spec.edge_length = edge;
  Garment g = make_garment({make_cylinder_cut_open(spec)});
  add_anchor(g, 0, Vec3(0, radius, 50.0), pressure);
  return g;
}

}  // namespace pattern::testing
