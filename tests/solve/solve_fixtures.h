// Garments built directly from generated meshes, for the solver's tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "support/garment_fixtures.h"

namespace pattern::testing {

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

// A saddle and its mirror image (x -> -x), sewn where their boundaries meet.
inline Garment sewn_saddle_pair(const SaddleSpec& spec) {
  const TriangleMesh top = make_saddle(spec);
  TriangleMesh bottom = top;
  for (auto& p : bottom.positions) p.x() = -p.x();
  for (auto& t : bottom.triangles) std::swap(t[1], t[2]);
  return make_garment({top, bottom});
}

// The sewn saddle pair with a strain anchor of 0.1: every piece is sewn all round and curved
// negatively, so the conformal flattening would lengthen bars (by 6.9 %) and cannot keep the
// lengths in tension.
inline Garment sewn_saddle_with_strain_anchor() {
  Garment g = sewn_saddle_pair(SaddleSpec{});
  add_anchor(g, 0, Vec3(-25, 0, 0), 0.1, AnchorTarget::strain);
  return g;
}

}  // namespace pattern::testing
