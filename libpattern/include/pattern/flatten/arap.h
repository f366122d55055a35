// Baseline: CGAL's as-rigid-as-possible parameterisation (Liu et al. 2008), which keeps each
// triangle as close to its 3D shape as it can, so its scale is the mesh's own.
#pragma once

#include <string>

#include "pattern/flatten/baseline.h"

namespace pattern {

struct ArapOptions {
  double lambda = 1000.0;   // CGAL's blend: large is ARAP, 0 is ASAP (conformal)
  int max_iterations = 50;  // local/global iterations
  double tolerance = 1e-6;  // stop when the energy changes by less than this fraction
  bool match_area = true;   // scale to the 3D area (see arap.cpp for why)
};

// The mesh must be a disk (see require_disk). Throws Error(solver_failed) when CGAL fails.
BaselineResult arap_layout(const TriangleMesh& mesh, const Topology& topo, const ArapOptions& options = {},
                           const std::string& what = "piece");

}  // namespace pattern
