#include "solve/restore_flatness.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "pattern/solve/bound_pivoting.h"
#include "pattern/solve/sparse_cholesky.h"

namespace pattern::relax_detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;

// The line search's merit: the sum of the squared violations of every flatness row.
double squared_violation(const RelaxModel& model, const Vec& e) {
  const RowEvaluation ev =
      evaluate_rows(model, e, RelaxVariables::strain, flatness_rows(InequalityRows::violated, false));
  double sum = 0;
  for (size_t i = 0; i < ev.kinds.size(); ++i) {
    const double v = flatness_row_violation(ev.kinds[i], ev.residual[static_cast<int>(i)]);
    sum += v * v;
  }
  return std::isfinite(sum) ? sum : std::numeric_limits<double>::infinity();
}

// The least change d of the strains that cancels the rows to first order and keeps them >= 0:
//   min 1/2 |d|^2  s.t.  G d = -c,  e + d >= 0,  d = 0 on `held` bars.
// With the bars of `on_bound` moved to zero (d_b = -e_b) and the others free, the free part is
// d_F = -G_F' y with (G_F G_F' + ridge) y = c + G d_B; a bar on the bound has the multiplier
// z_b = d_b + (G' y)_b, and is freed where it is negative (the rows would rather lengthen its
// strain). Block principal pivoting (pivot_bounds) exchanges bars until no free bar goes below
// zero and no bar on the bound would leave it. Measured on a sewn saddle stopped after 1 and 2
// iterations (docs/solver.md item 11): clipping the unconstrained step instead, and holding the
// clipped bars, put 456 and 412 bars on zero at the first step, left up to 152 developability
// rows without a free bar, and stalled 0.48 and 5.9e-3 rad from flat. Returns false where a solve
// failed or the deadline passed; `d` is then not a step.
bool least_change_step(const SpMat& g, const Vec& c, const Vec& e, const std::vector<std::uint8_t>& held,
                       double ridge, const Deadline& deadline, SparseCholesky& cholesky, Vec& d) {
  const int nb = static_cast<int>(e.size());
  const SpMat gt = g.transpose();
  std::vector<std::uint8_t> on_bound(static_cast<size_t>(nb), 0);
  for (int b = 0; b < nb; ++b) on_bound[static_cast<size_t>(b)] = !held[static_cast<size_t>(b)] && e[b] <= 0;
  Vec free_mask(nb);
  if (deadline.passed()) return false;
  const auto solve = [&](const std::vector<std::uint8_t>& bound, std::vector<int>& infeasible) {
    Vec moved = Vec::Zero(nb);
    for (int b = 0; b < nb; ++b) {
      const bool is_free = !held[static_cast<size_t>(b)] && !bound[static_cast<size_t>(b)];
      free_mask[b] = is_free ? 1.0 : 0.0;
      if (bound[static_cast<size_t>(b)]) moved[b] = -e[b];
    }
    const SpMat g_free = g * free_mask.asDiagonal();
    SpMat m = g_free * SpMat(g_free.transpose());
    for (int i = 0; i < m.rows(); ++i) m.coeffRef(i, i) += ridge;
    if (!cholesky.try_factorize(m)) return false;
    const Vec y = cholesky.solve(c + g * moved);
    const Vec gty = gt * y;
    if (!gty.allFinite()) return false;
    d = moved - free_mask.cwiseProduct(gty);
    for (int b = 0; b < nb; ++b) {
      if (held[static_cast<size_t>(b)]) continue;
      // A free bar counts as past zero only beyond rounding (as in relax_default.cpp).
      const bool wrong = bound[static_cast<size_t>(b)] ? d[b] + gty[b] < -1e-12 : e[b] + d[b] < -1e-12 * (1.0 + e[b]);
      if (wrong) infeasible.push_back(b);
    }
    return true;
  };
  // At most 20 solves, as the default iteration's QP; where pivoting has not settled by then,
  // the last solve's step is taken, clipped at zero. The deadline is asked between solves, as
  // in the default iteration's pivoting.
  BoundPivotingOptions pivoting_options;
  pivoting_options.max_solves = 20;
  pivoting_options.stop = [&] { return deadline.passed(); };
  const BoundPivotingResult pivoting = pivot_bounds(on_bound, solve, pivoting_options);
  return !pivoting.solve_failed && !pivoting.stopped;
}

}  // namespace

FlatnessRestoration restore_flatness(const RelaxModel& model, Eigen::VectorXd& eps,
                                     const FlatnessRestorationOptions& options) {
  const int nb = model.bar_count;
  const std::vector<std::uint8_t> held = held_bars(model);
  Vec e = eps;
  SparseCholesky cholesky;
  FlatnessRestoration out;
  for (;; ++out.steps) {
    const RowEvaluation ev =
        evaluate_rows(model, e, RelaxVariables::strain, flatness_rows(InequalityRows::violated, true));
    std::vector<int> rows;
    out.violation = 0;
    if (!ev.residual.allFinite()) return out;
    double merit = 0;
    for (size_t i = 0; i < ev.kinds.size(); ++i) {
      const double v = flatness_row_violation(ev.kinds[i], ev.residual[static_cast<int>(i)]);
      out.violation = std::max(out.violation, v);
      merit += v * v;
      if (ev.kinds[i] == RowKind::developability || v > 0) rows.push_back(static_cast<int>(i));
    }
    if (out.violation <= options.tolerance) {
      out.flat = true;
      eps = e;
      return out;
    }
    if (options.deadline.passed()) {
      out.time_limited = true;
      return out;
    }
    if (out.steps >= options.max_steps) return out;
    // G: the kept rows' gradients over the bars that may move.
    const SpMat jt = ev.jacobian.transpose();
    std::vector<Eigen::Triplet<double>> entries;
    Vec c(static_cast<int>(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r) {
      c[static_cast<int>(r)] = ev.residual[rows[r]];
      for (SpMat::InnerIterator it(jt, rows[r]); it; ++it)
        if (!held[static_cast<size_t>(it.row())]) entries.emplace_back(static_cast<int>(r), it.row(), it.value());
    }
    SpMat g(static_cast<int>(rows.size()), nb);
    g.setFromTriplets(entries.begin(), entries.end());
    double mean_diagonal = 0;  // of G G'
    for (int k = 0; k < g.outerSize(); ++k)
      for (SpMat::InnerIterator it(g, k); it; ++it) mean_diagonal += it.value() * it.value();
    mean_diagonal = rows.empty() ? 1.0 : mean_diagonal / static_cast<double>(rows.size());
    // A backtracking line search on the squared violation takes the step. Where no length of
    // it down to 1/1024 lowers that, the step is computed again with a larger ridge
    // (Levenberg-Marquardt damping: shorter, and towards steepest descent). The smallest ridge
    // only keeps G G' definite where a row has few free bars, or none on the bound. Measured on
    // the sewn saddle from every free bar at zero (0.85 rad from flat): pivoting did not settle
    // within its 20 solves, the clipped step raised the squared violation from 0.91 to 73 at
    // full length and did not lower it at any length, and a ridge of 1e-4 lowered it to 0.19;
    // four undamped steps then made it flat. Near flat the undamped step is taken whole.
    constexpr double dampings[] = {1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 1.0};
    Vec d, trial = e;
    bool decreased = false;
    for (const double damping : dampings) {
      if (!least_change_step(g, c, e, held, damping * mean_diagonal + 1e-300, options.deadline, cholesky, d) ||
          !d.allFinite()) {
        if (options.deadline.passed()) {
          out.time_limited = true;
          return out;
        }
        continue;  // a ridge too small to factorise: the next, larger one
      }
      for (double t = 1.0; t >= 0x1p-10 && !decreased; t *= 0.5) {
        for (int b = 0; b < nb; ++b)
          if (!held[static_cast<size_t>(b)]) trial[b] = std::max(0.0, e[b] + t * d[b]);
        decreased = squared_violation(model, trial) <= (1.0 - 1e-4 * t) * merit;
      }
      if (decreased) break;
    }
    if (!decreased) return out;
    e = trial;
  }
}

}  // namespace pattern::relax_detail
