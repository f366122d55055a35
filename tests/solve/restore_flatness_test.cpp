// Default mode's last resort for flatness (restore_flatness in src/solve), reached through
// relax_lengths: a solve stopped before it is flat, on pieces sewn all round whose conformal
// flattening would lengthen bars, must still end exactly flat and tensile, with the sewn and
// strain-anchored bars as they were, unless the time limit has run out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pattern/solve/relax.h"
#include "pattern/solve/relax_model.h"
#include "solve/solve_fixtures.h"

namespace pattern {
namespace {

using pattern::testing::sewn_saddle_with_strain_anchor;

bool warns(const RelaxResult& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// The result's strains as one vector over the model's bars.
Eigen::VectorXd strains_of(const RelaxModel& model, const RelaxResult& r) {
  Eigen::VectorXd eps(model.bar_count);
  for (size_t p = 0; p < r.pieces.size(); ++p)
    for (size_t e = 0; e < r.pieces[p].strains.size(); ++e)
      eps[model.bar_offset[p] + static_cast<int>(e)] = r.pieces[p].strains[e];
  return eps;
}

// The largest violation over every flatness row, as relax_lengths measures it: |defect| at
// interior vertices, the excess over 2 pi of boundary angle sums, the shortfall of triangle
// inequalities. E_theta_max alone would miss the last two.
double largest_flatness_violation(const RelaxModel& model, const Eigen::VectorXd& eps) {
  const RowEvaluation ev = evaluate_rows(model, eps, RelaxVariables::strain, flatness_rows(InequalityRows::all, false));
  double worst = 0;
  for (size_t i = 0; i < ev.kinds.size(); ++i) {
    const double r = ev.residual[static_cast<int>(i)];
    if (ev.kinds[i] == RowKind::developability) worst = std::max(worst, std::abs(r));
    if (ev.kinds[i] == RowKind::boundary_angle) worst = std::max(worst, r);
    if (ev.kinds[i] == RowKind::triangle) worst = std::max(worst, -r);
  }
  return worst;
}

// Every strain >= 0 exactly, every sewn bar at 0 and every strain-anchored bar at its target,
// bit for bit: the restoration holds them.
void expect_tensile_with_held_bars_kept(const RelaxModel& model, const Eigen::VectorXd& eps) {
  for (int b = 0; b < model.bar_count; ++b) {
    EXPECT_GE(eps[b], 0.0) << "bar " << b;
    if (model.sewn[b]) EXPECT_EQ(eps[b], 0.0) << "sewn bar " << b;
  }
  int anchored = 0;
  for (const auto& row : model.linear_rows)
    if (row.kind == RowKind::strain_anchor) {
      EXPECT_EQ(eps[row.coeffs[0].first], row.target) << "strain-anchored bar " << row.coeffs[0].first;
      ++anchored;
    }
  EXPECT_GT(anchored, 0);
}

RelaxResult stopped_after(const Garment& g, int iterations) {
  RelaxOptions o;
  o.max_iterations = iterations;
  return relax_lengths(g, o);
}

// Stopped after one iteration 0.12 rad from flat, with 301 of its 1006 free bars at zero.
// Before, each step clipped the unconstrained least change at zero and held the clipped bars:
// the first step put 456 bars there, left developability rows without a free bar, and the
// steps stalled 0.48 rad from flat (the lengths were left as they were, with a warning).
TEST(restore_flatness, sewn_saddle_stopped_after_one_iteration_is_made_flat) {
  const Garment g = sewn_saddle_with_strain_anchor();
  const RelaxModel model = build_relax_model(g, {});
  const RelaxResult r = stopped_after(g, 1);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.projected_flat) << "the conformal flattening cannot keep this saddle in tension";
  EXPECT_TRUE(r.restored_flat);
  EXPECT_TRUE(warns(r, "Gauss-Newton steps on flatness alone made them flat"));
  const Eigen::VectorXd eps = strains_of(model, r);
  EXPECT_LE(largest_flatness_violation(model, eps), 1e-11);
  expect_tensile_with_held_bars_kept(model, eps);
}

// Stopped after two iterations 8.1e-3 rad from flat (the old steps stalled there too, at 5.9e-3).
TEST(restore_flatness, sewn_saddle_stopped_after_two_iterations_is_made_flat) {
  const Garment g = sewn_saddle_with_strain_anchor();
  const RelaxModel model = build_relax_model(g, {});
  const RelaxResult r = stopped_after(g, 2);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.restored_flat);
  const Eigen::VectorXd eps = strains_of(model, r);
  EXPECT_LE(largest_flatness_violation(model, eps), 1e-11);
  expect_tensile_with_held_bars_kept(model, eps);
}

// Its bound pivoting, line search and damping decide by comparisons of computed values only, so
// a restored pattern can be cut again the same.
TEST(restore_flatness, restored_lengths_are_bit_identical_run_to_run) {
  const Garment g = sewn_saddle_with_strain_anchor();
  const RelaxResult first = stopped_after(g, 1);
  const RelaxResult second = stopped_after(g, 1);
  ASSERT_TRUE(first.restored_flat);
  ASSERT_TRUE(second.restored_flat);
  for (size_t p = 0; p < first.pieces.size(); ++p) EXPECT_EQ(first.pieces[p].strains, second.pieces[p].strains);
}

// A time limit that has passed stops the solve before its first iteration, at its start (no
// pressure anchor: every free bar at zero strain, 0.85 rad from flat). The restoration would
// make that flat in 5 steps; it must not start, so that the user's time limit holds, and must
// leave the strains as they were, say so and report them not flat.
TEST(restore_flatness, a_time_limit_that_has_passed_leaves_the_strains_as_the_solve_left_them) {
  const Garment g = sewn_saddle_with_strain_anchor();
  const RelaxModel model = build_relax_model(g, {});
  RelaxOptions o;
  o.max_seconds = 1e-9;
  const RelaxResult r = relax_lengths(g, o);
  EXPECT_TRUE(r.time_limited);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_FALSE(r.projected_flat);
  EXPECT_FALSE(r.restored_flat);
  EXPECT_TRUE(warns(r, "Gauss-Newton on flatness alone was stopped by the time limit"));
  const Eigen::VectorXd eps = strains_of(model, r);
  EXPECT_GT(largest_flatness_violation(model, eps), 0.1);
  expect_tensile_with_held_bars_kept(model, eps);
  std::vector<std::uint8_t> anchored(static_cast<size_t>(model.bar_count), 0);
  for (const auto& row : model.linear_rows)
    if (row.kind == RowKind::strain_anchor) anchored[static_cast<size_t>(row.coeffs[0].first)] = 1;
  for (int b = 0; b < model.bar_count; ++b)
    if (!anchored[static_cast<size_t>(b)]) EXPECT_EQ(eps[b], 0.0) << "bar " << b << " moved from the start";
}

}  // namespace
}  // namespace pattern
