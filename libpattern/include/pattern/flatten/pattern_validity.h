// Checks every flat pattern must pass before it is cut: no flipped triangle, a boundary that
// does not overlap itself, a pattern in z = 0, and sewn boundaries of equal length on both sides.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct PatternValidity {
  int flipped_triangles = 0;   // faces with flat signed area <= 0 (the mesh's faces are CCW)
  int boundary_crossings = 0;  // pairs of boundary segments, sharing no vertex, that touch or cross
  int non_finite_positions = 0;
  double max_abs_z = 0.0;      // of the 3D points the pattern is written as; 0 unless a bug
  bool valid() const {
    return flipped_triangles == 0 && boundary_crossings == 0 && non_finite_positions == 0 && max_abs_z == 0.0;
  }
};

// `flat` is #V. Boundary segments are those of topo.boundary_loops (every loop, so a hole that
// crosses the outline counts too).
PatternValidity check_pattern(const TriangleMesh& mesh, const Topology& topo, const std::vector<Vec2>& flat);

// Two boundary segments (vertex pairs, in their loop's direction) that share no vertex and
// touch or cross in `flat`.
struct BoundaryCrossing {
  std::array<int, 2> first, second;
};
// Every such pair, in a fixed order (the sweep's); check_pattern counts them. None where a
// position is not finite.
std::vector<BoundaryCrossing> boundary_crossing_pairs(const Topology& topo, const std::vector<Vec2>& flat);

// The pattern as the 3D points it is written as (z = 0): what pattern.obj holds.
std::vector<Vec3> pattern_points(const std::vector<Vec2>& flat);

struct SeamLengthCheck {
  std::string seam;
  double length_a = 0.0, length_b = 0.0;  // flat lengths of the two sides, mm
  double relative_difference = 0.0;       // |a - b| / max(a, b)
  bool equal = false;                     // relative_difference <= tolerance
};

// For every seam of `garment` whose pieces both have a layout, the flat lengths of its sides.
// `layouts[p]` is the layout of piece p (#V of that piece), or null when it has none.
std::vector<SeamLengthCheck> check_seam_lengths(const Garment& garment, const std::vector<const std::vector<Vec2>*>& layouts,
                                                double tolerance = 1e-6);

}  // namespace pattern
