// Baseline: CGAL's least-squares conformal map (Lévy et al. 2002), in its fastest
// configuration (CHOLMOD supernodal solver traits), so that speed comparisons are honest.
// LSCM preserves angles, not lengths, and its scale is arbitrary: the layout is scaled so its
// area equals the 3D area, as a designer would.
#pragma once

#include <string>

#include "pattern/flatten/baseline.h"

namespace pattern {

struct LscmOptions {
  bool match_area = true;  // scale to the 3D area (else CGAL's raw uv)
};

// The mesh must be a disk (see require_disk); `what` names the piece in errors.
// Throws Error(solver_failed) when CGAL reports a failure.
BaselineResult lscm_layout(const TriangleMesh& mesh, const Topology& topo, const LscmOptions& options = {},
                           const std::string& what = "piece");

}  // namespace pattern
