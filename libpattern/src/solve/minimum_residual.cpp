#include "pattern/solve/minimum_residual.h"

#include <algorithm>
#include <cmath>

#include "solve/residual_stall.h"

namespace pattern {

namespace {

// Where MINRES ends short of rhs (a least-squares end or a stall), x - x0 lies in the Krylov
// space of A and the start residual r0, so x's part in A's null space is x0's plus a multiple
// of r0's null part, which is r's null part, and r is then nearly all null part. That
// multiple grows with the iterations (on a diagonal test system to 3.7 times the right-hand
// side's null part at a stall after 40 iterations, 4.5 at the least-squares end after 54,
// about 1e14 by 200), so take x's part along r away, x0's included (the shorter solution),
// where that raises the squared residual by at most 0.1 % (3e-8 and 3.3e-4 there; on a
// consistent system stopped by its stall over five decades it would have risen 3000-fold).
void take_away_null_part(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& apply,
                         const Eigen::VectorXd& rhs, Eigen::VectorXd& x, MinimumResidualResult& result) {
  const Eigen::VectorXd r = rhs - apply(x);
  const double rr = r.squaredNorm();
  if (!(rr > 0) || !std::isfinite(rr)) return;
  result.residual_norm2 = rr;
  const double along = x.dot(r) / rr;
  // Taking along * r from x adds along * A r to the residual.
  const Eigen::VectorXd moved = r + along * apply(r);
  const double moved2 = moved.squaredNorm();
  // Nor may it take a residual below the right-hand side's over it: the multipliers' solve
  // reads that as a failure (a review found rounding do so where rhs lies almost wholly
  // outside the range).
  if (!(moved2 <= rr * (1 + 1e-3)) || (rr <= result.rhs_norm2 && moved2 > result.rhs_norm2)) return;
  x -= along * r;
  result.residual_norm2 = moved2;
}

}  // namespace

// The Lanczos recurrence with Givens rotations of its tridiagonal, as in Paige and Saunders'
// MINRES without a preconditioner (their names: alfa, beta, gbar, dbar, epsln, phibar).
MinimumResidualResult minimum_residual(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& apply,
                                       const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                                       const MinimumResidualOptions& options) {
  using Vec = Eigen::VectorXd;
  MinimumResidualResult result;
  result.rhs_norm2 = rhs.squaredNorm();
  Vec r1 = rhs - apply(x);
  const double beta1 = r1.norm();
  result.residual_norm2 = beta1 * beta1;
  const double stop = std::max(options.absolute_tolerance, options.relative_tolerance * std::sqrt(result.rhs_norm2));
  if (!(beta1 > stop)) return result;
  Vec r2 = r1;
  Vec y = r1;
  const int n = static_cast<int>(rhs.size());
  Vec w = Vec::Zero(n), w1 = Vec::Zero(n), w2 = Vec::Zero(n);
  double beta = beta1, oldb = 0, dbar = 0, epsln = 0, phibar = beta1, tnorm2 = 0;
  double cs = -1, sn = 0;
  solve_detail::ResidualStall stall(options, result.rhs_norm2, beta1 * beta1);
  for (int k = 0; k < options.max_iterations; ++k) {
    const Vec v = y / beta;
    y = apply(v);
    if (k > 0) y -= (beta / oldb) * r1;
    const double alfa = v.dot(y);
    y -= (alfa / beta) * r2;
    r1 = r2;
    r2 = y;
    oldb = beta;
    beta = r2.norm();
    // |T|_F^2 of the tridiagonal: beta1 is the start residual's norm, not an entry of T (with
    // it, |A| would take the right-hand side's scale).
    tnorm2 += alfa * alfa + beta * beta + (k > 0 ? oldb * oldb : 0.0);
    // The last rotation applied to the tridiagonal's new column, then a new one that zeroes beta.
    const double oldeps = epsln;
    const double delta = cs * dbar + sn * alfa;
    const double gbar = sn * dbar - cs * alfa;
    epsln = sn * beta;
    dbar = -cs * beta;
    const double root = std::hypot(gbar, dbar);  // |A r| / |r| of the last iterate
    const double gamma = std::hypot(gbar, beta);
    if (!std::isfinite(gamma) || !std::isfinite(root)) break;
    const double anorm = std::sqrt(tnorm2);
    if (!(gamma > 0) || root <= options.least_squares_tolerance * anorm) {
      // The last iterate already solves the normal equations (gamma 0: T is singular and the
      // residual cannot fall further).
      result.least_squares = true;
      break;
    }
    cs = gbar / gamma;
    sn = beta / gamma;
    const double phi = cs * phibar;
    w1 = w2;
    w2 = w;
    w = (v - oldeps * w1 - delta * w2) / gamma;
    if (!w.allFinite() || !std::isfinite(phi)) break;
    x += phi * w;
    phibar *= sn;
    result.iterations = k + 1;
    result.residual_norm2 = phibar * phibar;
    if (phibar <= stop || !(beta > 0)) break;
    if (stall.stalled(k + 1, result.residual_norm2)) {
      result.stalled = true;
      break;
    }
  }
  if (result.least_squares || result.stalled) take_away_null_part(apply, rhs, x, result);
  return result;
}

}  // namespace pattern
