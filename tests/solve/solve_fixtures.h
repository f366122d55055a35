// Garments built directly from generated meshes, for the solver's tests.
#pragma once

#include <string>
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

}  // namespace pattern::testing
