#include "pattern/solve/minimum_residual.h"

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

// A diagonal system that is 0 on its last `null` entries, 1 to 100 on the others, and a
// right-hand side with a part there: no x brings the residual under that part.
struct Inconsistent {
  int n = 200, null = 20;
  Vec d, rhs;
  Inconsistent() : d(Vec::Zero(200)), rhs(random_vector(200, 2)) {
    for (int i = 0; i < n - null; ++i) d[i] = 1.0 + 99.0 * i / (n - null - 1);
  }
  double least_residual2() const { return rhs.tail(null).squaredNorm(); }
  Vec least_squares() const { return rhs.head(n - null).cwiseQuotient(d.head(n - null)); }
};

// 300 eigenvalues spread over `decades`, solved from 0 with the default options.
struct LogSpread {
  Vec d, rhs, x;
  MinimumResidualResult result;
  explicit LogSpread(double decades)
      : d(log_spread_diagonal(300, decades)), rhs(random_vector(300, 3)), x(Vec::Zero(300)),
        result(minimum_residual(diagonal_operator(d), rhs, x)) {}
};

TEST(minimum_residual, a_well_conditioned_system_converges_to_its_tolerance) {
  const int n = 200;
  Vec d(n);
  for (int i = 0; i < n; ++i) d[i] = 1.0 + 9.0 * i / (n - 1);  // condition number 10
  const Vec rhs = random_vector(n, 1);
  Vec x = Vec::Zero(n);
  const MinimumResidualResult r = minimum_residual(diagonal_operator(d), rhs, x);
  EXPECT_FALSE(r.least_squares);
  EXPECT_FALSE(r.stalled);
  EXPECT_LE(r.residual_norm2, 1e-26 * r.rhs_norm2);
  EXPECT_LT(r.iterations, 60);
  EXPECT_LE((d.cwiseProduct(x) - rhs).norm(), 1e-11 * rhs.norm());
}

// Without the stall rule, MINRES ends at the least-squares solution nearest 0 by the
// normal-equations test, well before the cap (conjugate gradients ran on to it, no closer).
// Here: 54 iterations, the residual 3e-8 over the least-squares one, the range part within
// 1.7e-5 of the solution's. Without taking x's part along the residual away, x's part in the
// null space had grown to 4.5 times the right-hand side's there (about 1e14 by the cap).
TEST(minimum_residual, an_inconsistent_system_ends_at_its_least_squares_solution) {
  const Inconsistent sys;
  MinimumResidualOptions no_stall;
  no_stall.stall_window = 0;
  Vec x = Vec::Zero(sys.n);
  const MinimumResidualResult r = minimum_residual(diagonal_operator(sys.d), sys.rhs, x, no_stall);
  EXPECT_TRUE(r.least_squares);
  EXPECT_FALSE(r.stalled);
  EXPECT_LT(r.iterations, 100);
  const Vec residual = sys.rhs - sys.d.cwiseProduct(x);
  EXPECT_GE(residual.squaredNorm(), sys.least_residual2() * (1 - 1e-12));
  EXPECT_LE(residual.squaredNorm(), sys.least_residual2() * (1 + 1e-6));
  EXPECT_NEAR(r.residual_norm2, residual.squaredNorm(), 1e-12 * sys.least_residual2());
  EXPECT_LE((x.head(sys.n - sys.null) - sys.least_squares()).norm(), 1e-4 * sys.least_squares().norm());
  EXPECT_LE(x.tail(sys.null).norm(), 1e-6 * sys.rhs.tail(sys.null).norm());
}

// With it (the default), the same system stops at its plateau sooner: 40 iterations, the
// residual 3.3e-4 over the least-squares one (nearly all of it the cost of taking x's
// null-space part away).
TEST(minimum_residual, an_inconsistent_system_stops_at_its_stall_near_its_least_squares_residual) {
  const Inconsistent sys;
  Vec x = Vec::Zero(sys.n);
  const MinimumResidualResult r = minimum_residual(diagonal_operator(sys.d), sys.rhs, x);
  EXPECT_TRUE(r.stalled);
  EXPECT_EQ(r.iterations, 2 * MinimumResidualOptions{}.stall_window);
  const Vec residual = sys.rhs - sys.d.cwiseProduct(x);
  EXPECT_NEAR(r.residual_norm2, residual.squaredNorm(), 1e-12 * sys.least_residual2());
  EXPECT_LE(residual.squaredNorm(), sys.least_residual2() * (1 + 1e-3));
  EXPECT_LE(x.tail(sys.null).norm(), 1e-6 * sys.rhs.tail(sys.null).norm());
}

// The consistent system whose uneven fall stopped conjugate gradients' stall rule at 100
// iterations with 0.21 of the right-hand side left (eigenvalues over four decades) is not
// stopped: MINRES's residual falls monotonically, to 3.3e-5 of it at the cap.
TEST(minimum_residual, a_consistent_system_over_four_decades_is_not_stopped_as_stalled) {
  const LogSpread sys(4.0);
  const MinimumResidualResult& r = sys.result;
  EXPECT_FALSE(r.least_squares);
  EXPECT_FALSE(r.stalled);
  EXPECT_EQ(r.iterations, 200);
  EXPECT_LT(r.residual_norm2, 1e-4 * r.rhs_norm2);
}

// The rule's limit, kept in view: over five decades the residual sits at 0.23 of the right-hand
// side's from the 20th to the 40th iteration, and the rule stops it there. Taking x's part
// along that residual away would raise it 3000-fold, so x is left as MINRES ended.
TEST(minimum_residual, a_consistent_system_over_five_decades_is_stopped_early_and_left_alone) {
  const LogSpread sys(5.0);
  const MinimumResidualResult& r = sys.result;
  EXPECT_TRUE(r.stalled);
  EXPECT_EQ(r.iterations, 40);
  const double true_residual2 = (sys.rhs - sys.d.cwiseProduct(sys.x)).squaredNorm();
  EXPECT_NEAR(r.residual_norm2, true_residual2, 1e-9 * r.rhs_norm2);
  EXPECT_LT(true_residual2, 0.3 * r.rhs_norm2);
}

// From 0, the residual ends no larger than the right-hand side, even where that lies almost
// wholly outside the range: there the null-space step, which may raise the squared residual by
// 0.1 %, would otherwise take it over by rounding (24 of these 402 systems crossed before the
// step was kept from it), and default mode's multipliers' solve reads an end over it as a
// failure.
TEST(minimum_residual, from_zero_the_residual_ends_no_larger_than_the_right_hand_side) {
  const int n = 100, null = 50;
  Vec d = Vec::Zero(n);
  for (int i = 0; i < n - null; ++i) d[i] = 1.0 + 99.0 * i / (n - null - 1);
  int cases = 0;
  for (unsigned seed = 1; seed <= 67; ++seed)
    for (const double range_part : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
      Vec rhs = random_vector(n, seed);
      rhs.head(n - null) *= range_part;
      Vec x = Vec::Zero(n);
      const MinimumResidualResult r = minimum_residual(diagonal_operator(d), rhs, x);
      EXPECT_LE(r.residual_norm2, r.rhs_norm2) << "seed " << seed << ", range part " << range_part;
      EXPECT_NEAR(r.residual_norm2, (rhs - d.cwiseProduct(x)).squaredNorm(), 1e-12 * r.rhs_norm2);
      ++cases;
    }
  EXPECT_EQ(cases, 402);
}

// From a start x, each iterate's residual is no larger than the last one's: a warm start can
// only be improved on.
TEST(minimum_residual, the_residual_never_grows) {
  const Vec d = log_spread_diagonal(100, 3.0);
  const Vec rhs = random_vector(100, 4);
  const Vec start = 5 * random_vector(100, 5);
  double last = (rhs - d.cwiseProduct(start)).squaredNorm();
  for (int k = 1; k <= 60; ++k) {
    Vec x = start;
    MinimumResidualOptions o;
    o.max_iterations = k;
    const MinimumResidualResult r = minimum_residual(diagonal_operator(d), rhs, x, o);
    const double now = (rhs - d.cwiseProduct(x)).squaredNorm();
    EXPECT_LE(now, last * (1 + 1e-12)) << k << " iterations";
    EXPECT_NEAR(r.residual_norm2, now, 1e-9 * last) << k << " iterations";
    last = now;
  }
}

// Nothing to solve: a start that already solves the system is left as it is, in no iteration.
TEST(minimum_residual, a_start_that_solves_the_system_is_left_alone) {
  const Vec d = log_spread_diagonal(10, 1.0);
  const Vec start = random_vector(10, 7);
  const Vec rhs = d.cwiseProduct(start);
  Vec x = start;
  const MinimumResidualResult r = minimum_residual(diagonal_operator(d), rhs, x);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(x, start);
}

}  // namespace
}  // namespace pattern
