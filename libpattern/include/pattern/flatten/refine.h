// Refinement of a flat layout so its edges match the relaxed lengths (paper, section 4.2, "the
// obtained 2D mesh can be further optimised"): Gauss-Newton on
//   E = sum_e ((|p_i - p_j| - l0_e) / l0_e)^2,
// with a small Levenberg damping for the rigid motions, a check that no triangle flips, and
// the step halved until it lowers E without flipping any triangle.
#pragma once

#include <string>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct RefineOptions {
  int max_iterations = 100;
  // Stop when every relative length residual |l* - l0| / l0 is below this.
  double residual_tolerance = 1e-13;
  // Stop when an accepted step lowers E by less than this fraction of E.
  double relative_decrease = 1e-14;
  int max_backoffs = 20;  // halvings of one step before damping more
  // Also reject a step that makes the boundary cross itself more often than at the start, so a
  // valid layout stays valid (no flipped triangle, no overlap).
  bool keep_boundary_simple = true;
};

struct RefineResult {
  std::vector<Vec2> positions;  // #V, mm
  int iterations = 0;           // accepted Gauss-Newton steps
  int backoffs = 0;             // step halvings, over all iterations (flips or no decrease)
  bool converged = false;       // residual_tolerance reached, or no further decrease possible
  std::string stop_reason;      // why it stopped, in words
  double energy_before = 0.0, energy_after = 0.0;              // E
  double length_error_before = 0.0, length_error_after = 0.0;  // E_L, paper eq. 25
  double max_residual_after = 0.0;  // max_e |l* - l0| / l0
  int flipped_before = 0, flipped_after = 0;  // faces with flat signed area <= 0
};

// `initial` is #V, e.g. LayoutResult::positions. Faces flipped in `initial` are left free to
// unflip; faces unflipped in `initial` stay unflipped.
RefineResult refine_layout(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                           const std::vector<Vec2>& initial, const RefineOptions& options = {});

}  // namespace pattern
