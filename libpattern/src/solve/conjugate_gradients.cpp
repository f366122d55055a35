#include "pattern/solve/conjugate_gradients.h"

#include <algorithm>
#include <cmath>

#include "solve/residual_stall.h"

namespace pattern {

ConjugateGradientResult conjugate_gradients(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& apply,
                                            const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                                            const ConjugateGradientOptions& options,
                                            const Eigen::VectorXd* start_residual) {
  ConjugateGradientResult result;
  result.rhs_norm2 = rhs.squaredNorm();
  Eigen::VectorXd res = start_residual ? *start_residual : Eigen::VectorXd(rhs - apply(x));
  Eigen::VectorXd dir = res;
  double rr = res.squaredNorm();
  const double stop = std::max(options.absolute_tolerance2, options.relative_tolerance2 * result.rhs_norm2);
  solve_detail::ResidualStall stall(options, result.rhs_norm2, rr);
  for (int k = 0; k < options.max_iterations && rr > stop; ++k) {
    const Eigen::VectorXd ad = apply(dir);
    const double denom = dir.dot(ad);
    if (!(denom > 0)) break;
    const double step = rr / denom;
    if (!std::isfinite(step)) break;
    result.iterations = k + 1;
    x += step * dir;
    res -= step * ad;
    const double rr_new = res.squaredNorm();
    dir = res + (rr_new / rr) * dir;
    rr = rr_new;
    if (stall.stalled(k + 1, rr)) {
      result.stalled = true;
      break;
    }
  }
  result.residual_norm2 = rr;
  return result;
}

}  // namespace pattern
