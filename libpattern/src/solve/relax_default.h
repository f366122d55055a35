// The default-mode solver of relax_lengths (relax_default.cpp). Private to src/solve.
#pragma once

#include <Eigen/Core>

#include "pattern/solve/friction_cone.h"
#include "pattern/solve/relax.h"
#include "pattern/solve/rest_metric_smoothing.h"
#include "solve/relax_common.h"

namespace pattern::relax_detail {

// Whether and why solve_default gave up; relax_lengths then solves again from the capped start.
enum class GaveUp {
  no,                 // also where a saved iterate was returned instead
  start_not_lowered,  // with `cap_start`: the cap would not lower the start (no iteration; `eps` is the start)
  unfactorisable,     // no damping up to its cap factorised the step's system
  no_progress,        // the interior-point method's steps died out short of flatness
  refused_at_cap,     // every step was refused at the damping's cap for stall_window iterations
};

// The rows default mode's solve evaluates again at every iteration, where the garment has them.
struct NonlinearTerms {
  const FrictionCone* friction = nullptr;  // the balance rows as friction cones instead (friction_cone.h)
  const RestMetricSmoothing* rest_metric = nullptr;  // rest_metric_smoothing.h
};

// Default mode: minimise the weighted equilibrium and pressure rows (linear in eps) subject to
// exact flatness (developability, active eq. 8 and eq. 9 rows as equalities), sewn bars and
// strain anchors fixed, and eps >= 0 by an active set (by a primal-dual barrier where that
// breaks down or stalls, docs/solver.md item 12). Each step is the equality-constrained
// Gauss-Newton (KKT) step, computed with one positive definite factorisation of
// H + rho G^T G and Uzawa updates of the multipliers; a backtracking line search on an exact
// penalty merit function globalises it.
// With `cap_start`, the uniform start is capped by largest_start_keeping_triangles. A non-empty
// `given_start` (one strain per bar, NaN where there is none) is the start of the bars that are
// not fixed (RelaxStart::piece_strains), the uniform one where it is NaN.
// `terms` adds the rows that are not linear in eps, evaluated again at every iteration.
void solve_default(const RelaxModel& model, const NonlinearTerms& terms, const RelaxOptions& options,
                   const Deadline& deadline, RelaxResult& result, Eigen::VectorXd& eps, bool cap_start,
                   const Eigen::VectorXd& given_start, GaveUp& gave_up);

}  // namespace pattern::relax_detail
