// Where a piece's exact flat lengths lay out overlapping themselves (nothing in the model asks
// relaxed lengths to embed: the tights' right_back at 16 mm, docs/solver.md "Known limits"), a
// cut that separates the parts lying on each other: the shortest path along the mesh's edges,
// from boundary to boundary, that every overlap's two sides end up on opposite sides of.
#pragma once

#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct OverlapCutOptions {
  // Pairs of faces lying on each other that the cut must part, at most (spread over all such
  // pairs; at most 10): the search's state grows as 2 to this power.
  int max_overlaps = 6;
};

struct OverlapCut {
  std::vector<int> path;  // mesh vertices from a boundary vertex to another; empty: none found
  double length = 0.0;    // mm, along the 3D mesh
  int crossings = 0;      // boundary crossings of the layout it was asked about
  int overlaps = 0;       // pairs of faces lying on each other that it was to part (at most max_overlaps)
  int separated = 0;      // of those, how many the cut separates
  // The exact layouts of the two parts the cut leaves, from the same lengths: whether each
  // gives them (E_L <= 1e-9) free of flipped triangles and boundary crossings (checked, not
  // assumed).
  bool parts_valid = false;
};

// `layout` is the exact layout of `rest_lengths` (layout_from_lengths). Only for a disk
// (Topology::is_disk) whose layout is finite and crosses its boundary; otherwise no path. One
// cut, found by a heuristic: it parts the sampled pairs, which need not part the whole overlap
// (parts_valid says whether it did); a strip turning more than 720 degrees needs two, which
// flatten.lengths finds by cutting the part that still lies on itself again.
OverlapCut propose_overlap_cut(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                               const std::vector<Vec2>& layout, const OverlapCutOptions& options = {});

}  // namespace pattern
