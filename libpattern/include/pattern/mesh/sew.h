// Finding seams: boundary vertices of pieces that coincide in 3D are sewn together, and a
// boundary edge whose two ends are sewn to the two ends of another boundary edge is a sewn
// edge. This is how "seams": "auto" works, and also how a tube cut open along one line sews
// to itself.
#pragma once

#include <string>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

struct SewPair {
  int piece_a = -1, piece_b = -1;  // equal for a self-seam
  std::string name;                // empty: "<a>+<b>"
};

struct SewOptions {
  double tolerance = 0.0;  // mm; two boundary vertices closer than this coincide (0 = exactly)
  // Which piece pairs may be sewn; empty means every pair, including a piece with itself.
  std::vector<SewPair> pairs;
};

struct SewResult {
  int sewn_edges = 0;  // over all pieces, counting both sides
  int sewn_nodes = 0;
  int seams = 0;
  std::vector<std::string> warnings;
};

// Marks sewn edges (EdgeKind::sewn, edge_seam) and fills Garment::seams and sewn_nodes,
// replacing any earlier seams. Pieces must have their topology built. Seams are maximal runs of
// consecutive boundary edges sewn to one partner piece, named "<a>+<b>" or, when a pair has
// several, "<a>+<b>/1", "<a>+<b>/2", ... in boundary order.
SewResult sew_coincident_boundaries(Garment& garment, const SewOptions& options);

}  // namespace pattern
