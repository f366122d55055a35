// A reproducible random vector for the tests: `n` values drawn uniformly from [lo, hi) (by
// default [-1, 1)) by a
// Mersenne twister seeded with `seed`.
#pragma once

#include <Eigen/Core>
#include <random>

namespace pattern::testing {

inline Eigen::VectorXd random_vector(int n, unsigned seed, double lo = -1.0, double hi = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

}  // namespace pattern::testing
