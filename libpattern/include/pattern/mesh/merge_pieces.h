// Joining two pieces into one along the seams between them: the seam's two copies of each
// vertex become one vertex, its edges interior edges, and what was sewn to either piece is sewn
// to the joined one. It is how a small part that a split leaves (flatten.lengths: the tights'
// 3-face flap at a corner) goes to the neighbour it is sewn to, instead of being cut and sewn
// as a pattern of its own: the seams there move, the pieces stay as many. CGAL-free.
#pragma once

#include <string>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

// A seam whose name followed its pieces: it had been made from the joined piece's name.
struct SeamRename {
  std::string was;
  std::string now;
};

struct PieceMerge {
  bool merged = false;
  std::string refused;  // why not, where not merged (the garment is then unchanged)
  int piece = -1;       // the joined piece's index in garment.pieces (`into`'s, less one where `from` was before it)
  int welded_vertices = 0;                 // vertex pairs of the seams between them made one
  std::vector<std::string> joined_seams;   // the seams between them, gone: their edges are interior
  std::vector<SeamRename> renamed_seams;   // seams of `from` now named from `into`
  // Two seams between the same pieces that now meet end to end, both named from their pieces,
  // become one (the first keeps its index): each entry is the seams' names before, then after.
  std::vector<std::vector<std::string>> concatenated_seams;
};

// Joins garment.pieces[from] to garment.pieces[into] along every seam between them, and removes
// `from` from the garment. The joined piece has `into`'s name, vertices (in order, then those of
// `from` that no seam welds) and faces (then those of `from`). Edge kinds, seams, anchors,
// rest lengths and strains are carried (a seam's edges become interior, keeping `into`'s rest
// length and strain, where both pieces have them); flat positions and baselines are cleared.
// Sewn nodes are renumbered. Refused, with the reason and the garment unchanged, where no seam
// joins them, where a seam's two copies of a vertex are further apart than 1 % of the shortest
// edge at `from`'s copy (the weld puts it at `into`'s; seams.tag sews within a tolerance), where the
// joined piece would not be a manifold oriented mesh, or would have a hole or a handle that
// neither piece had, or where an edge of both that no seam joins would close.
// Throws Error(bad_usage) where an index is not a piece's, or both are one.
PieceMerge merge_pieces(Garment& garment, int into, int from);

}  // namespace pattern
