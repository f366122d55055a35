// Block principal pivoting on small dense QPs, min 1/2 x'Qx + c'x subject to x >= 0, whose
// answers are checked by the KKT conditions and against enumeration of every held set.
#include "pattern/solve/bound_pivoting.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace pattern {
namespace {

struct DenseQp {
  Eigen::MatrixXd q;
  Eigen::VectorXd c;
};

// The minimiser with the held set at zero, the free part from Q_FF x_F = -c_F.
Eigen::VectorXd solve_with_held(const DenseQp& qp, const std::vector<std::uint8_t>& held) {
  const int n = static_cast<int>(qp.c.size());
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (!held[static_cast<size_t>(i)]) free.push_back(i);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  if (free.empty()) return x;
  const int m = static_cast<int>(free.size());
  Eigen::MatrixXd qf(m, m);
  Eigen::VectorXd cf(m);
  for (int a = 0; a < m; ++a) {
    cf[a] = qp.c[free[a]];
    for (int b = 0; b < m; ++b) qf(a, b) = qp.q(free[a], free[b]);
  }
  const Eigen::VectorXd xf = qf.llt().solve(-cf);
  for (int a = 0; a < m; ++a) x[free[a]] = xf[a];
  return x;
}

constexpr double tol = 1e-10;

struct Solved {
  BoundPivotingResult result;
  Eigen::VectorXd x;
};

Solved pivot(const DenseQp& qp, const BoundPivotingOptions& options) {
  std::vector<std::uint8_t> held(static_cast<size_t>(qp.c.size()), 0);
  Solved out;
  out.result = pivot_bounds(
      held,
      [&](const std::vector<std::uint8_t>& on_bound, std::vector<int>& infeasible) {
        out.x = solve_with_held(qp, on_bound);
        const Eigen::VectorXd z = qp.q * out.x + qp.c;
        for (int i = 0; i < qp.c.size(); ++i)
          if (on_bound[static_cast<size_t>(i)] ? z[i] < -tol : out.x[i] < -tol) infeasible.push_back(i);
        return true;
      },
      options);
  return out;
}

void expect_kkt(const DenseQp& qp, const Eigen::VectorXd& x) {
  const Eigen::VectorXd z = qp.q * x + qp.c;
  for (int i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i], -tol) << i;
    EXPECT_GE(z[i], -tol) << i;
    EXPECT_LE(std::abs(x[i] * z[i]), 1e-9) << i;
  }
}

// The unique minimiser by trying every held set (n <= 10).
Eigen::VectorXd enumerate(const DenseQp& qp) {
  const int n = static_cast<int>(qp.c.size());
  for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
    std::vector<std::uint8_t> held(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) held[static_cast<size_t>(i)] = (mask >> i) & 1u;
    const Eigen::VectorXd x = solve_with_held(qp, held);
    const Eigen::VectorXd z = qp.q * x + qp.c;
    bool kkt = true;
    for (int i = 0; i < n && kkt; ++i) kkt = held[static_cast<size_t>(i)] ? z[i] >= -tol : x[i] >= -tol;
    if (kkt) return x;
  }
  ADD_FAILURE() << "no held set satisfies the KKT conditions";
  return Eigen::VectorXd::Zero(n);
}

// A QP (found by a search over random ones) on which exchanging every infeasible variable at
// once returns to an earlier held set forever.
DenseQp cycling_qp() {
  DenseQp qp;
  qp.q.resize(4, 4);
  qp.q << 1.6664107479363863, 1.1223525212772938, 1.8641610354314671, -2.0025703173483982,  //
      1.1223525212772938, 1.4102310743884385, 0.42000894798346833, -1.4639725502725787,     //
      1.8641610354314671, 0.42000894798346833, 7.4133102754463591, -5.0090624161641095,     //
      -2.0025703173483982, -1.4639725502725787, -5.0090624161641095, 4.4810687172779184;
  qp.c.resize(4);
  qp.c << -0.22761913198168041, -0.65967951120972301, -1.2662738469972412, 1.4113494323483349;
  return qp;
}

TEST(bound_pivoting, pure_block_exchange_cycles_where_the_backup_rule_reaches_the_minimiser) {
  const DenseQp qp = cycling_qp();
  BoundPivotingOptions pure;
  pure.block_trials = std::numeric_limits<int>::max();
  pure.max_solves = 60;
  const Solved cycling = pivot(qp, pure);
  EXPECT_FALSE(cycling.result.optimal) << "pure block exchange no longer cycles on this QP";
  EXPECT_EQ(cycling.result.solves, 60);

  const Solved solved = pivot(qp, {});
  ASSERT_TRUE(solved.result.optimal);
  EXPECT_GE(solved.result.single_pivots, 1);
  EXPECT_LE(solved.result.solves, 20);
  expect_kkt(qp, solved.x);
  EXPECT_LE((solved.x - enumerate(qp)).lpNorm<Eigen::Infinity>(), 1e-12);
}

// A fixed 64-bit LCG and Box-Muller, so that the problems are the same on every platform.
struct Normal {
  std::uint64_t state = 88172645463325252ull;
  double uniform() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(state >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  double operator()() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform()); }
};

TEST(bound_pivoting, reaches_the_enumerated_minimiser_of_two_thousand_random_positive_definite_qps) {
  Normal normal;
  int single_pivot_problems = 0;
  for (int t = 0; t < 2000; ++t) {
    const int n = 3 + t % 8;
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = normal();
    DenseQp qp{a * a.transpose() + 0.01 * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) qp.c[i] = normal();
    BoundPivotingOptions options;
    options.max_solves = 200;
    const Solved solved = pivot(qp, options);
    ASSERT_TRUE(solved.result.optimal) << "problem " << t << " after " << solved.result.solves << " solves";
    single_pivot_problems += solved.result.single_pivots > 0;
    EXPECT_LE((solved.x - enumerate(qp)).lpNorm<Eigen::Infinity>(), 1e-8) << "problem " << t;
  }
  // The backup rule was exercised, not just present.
  EXPECT_GT(single_pivot_problems, 0);
}

TEST(bound_pivoting, a_failed_solve_stops_pivoting_and_is_reported) {
  std::vector<std::uint8_t> held(3, 0);
  int calls = 0;
  const BoundPivotingResult r = pivot_bounds(held, [&](const std::vector<std::uint8_t>&, std::vector<int>&) {
    ++calls;
    return false;
  });
  EXPECT_TRUE(r.solve_failed);
  EXPECT_FALSE(r.optimal);
  EXPECT_EQ(calls, 1);
}

TEST(bound_pivoting, a_stop_request_ends_pivoting_before_the_next_solve_but_never_before_the_first) {
  // Every solve reports variable 0 infeasible, so only the stop request ends pivoting early.
  const auto always_infeasible = [](const std::vector<std::uint8_t>&, std::vector<int>& infeasible) {
    infeasible.push_back(0);
    return true;
  };
  for (int allowed : {0, 1, 3}) {
    std::vector<std::uint8_t> held(3, 0);
    int asked = 0;
    BoundPivotingOptions options;
    options.stop = [&] { return ++asked > allowed; };
    const BoundPivotingResult r = pivot_bounds(held, always_infeasible, options);
    EXPECT_TRUE(r.stopped) << allowed;
    EXPECT_FALSE(r.optimal);
    EXPECT_FALSE(r.solve_failed);
    EXPECT_EQ(r.solves, allowed + 1) << "the first solve is never refused";
  }
  std::vector<std::uint8_t> held(3, 0);
  const BoundPivotingResult r = pivot_bounds(held, always_infeasible);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.solves, BoundPivotingOptions{}.max_solves);
}

}  // namespace
}  // namespace pattern
