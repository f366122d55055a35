// Woodbury's identity for the dense rows: solves with M + U U' from solves with M alone.
#include "pattern/solve/low_rank_update.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

namespace pattern {
namespace {

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
  return m;
}

// Against a dense solve of M + U U', with U's columns large (the anchor weights are about 1e3),
// for k = 1 to 3.
TEST(low_rank_update, solves_with_the_matrix_plus_u_u_transposed) {
  const int n = 40;
  const Eigen::MatrixXd b = random_matrix(n, n, 1);
  const Eigen::MatrixXd m = b * b.transpose() + Eigen::MatrixXd::Identity(n, n);
  const Eigen::LLT<Eigen::MatrixXd> m_solve(m);
  for (int k = 1; k <= 3; ++k) {
    const Eigen::MatrixXd u = 1e3 * random_matrix(n, k, 10 + k);
    LowRankUpdate update;
    ASSERT_TRUE(update.prepare(u, [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(m_solve.solve(v)); }));
    const Eigen::VectorXd rhs = random_matrix(n, 1, 20 + k).col(0);
    const Eigen::VectorXd x = update.correct(m_solve.solve(rhs));
    const Eigen::VectorXd expected = (m + u * u.transpose()).ldlt().solve(rhs);
    EXPECT_LE((x - expected).norm(), 1e-9 * expected.norm()) << "k = " << k;
    EXPECT_LE(((m + u * u.transpose()) * x - rhs).norm(), 1e-8 * rhs.norm()) << "k = " << k;
  }
}

// With no columns it changes nothing, bit for bit: scenes without pressure regions solve as before.
TEST(low_rank_update, without_columns_it_returns_the_solve_unchanged) {
  LowRankUpdate update;
  EXPECT_TRUE(update.empty());
  const Eigen::VectorXd y = random_matrix(7, 1, 3).col(0);
  EXPECT_EQ(update.correct(y), y);
}

// A capacitance that is not finite (a column of infinities) is refused, not used.
TEST(low_rank_update, a_capacitance_that_is_not_finite_is_refused) {
  Eigen::MatrixXd u = Eigen::MatrixXd::Ones(5, 1);
  u(2, 0) = std::numeric_limits<double>::infinity();
  LowRankUpdate update;
  EXPECT_FALSE(update.prepare(u, [](const Eigen::VectorXd& v) { return v; }));
}

}  // namespace
}  // namespace pattern
