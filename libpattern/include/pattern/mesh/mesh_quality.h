// Triangle quality of a mesh: the figures the remesher reports per piece and the target it is
// checked against.
#pragma once

#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// What "near-regular" means here (issue 4's acceptance: min angle >= 20 degrees and 95% of the
// triangles with aspect ratio <= 1.5).
struct QualityTarget {
  double min_angle_deg = 20.0;     // every corner angle at least this
  double max_aspect_ratio = 1.5;   // most triangles have an aspect ratio at most this
  double aspect_fraction = 0.95;   // "most": at least this fraction of the triangles
};

// Aspect ratio of a triangle is Verdict's triangle aspect ratio, l_max (a + b + c) / (4 sqrt(3) A)
// = l_max / (2 sqrt(3) r) with r the inradius: 1 for an equilateral triangle, growing without
// bound as it degenerates (a zero-area triangle counts as infinite, and lands in the last bin).
double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c);

struct MeshQuality {
  int faces = 0;
  double min_angle_deg = 0.0;   // over all corners
  double mean_angle_deg = 0.0;  // mean of each triangle's smallest angle
  double max_angle_deg = 0.0;
  int faces_below_min_angle = 0;  // triangles with a corner under the target's min angle
  double max_aspect_ratio = 0.0;  // finite: a degenerate triangle counts as 1e12
  double mean_aspect_ratio = 0.0;
  // Histogram of aspect ratios: counts[i] holds ratios in [bin_edges[i], bin_edges[i+1]); the
  // last bin is open ([bin_edges.back(), inf)). Edges: 1, 1.1, 1.2, 1.3, 1.5, 2, 3.
  std::vector<double> aspect_bin_edges;
  std::vector<int> aspect_counts;
  double fraction_within_aspect = 0.0;  // share of triangles with ratio <= target max_aspect_ratio
  // Edge-length spread, mm.
  int edges = 0;
  double edge_min = 0.0, edge_max = 0.0, edge_mean = 0.0, edge_stddev = 0.0;
  double edge_spread = 0.0;  // edge_max / edge_min (0 when there are no edges)
  bool meets_target = false;  // against the target it was measured with
};

// Measures `mesh` (topology built from it). Degenerate faces count as failing every target.
MeshQuality measure_quality(const TriangleMesh& mesh, const Topology& topo, const QualityTarget& target = {});

}  // namespace pattern
