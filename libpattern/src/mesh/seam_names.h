// How seams that a split or a merge makes are named: from their pieces' names, "<a>+<b>" in
// piece order, then "/2", "/3", ... where taken, as seams.tag names them. Private to the mesh
// operations that change a garment's pieces (split_piece.cpp, merge_pieces.cpp).
#pragma once

#include <string>

#include "pattern/garment.h"

namespace pattern::seam_names {

// Whether a seam other than garment.seams[except] has the name.
bool taken(const Garment& garment, const std::string& name, int except = -1);

// `base`, or "<base>/2", "<base>/3", ... where another seam than `except` has it, or it is `reserved`.
std::string unused(const Garment& garment, const std::string& base, const std::string& reserved, int except);

// A name seams.tag makes from a seam's pieces' names (`base` = "<a>+<b>" in piece order): `base`
// itself, or "<base>/k" where the pair has more than one seam. A seam's name of this form follows
// its pieces when they change, so that no seam names a piece the garment no longer has (a
// scene's name that happens to have this form follows them too).
bool named_from_pieces(const std::string& name, const std::string& base);

// "<a>+<b>" for the pieces' names, the lower index first.
std::string base_for(const std::string& name_of_lower, const std::string& name_of_higher);

}  // namespace pattern::seam_names
