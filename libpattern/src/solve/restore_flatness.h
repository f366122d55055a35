// Default mode's last resort for flatness (restore_flatness.cpp). Private to src/solve.
#pragma once

#include <Eigen/Core>

#include "pattern/solve/relax_model.h"
#include "solve/relax_common.h"

namespace pattern::relax_detail {

struct FlatnessRestorationOptions {
  double tolerance = 1e-11;  // the largest flatness violation that counts as flat (rad)
  int max_steps = 30;
  Deadline deadline;  // the solve's max_seconds: once it has passed, no further step is taken
};

struct FlatnessRestoration {
  bool flat = false;
  bool time_limited = false;  // stopped by the deadline
  int steps = 0;
  double violation = 0;  // the largest flatness violation at the end (rad)
};

// Gauss-Newton on the flatness rows alone from `eps`, for an iteration that ended without flat
// lengths where the conformal projection could not help (a piece with every boundary sewn
// whose conformal flattening would lengthen bars). Each step is the least change of the free
// bars' strains that cancels the violated rows to first order (developability everywhere;
// eq. 8 and eq. 9 rows where violated) and keeps every strain >= 0, its bars on zero found by
// block principal pivoting; sewn and strain-anchored bars are held. A backtracking line search
// on the sum of squared violations takes it, damped (Levenberg-Marquardt) where no length of
// it lowers that. `eps` is changed only where it ends flat to `tolerance` within `max_steps`
// and before the deadline.
FlatnessRestoration restore_flatness(const RelaxModel& model, Eigen::VectorXd& eps,
                                     const FlatnessRestorationOptions& options);

}  // namespace pattern::relax_detail
