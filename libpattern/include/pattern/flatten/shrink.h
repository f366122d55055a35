// Baseline: the industry habit of flattening the worn shape geometrically and shrinking the
// pattern by a fixed reduction (10% by default) so it compresses when worn. The geometric
// flattening is ours with rest lengths = 3D lengths (the closest to length-preserving).
#pragma once

#include <string>

#include "pattern/flatten/baseline.h"
#include "pattern/flatten/from_lengths.h"

namespace pattern {

struct ShrinkOptions {
  double reduction = 0.10;  // fraction removed from every length, in [0, 1)
  FlattenOptions flatten;   // of the geometric flattening
};

// Throws Error(bad_scene) for a reduction outside [0, 1).
BaselineResult shrink_layout(const TriangleMesh& mesh, const Topology& topo, const ShrinkOptions& options = {},
                             const std::string& what = "piece");

}  // namespace pattern
