// Diagonal test operators for the iterative solvers' tests: their eigenvalues are the diagonal.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>

namespace pattern::testing {

inline std::function<Eigen::VectorXd(const Eigen::VectorXd&)> diagonal_operator(const Eigen::VectorXd& diagonal) {
  return [diagonal](const Eigen::VectorXd& v) { return Eigen::VectorXd(diagonal.cwiseProduct(v)); };
}

// `n` eigenvalues from 10^-decades to 1, spread logarithmically.
inline Eigen::VectorXd log_spread_diagonal(int n, double decades) {
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = std::pow(10.0, -decades + decades * i / (n - 1));
  return d;
}

}  // namespace pattern::testing
