// The balance of a garment that friction helps hold in place: at each node the tangential
// traction tau (the two balance rows, Pa) need not vanish, only stay within mu times the
// pressure p, the Coulomb cone |tau| <= mu p. Default mode's solve asks it in least squares,
// as it asks the frictionless balance: each node adds 1/2 w^2 (|tau| - mu max(p, 0))_+^2 to
// the objective, which is 1/2 w^2 |tau|^2 (the frictionless rows) where the fabric does not
// press, and 0 inside the cone.
//
// The term is written as two rows per node, weighted, whose squares sum to it and whose
// Jacobians give its exact Hessian where it is smooth (outside the cone, off p = 0): with
// tau = E eps, c = mu P eps, s = |tau| - c > 0, r = tau / |tau| and t perpendicular to r,
//   value 1/2 w^2 s^2,  gradient w^2 s (r'E - mu P),
//   Hessian w^2 [(r'E - mu P)'(r'E - mu P) + (s / |tau|) (t'E)'(t'E)],
// so row 0 is (r'E - mu P, residual s) and row 1 is (t'E, residual 0, weight sqrt(s / |tau|)).
// With mu = 0 (or p <= 0) the two rows span E's: the Hessian is E'E, the frictionless one.
// The Hessian is positive semidefinite; inside the cone both rows are zero. p = 0 is a kink
// (the cone closes), where the function is continuous and its slope along p jumps.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <utility>
#include <vector>

#include "pattern/solve/nonlinear_rows.h"
#include "pattern/solve/relax_model.h"

namespace pattern {

struct FrictionCone {
  double mu = 0.0;  // the friction coefficient of the fabric on the skin
  struct Node {
    int node = -1;  // into RelaxModel::nodes
    std::array<std::vector<std::pair<int, double>>, 2> balance;  // tangential traction, Pa per unit strain
    std::vector<std::pair<int, double>> pressure;  // Pa per unit strain; empty where the model is undefined
    double weight = 1.0;                           // the balance rows' weight times the cone's
  };
  std::vector<Node> nodes;  // one per node with balance rows
};

// The cone of every node of `model`, whose node_pressure_coeffs it needs (RelaxModelOptions::
// node_pressures) and whose pressure model must be the membrane (its balance rows in Pa).
// `weight` multiplies the balance rows' own. Throws Error(internal) otherwise, and
// Error(bad_usage) for a negative or non-finite mu or weight.
FrictionCone build_friction_cone(const RelaxModel& model, double mu, double weight = 1.0);

// Two rows per cone node, weighted.
NonlinearRows friction_rows(const FrictionCone& cone, const Eigen::VectorXd& eps, int bar_count, bool jacobian);

// Per cone node, the traction beyond what friction holds, (|tau| - mu max(p, 0))_+, Pa.
std::vector<double> friction_excess(const FrictionCone& cone, const Eigen::VectorXd& eps);

}  // namespace pattern
