// Splitting a solved piece in two along a path of its edges, from boundary to boundary, with a
// new seam that sews the parts back together along the path. It is how a piece whose exact flat
// lengths lay out on themselves (flatten/overlap_cut.h) becomes two patterns that each give
// their lengths exactly: the path's bars keep their relaxed length on both sides, so the new
// seam's two sides match by construction. CGAL-free.
#pragma once

#include <string>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

// A part of a mesh cut along a path, and where its elements come from.
struct MeshPart {
  TriangleMesh mesh;
  Topology topology;
  std::vector<int> source_vertex;  // #V of the part: the vertex of the input it copies
  std::vector<int> source_edge;    // #E of the part: the edge of the input it lies on
};

// Cuts `mesh` open along the edges joining consecutive vertices of `path` and returns the
// connected parts it falls into, larger (by faces) first, each face keeping its corner order.
// `what` names the mesh in topology errors. Both splitting a piece and checking a proposed cut
// (overlap_cut.h) use it; a path from boundary to boundary across a disk leaves two parts.
std::vector<MeshPart> cut_along_path(const TriangleMesh& mesh, const Topology& topology, const std::vector<int>& path,
                                     const std::string& what);

// A seam of the piece that an end of the path divided, and the seams it became.
struct DividedSeam {
  std::string name;       // its name before the split
  std::vector<int> runs;  // indices into garment.seams, in order along it
};

// A seam that lies on one part, renamed because its name was made from the split piece's.
struct RenamedSeam {
  std::string name;  // its name before the split
  int seam = -1;     // its index in garment.seams (unchanged)
};

// The larger part (by faces) takes the split piece's index.
struct PieceSplit {
  int second = -1;  // the other part, appended to garment.pieces
  int seam = -1;    // the new seam along the path, appended to garment.seams
  // Each divided seam is cut into runs where its edges change part; every run is named by the
  // pieces it joins, "<a>+<b>" in piece order, then "/2", "/3", ... where taken. The first run
  // takes the seam's index, the others are appended.
  std::vector<DividedSeam> divided_seams;
  // A seam that lies on one part keeps its name, unless seams.tag made that name from its
  // pieces' ("<a>+<b>" or "<a>+<b>/k"): then it is named from the part as a run is (its "/k"
  // dropped, "/2", ... where taken), and listed here.
  std::vector<RenamedSeam> renamed_seams;
};

// `base`, or "<base>/2", "<base>/3", ... if a seam has that name already.
std::string unused_seam_name(const Garment& garment, const std::string& base);

// Splits garment.pieces[piece] along `path`: its vertices, from a boundary vertex along interior
// edges through interior vertices to another boundary vertex, which must part the piece into two
// connected pieces, named `first_name` and `second_name`. Everything computed per edge or per
// vertex is carried over: edge kinds and seams (the path's edges become sewn, on both sides, to
// the new seam `seam_name`), rest lengths, strains and anchors (an anchor on the path goes to
// the first part, where its vertex is now on the boundary). Flat positions and baselines are
// cleared: lay both parts out again. Sewn nodes are renumbered, and the two copies of each path
// vertex are sewn to each other (joining the node an end of the path may already be in). Throws
// Error(bad_usage) naming the piece when the path is not such a path, or when a name is empty or
// taken (the first part may keep the piece's own name).
PieceSplit split_piece_along_path(Garment& garment, int piece, const std::vector<int>& path,
                                  const std::string& first_name, const std::string& second_name,
                                  const std::string& seam_name);

}  // namespace pattern
