// Discrete conformal equivalence (Springborn, Schroeder and Pinkall 2008) as a projection onto
// flat lengths: per-vertex log scale factors u with l0_ij = exp((u_i + u_j) / 2) * l_ij, solved
// by Newton so that every interior vertex's angle sum is 2 pi. Boundary vertices keep u = 0, so
// boundary bars keep their lengths. The Jacobian of the angle sums by u is minus half the cotan
// Laplacian of the current lengths: Newton on this convex problem converges in a few steps.
#pragma once

#include <string>
#include <vector>

#include "pattern/solve/relax_model.h"

namespace pattern {

struct CetmResult {
  std::vector<double> lengths;  // #bars, the flat lengths
  int iterations = 0;
  bool converged = false;
  double max_defect = 0;  // rad, over interior vertices, at the end
};

// Makes `lengths` (#bars of `model`) exactly flat at every interior vertex of every piece.
CetmResult conformal_flatten(const RelaxModel& model, const std::vector<double>& lengths, int max_iterations = 50,
                             double tolerance = 1e-13);

struct TensileFlatResult {
  std::vector<double> strains;  // #bars; empty where it failed
  int scaled_pieces = 0;        // pieces shrunk as a whole to keep every strain >= 0
  std::string failure;          // why it failed; empty on success
};

// The flat tensile lengths conformally nearest to the relaxed lengths of `strains`: conformal_flatten
// (boundary bars keep their lengths, so sewn bars stay unstretched), then every piece without a sewn
// bar whose flattening lengthened a bar is shrunk as a whole, which keeps every angle and so the
// flatness, until no bar is compressed. It fails (with the reason) where the flattening does not
// converge, a piece with sewn bars would need a compressed bar, or a triangle breaks.
TensileFlatResult tensile_conformal_flatten(const RelaxModel& model, const std::vector<double>& strains);

}  // namespace pattern
