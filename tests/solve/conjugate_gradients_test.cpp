#include "pattern/solve/conjugate_gradients.h"

#include <gtest/gtest.h>

#include <cmath>
#include "support/diagonal_operator.h"
#include "support/random_vector.h"

namespace pattern {
namespace {

using Vec = Eigen::VectorXd;
using testing::diagonal_operator;
using testing::log_spread_diagonal;
using testing::random_vector;

TEST(conjugate_gradients, a_well_conditioned_system_converges_to_its_tolerance) {
  const int n = 200;
  Vec d(n);
  for (int i = 0; i < n; ++i) d[i] = 1.0 + 9.0 * i / (n - 1);  // condition number 10
  const Vec rhs = random_vector(n, 1);
  Vec x = Vec::Zero(n);
  const ConjugateGradientResult r = conjugate_gradients(diagonal_operator(d), rhs, x);
  EXPECT_FALSE(r.stalled);
  EXPECT_LE(r.residual_norm2, 1e-26 * r.rhs_norm2);
  EXPECT_LT(r.iterations, 60);
  EXPECT_LE((d.cwiseProduct(x) - rhs).norm(), 1e-11 * rhs.norm());
}

// An inconsistent system: A is singular and rhs has a part outside its range (its last 20
// entries, where A is 0), so no x brings the residual under that part. The multipliers'
// solve meets this where the working set's rows depend on the free bars.
TEST(conjugate_gradients, an_inconsistent_system_stops_at_its_stall_not_at_the_cap) {
  const int n = 200;
  Vec d = Vec::Zero(n);
  for (int i = 0; i < n - 20; ++i) d[i] = 1.0 + 99.0 * i / (n - 21);
  const Vec rhs = random_vector(n, 2);
  const double outside = rhs.tail(20).squaredNorm() / rhs.squaredNorm();
  ASSERT_GT(outside, 1e-2);
  Vec x = Vec::Zero(n);
  const ConjugateGradientResult r = conjugate_gradients(diagonal_operator(d), rhs, x);
  EXPECT_TRUE(r.stalled);
  EXPECT_LT(r.iterations, 200);
  EXPECT_GE(r.iterations, 2 * ConjugateGradientOptions{}.stall_window);  // it looks from its second window on
  EXPECT_GE(r.residual_norm2, outside * r.rhs_norm2 * (1 - 1e-9));
  // Without the rule it runs to the cap, and gets no closer.
  Vec y = Vec::Zero(n);
  ConjugateGradientOptions no_stall;
  no_stall.stall_window = 0;
  const ConjugateGradientResult full = conjugate_gradients(diagonal_operator(d), rhs, y, no_stall);
  EXPECT_FALSE(full.stalled);
  EXPECT_EQ(full.iterations, 200);
  EXPECT_GE(full.residual_norm2, outside * full.rhs_norm2 * (1 - 1e-9));
}

// A consistent system that CG converges on slowly (300 eigenvalues from 1e-3 to 1, spread
// logarithmically; 200 iterations to 1e-12) is not taken for a stalled one. The rule has a
// limit: with eigenvalues from 1e-4 the residual falls unevenly (4.98, 2.10, 0.89, 0.26, 0.21
// times the right-hand side's at 20 to 100 iterations), and the window of 20 stops it at 100
// where it would reach 8.8e-4 at 200. A window of 30 did not, but on the liner scene it made
// the solve miss convergence in 500 iterations (docs/solver.md item 26), so 20 stays.
TEST(conjugate_gradients, a_slowly_converging_consistent_system_is_not_stopped_as_stalled) {
  const Vec d = log_spread_diagonal(300, 3.0);
  const Vec rhs = random_vector(300, 3);
  Vec x = Vec::Zero(300);
  const ConjugateGradientResult r = conjugate_gradients(diagonal_operator(d), rhs, x);
  EXPECT_FALSE(r.stalled) << r.iterations << " iterations, |r|^2 / |rhs|^2 " << r.residual_norm2 / r.rhs_norm2;
  EXPECT_GT(r.iterations, 100);
  EXPECT_LT(r.residual_norm2, 1e-10 * r.rhs_norm2);
}

// The limit above, kept as a test so that a change of the rule sees it: a consistent system
// with eigenvalues from 1e-4 is stopped as stalled at 100 iterations.
TEST(conjugate_gradients, a_consistent_system_with_a_condition_number_of_1e4_is_stopped_early) {
  const Vec d = log_spread_diagonal(300, 4.0);
  const Vec rhs = random_vector(300, 3);
  Vec x = Vec::Zero(300);
  const ConjugateGradientResult r = conjugate_gradients(diagonal_operator(d), rhs, x);
  EXPECT_TRUE(r.stalled);
  EXPECT_EQ(r.iterations, 100);
  EXPECT_GT(r.residual_norm2, 0.1 * r.rhs_norm2);
}

// Default mode passes its own start residual (its rounding, not rhs - apply(x)'s): the one
// given is the one iterated. A start residual of rhs + delta - A x solves A x = rhs + delta.
TEST(conjugate_gradients, a_given_start_residual_is_the_one_iterated) {
  const int n = 50;
  Vec d(n);
  for (int i = 0; i < n; ++i) d[i] = 1.0 + i;
  const Vec rhs = random_vector(n, 4), delta = 0.1 * random_vector(n, 6);
  Vec x = random_vector(n, 5), y = x;
  const Vec start = rhs + delta - d.cwiseProduct(x);
  const ConjugateGradientResult a = conjugate_gradients(diagonal_operator(d), rhs, x);
  const ConjugateGradientResult b = conjugate_gradients(diagonal_operator(d), rhs, y, {}, &start);
  EXPECT_FALSE(a.stalled);
  EXPECT_FALSE(b.stalled);
  EXPECT_LE((d.cwiseProduct(x) - rhs).norm(), 1e-11 * rhs.norm());
  EXPECT_LE((d.cwiseProduct(y) - rhs - delta).norm(), 1e-11 * rhs.norm());
  EXPECT_GT((d.cwiseProduct(y) - rhs).norm(), 0.5 * delta.norm());
}

}  // namespace
}  // namespace pattern
