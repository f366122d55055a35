// Default mode's last resort for flatness (restore_flatness.cpp). Private to src/solve.
#pragma once

#include <Eigen/Core>

#include "pattern/solve/relax_model.h"

namespace pattern::relax_detail {

struct FlatnessRestoration {
  bool flat = false;
  int steps = 0;
  double violation = 0;  // the largest flatness violation at the end (rad)
};

// Gauss-Newton on the flatness rows alone from `eps`, for an iteration that ended without flat
// lengths where the conformal projection could not help (a piece with every boundary sewn
// whose conformal flattening would lengthen bars). Each step is the least change of the free
// bars' strains that cancels the violated rows to first order (developability everywhere;
// eq. 8 and eq. 9 rows where violated): sewn and strain-anchored bars are held, and a bar the
// step would take below zero is put at zero and held from then on. `eps` is changed only where
// it ends flat to `tolerance` within `max_steps`.
FlatnessRestoration restore_flatness(const RelaxModel& model, Eigen::VectorXd& eps, double tolerance, int max_steps = 30);

}  // namespace pattern::relax_detail
