// A lower bound on how much any flat tensile pattern of a piece must stretch to cover it.
// In tension every bar's relaxed length is at most its 3D length, so the pattern's boundary is
// at most the piece's boundary length L, and by the isoperimetric inequality the pattern
// encloses at most L^2 / (4 pi). A piece of area A therefore needs its area stretched, on
// average, by at least A / (L^2 / (4 pi)), whatever the solver does: a hemisphere needs 2, a
// deep sack (an uncut liner or stocking) much more. Such a piece cannot be laid flat at the
// strains of a garment; it has to be cut. (Degenerate relaxed triangles could meet the bound at
// small strains, but they are not a pattern either.)
#pragma once

#include <optional>

#include "pattern/garment.h"

namespace pattern {

struct AreaStretchBound {
  double surface_area = 0;     // mm^2, the piece in 3D
  double boundary_length = 0;  // mm, every boundary edge (free and sewn)
  double pattern_area_max = 0; // mm^2, L^2 / (4 pi)
  double stretch = 0;          // surface_area / pattern_area_max
};

// Absent for a piece without boundary (it cannot be flattened at all).
std::optional<AreaStretchBound> area_stretch_bound(const Piece& piece);

// Above this bound a piece is reported as one that needs a cut (a hemisphere is at 2; the
// solver's default mode was measured to converge on caps up to about 1.2).
inline constexpr double needs_cut_stretch = 1.8;

}  // namespace pattern
