// What the baseline flattenings (LSCM, ARAP, shrink) share: their result, and the check that a
// piece is a topological disk, which CGAL's parameterisers need. Rejecting other meshes here
// turns CGAL's "could not solve linear system" into a message that says what to do.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct BaselineResult {
  std::string method;           // "lscm", "arap", "shrink"
  std::vector<Vec2> positions;  // #V, mm; vertices in no face at (0, 0)
  double seconds = 0.0;         // wall time of the method itself
  double scale = 1.0;           // factor applied to the method's raw output (1 when none)
  int iterations = 0;           // ARAP's, or 0
};

// Throws Error(bad_mesh) naming `what` unless the mesh is one connected component with exactly
// one boundary loop (a topological disk), saying how to make it one (cut it, split it).
void require_disk(const TriangleMesh& mesh, const Topology& topo, std::string_view what, std::string_view method);

// Scales `positions` about the origin so that the flat area equals the 3D area of the mesh,
// and returns the factor. LSCM's output has an arbitrary scale; a pattern must be to scale.
double match_area(const TriangleMesh& mesh, std::vector<Vec2>& positions);

// Moves the layout so its bounding box starts at (0, 0).
void move_to_origin(const TriangleMesh& mesh, std::vector<Vec2>& positions);

}  // namespace pattern
