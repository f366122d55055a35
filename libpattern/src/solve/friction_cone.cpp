#include "pattern/solve/friction_cone.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pattern/error.h"

namespace pattern {
namespace {

struct NodeState {
  double tau0 = 0.0, tau1 = 0.0, tau = 0.0;  // the traction and its magnitude
  double capacity = 0.0;                     // mu max(p, 0)
};

NodeState state_at(const FrictionCone& cone, const FrictionCone::Node& n, const Eigen::VectorXd& eps) {
  NodeState s;
  s.tau0 = linear_value(n.balance[0], eps);
  s.tau1 = linear_value(n.balance[1], eps);
  s.tau = std::hypot(s.tau0, s.tau1);
  if (cone.mu > 0 && !n.pressure.empty()) {
    const double p = linear_value(n.pressure, eps);
    s.capacity = std::isfinite(p) ? cone.mu * std::max(0.0, p) : p;
  }
  return s;
}

}  // namespace

FrictionCone build_friction_cone(const RelaxModel& model, double mu, double weight) {
  if (!(mu >= 0) || !std::isfinite(mu))
    throw Error(ErrorCode::bad_usage, "friction coefficient " + std::to_string(mu) + " is not a non-negative number",
                "give the fabric's friction coefficient on skin, e.g. 0.4, or 0 for a frictionless balance");
  if (!(weight > 0) || !std::isfinite(weight))
    throw Error(ErrorCode::bad_usage, "friction weight " + std::to_string(weight) + " is not a positive number",
                "give a positive weight, e.g. 1");
  if (model.pressure_model != PressureModel::membrane)
    throw Error(ErrorCode::internal, "the friction cone needs the membrane model's balance rows (Pa)",
                "report this as a bug");
  const int nn = static_cast<int>(model.nodes.size());
  if (static_cast<int>(model.node_pressure_coeffs.size()) != nn || static_cast<int>(model.linear_rows.size()) < 2 * nn)
    throw Error(ErrorCode::internal, "the friction cone needs the model's node pressures", "report this as a bug");
  FrictionCone cone;
  cone.mu = mu;
  cone.nodes.reserve(nn);
  for (int i = 0; i < nn; ++i) {
    FrictionCone::Node n;
    n.node = i;
    for (int c = 0; c < 2; ++c) n.balance[c] = model.balance_row(i, c).coeffs;
    if (n.balance[0].empty() && n.balance[1].empty()) continue;
    n.weight = weight * model.balance_row(i, 0).weight;
    if (model.node_pressure_coeffs[i]) n.pressure = *model.node_pressure_coeffs[i];
    cone.nodes.push_back(std::move(n));
  }
  return cone;
}

NonlinearRows friction_rows(const FrictionCone& cone, const Eigen::VectorXd& eps, int bar_count, bool jacobian) {
  const int n = static_cast<int>(cone.nodes.size());
  NonlinearRows out;
  out.residual = Eigen::VectorXd::Zero(2 * n);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int k = 0; k < n; ++k) {
    const FrictionCone::Node& node = cone.nodes[k];
    const NodeState s = state_at(cone, node, eps);
    const double w = node.weight;
    // Row 0 is a0 E0 + a1 E1 + ap P, row 1 is b0 E0 + b1 E1; every node writes all their
    // entries, zeros too, so that the Hessian keeps one sparsity pattern from one iteration to
    // the next and its factorisation keeps its analysis.
    double a0 = 0, a1 = 0, ap = 0, b0 = 0, b1 = 0;
    if (!std::isfinite(s.tau) || !std::isfinite(s.capacity)) {
      // Not finite strains: a non-finite objective, which the line search refuses (inside the
      // cone it would read as 0).
      out.residual[2 * k] = std::numeric_limits<double>::quiet_NaN();
    } else if (s.capacity == 0) {
      // The frictionless rows: where the fabric does not press, nothing holds it but balance.
      out.residual[2 * k] = w * s.tau0;
      out.residual[2 * k + 1] = w * s.tau1;
      a0 = w;
      b1 = w;
    } else if (const double excess = s.tau - s.capacity; excess > 0) {
      // Outside the cone (tau > capacity > 0, so r is defined); inside it both rows are zero.
      const double r0 = s.tau0 / s.tau, r1 = s.tau1 / s.tau;
      out.residual[2 * k] = w * excess;
      a0 = w * r0;
      a1 = w * r1;
      ap = -w * cone.mu;
      const double wt = w * std::sqrt(excess / s.tau);
      b0 = -wt * r1;
      b1 = wt * r0;
    }
    if (!jacobian) continue;
    const auto add = [&](int row, const std::vector<std::pair<int, double>>& coeffs, double factor) {
      for (const auto& [b, c] : coeffs) triplets.emplace_back(row, b, factor * c);
    };
    add(2 * k, node.balance[0], a0);
    add(2 * k, node.balance[1], a1);
    add(2 * k, node.pressure, ap);
    add(2 * k + 1, node.balance[0], b0);
    add(2 * k + 1, node.balance[1], b1);
  }
  out.value = 0.5 * out.residual.squaredNorm();
  if (jacobian) {
    out.jacobian = Eigen::SparseMatrix<double>(2 * n, bar_count);
    out.jacobian.setFromTriplets(triplets.begin(), triplets.end());
  }
  return out;
}

std::vector<double> friction_excess(const FrictionCone& cone, const Eigen::VectorXd& eps) {
  std::vector<double> out;
  out.reserve(cone.nodes.size());
  for (const FrictionCone::Node& node : cone.nodes) {
    const NodeState s = state_at(cone, node, eps);
    out.push_back(std::max(0.0, s.tau - s.capacity));
  }
  return out;
}

}  // namespace pattern
