// Least-squares rows that are not linear in the strains, evaluated at a point with their
// Jacobian: default mode's solve adds their Gauss-Newton term J'J (and their own curvature,
// where they give it) to its Hessian and evaluates them again at every iteration (the friction cones, friction_cone.h; the rest metric's
// smoothness, rest_metric_smoothing.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace pattern {

struct NonlinearRows {
  Eigen::VectorXd residual;              // weighted
  Eigen::SparseMatrix<double> jacobian;  // weighted, #rows by #bars; empty unless asked
  double value = 0.0;                    // 1/2 |residual|^2
  // Where the rows' own curvature sum_i r_i Hess(r_i) is diagonal (each row a sum of functions
  // of one bar each), its diagonal, #bars: with it J'J + diag is the exact Hessian of `value`.
  // Empty where the rows leave it out (the friction cones' Jacobian rows give it whole).
  Eigen::VectorXd curvature;
};

}  // namespace pattern
