// Garments built directly from generated meshes, without a scene or the pipeline, for the tests
// of every area (the robustness stress cases, export, flatten, remesh).
#pragma once

#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"

namespace pattern::testing {

// One piece per mesh, named "piece0", "piece1", ... (the name also labels topology errors),
// every boundary edge free; then, unless `sew` is false, sewn wherever boundaries coincide
// exactly (SewOptions{}).
inline Garment make_garment(const std::vector<TriangleMesh>& meshes, bool sew = true) {
  Garment g;
  for (size_t i = 0; i < meshes.size(); ++i) g.pieces.push_back(make_piece("piece" + std::to_string(i), meshes[i]));
  if (sew) sew_coincident_boundaries(g, SewOptions{});
  return g;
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

}  // namespace pattern::testing
