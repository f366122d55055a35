// Sewn nodes (Garment::sewn_nodes) rebuilt after the vertices they list changed: by a split
// (split_piece.cpp) or a merge (merge_pieces.cpp). Private to src/mesh.
#pragma once

#include <vector>

#include "pattern/garment.h"

namespace pattern {

// Groups that share a vertex made one, each sorted without repeats; groups of fewer than two
// members dropped; the groups sorted by their first member (Garment::sewn_nodes' order).
std::vector<std::vector<VertexRef>> merged_sewn_groups(const std::vector<std::vector<VertexRef>>& groups);

}  // namespace pattern
