// Conjugate gradients on a symmetric positive semidefinite operator, stopped where the residual
// stalls. Default mode's solve uses it for the KKT step's multipliers, (G M^-1 G') lambda = rhs,
// whose operator is applied with M's factorisation. Where the working set's rows depend on the
// free bars that system is inconsistent and CG cannot converge: on the liner scene 77 of 222
// solves ran to the 200-iteration cap with the residual flat from the 50th iteration, 93 % of
// all CG iterations (docs/solver.md item 26). So the iteration also stops where a window of
// iterations has not cut the squared residual by `stall_factor` while it is still above
// `stalled_above` of the right-hand side's. A consistent system whose residual falls unevenly
// can be stopped too: with eigenvalues over four decades, at 100 iterations instead of going on
// to 8.8e-4 at 200 (tests/solve/conjugate_gradients_test.cpp). A window of 30 spares that one,
// but sent the liner scene's solve to 500 iterations unconverged; default mode keeps 20.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace pattern {

struct ConjugateGradientOptions {
  int max_iterations = 200;
  double relative_tolerance2 = 1e-26;  // stop at |r|^2 <= this |rhs|^2 ...
  double absolute_tolerance2 = 1e-30;  // ... or at this, whichever is larger
  int stall_window = 20;               // 0: never stop on a stall; checked from 2 windows on
  double stall_factor = 0.5;           // a window must cut |r|^2 below this times its start
  double stalled_above = 1e-4;         // only |r|^2 above this |rhs|^2 can stall
};

struct ConjugateGradientResult {
  int iterations = 0;
  double residual_norm2 = 0.0;  // |rhs - A x|^2 as the recursion carries it
  double rhs_norm2 = 0.0;
  bool stalled = false;  // stopped by the stall rule
};

// A x = rhs from `x`, which is updated. `apply(v)` returns A v. It also stops where A's
// curvature along a direction is not positive or a step is not finite (x keeps its last value).
// `start_residual`, where given, is rhs - A x at the start as the caller computes it (Eigen
// writes `rhs - G w` as rhs with G w subtracted term by term, which rounds differently from
// rhs - apply(x); default mode's solve passes its own, so that its lengths stay bit-identical).
ConjugateGradientResult conjugate_gradients(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& apply,
                                            const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                                            const ConjugateGradientOptions& options = {},
                                            const Eigen::VectorXd* start_residual = nullptr);

}  // namespace pattern
