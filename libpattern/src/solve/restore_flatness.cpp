#include "solve/restore_flatness.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "pattern/solve/sparse_cholesky.h"
#include "solve/relax_common.h"

namespace pattern::relax_detail {

FlatnessRestoration restore_flatness(const RelaxModel& model, Eigen::VectorXd& eps, double tolerance, int max_steps) {
  using SpMat = Eigen::SparseMatrix<double>;
  const int nb = model.bar_count;
  std::vector<std::uint8_t> held(static_cast<size_t>(nb), 0);
  for (int b = 0; b < nb; ++b) held[static_cast<size_t>(b)] = model.sewn[b];
  for (const auto& row : model.linear_rows)
    if (row.kind == RowKind::strain_anchor) held[static_cast<size_t>(row.coeffs[0].first)] = 1;
  Eigen::VectorXd e = eps;
  SparseCholesky cholesky;
  FlatnessRestoration out;
  for (;; ++out.steps) {
    const RowEvaluation ev =
        evaluate_rows(model, e, RelaxVariables::strain, flatness_rows(InequalityRows::violated, true));
    std::vector<int> rows;
    out.violation = 0;
    if (!ev.residual.allFinite()) return out;
    for (size_t i = 0; i < ev.kinds.size(); ++i) {
      const double v = flatness_row_violation(ev.kinds[i], ev.residual[static_cast<int>(i)]);
      out.violation = std::max(out.violation, v);
      if (ev.kinds[i] == RowKind::developability || v > 0) rows.push_back(static_cast<int>(i));
    }
    if (out.violation <= tolerance) {
      out.flat = true;
      eps = e;
      return out;
    }
    if (out.steps >= max_steps) return out;
    // G: the kept rows' gradients over the free bars.
    const SpMat jt = ev.jacobian.transpose();
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd c(static_cast<int>(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r) {
      c[static_cast<int>(r)] = ev.residual[rows[r]];
      for (SpMat::InnerIterator it(jt, rows[r]); it; ++it)
        if (!held[static_cast<size_t>(it.row())]) entries.emplace_back(static_cast<int>(r), it.row(), it.value());
    }
    SpMat g(static_cast<int>(rows.size()), nb);
    g.setFromTriplets(entries.begin(), entries.end());
    // The least-change step d = -G' (G G')^-1 c, with a ridge of 1e-12 of the mean diagonal
    // for rows whose free bars are few.
    SpMat ggt = g * SpMat(g.transpose());
    double mean_diag = 0;
    for (int i = 0; i < ggt.rows(); ++i) mean_diag += ggt.coeff(i, i);
    mean_diag = ggt.rows() ? mean_diag / ggt.rows() : 1.0;
    for (int i = 0; i < ggt.rows(); ++i) ggt.coeffRef(i, i) += 1e-12 * mean_diag + 1e-300;
    if (!cholesky.try_factorize(ggt)) return out;
    const Eigen::VectorXd d = -(SpMat(g.transpose()) * cholesky.solve(c));
    if (!d.allFinite()) return out;
    for (int b = 0; b < nb; ++b) {
      if (held[static_cast<size_t>(b)]) continue;
      e[b] += d[b];
      if (e[b] <= 0) {
        e[b] = 0;
        held[static_cast<size_t>(b)] = 1;
      }
    }
  }
}

}  // namespace pattern::relax_detail
