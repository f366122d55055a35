// MINRES (Paige and Saunders 1975) on a symmetric positive semidefinite operator. Unlike
// conjugate gradients it minimises |rhs - A x| over each Krylov space, so its residual never
// grows, and on an inconsistent system (A singular, rhs partly outside its range) it ends at a
// least-squares solution, by the normal-equations test |A r| <= tol |A| |r|, or where it
// stalls. Default mode's multipliers' system (G M^-1 G') lambda = rhs is inconsistent where the
// working set's rows depend on the free bars; `solver.multipliers: "minres"` solves it by this
// instead of conjugate gradients (docs/solver.md item 27).
#pragma once

#include <Eigen/Core>
#include <functional>

namespace pattern {

struct MinimumResidualOptions {
  int max_iterations = 200;
  double relative_tolerance = 1e-13;      // stop at |r| <= this |rhs| ...
  double absolute_tolerance = 1e-15;      // ... or at this, whichever is larger
  double least_squares_tolerance = 1e-7;  // or at |A r| <= this |A| |r| (|A| from the Lanczos
                                          // tridiagonal: it grows with the iterations)
  // Or where a window of iterations has not cut |r|^2 below stall_factor times its start while
  // it is above stalled_above |rhs|^2, from the second window on (0: never). A nearly singular
  // system's residual sits on a plateau that the normal-equations test does not see for many
  // iterations (on the liner scene 65 of 210 solves ran to the cap without it).
  int stall_window = 20;
  double stall_factor = 0.5;
  double stalled_above = 1e-4;
};

struct MinimumResidualResult {
  int iterations = 0;
  double residual_norm2 = 0.0;  // |rhs - A x|^2: computed where it ended short, else as the
                                // recursion carries it
  double rhs_norm2 = 0.0;
  bool least_squares = false;   // stopped by the normal-equations test
  bool stalled = false;         // stopped by the stall rule
};

// A x = rhs, in the least-squares sense, from `x`, which is updated. `apply(v)` returns A v.
// It also stops where the Krylov space is exhausted or a value is not finite (x keeps its last
// finite value). `iterations` counts the updates of x (a least-squares end applies A once
// more). Where it ends short (least squares or stalled), x's part along the residual, which the
// iterations grow in A's null space, is taken away where that raises the squared residual by
// at most 0.1 % and does not take it over the right-hand side's.
MinimumResidualResult minimum_residual(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& apply,
                                       const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                                       const MinimumResidualOptions& options = {});

}  // namespace pattern
