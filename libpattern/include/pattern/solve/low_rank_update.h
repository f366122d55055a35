// Solves with M + U U' given solves with M, by Woodbury's identity:
//   (M + U U')^-1 b = y - Z (I + U' Z)^-1 U' y,  y = M^-1 b,  Z = M^-1 U.
// A pressure region's mean row has a coefficient on every bar of its region; in the normal
// equations its outer product is a dense block, which a sparse Cholesky factorises at dense
// cost (the graduated liner: 475 s for 74 iterations, against 18.9 s so). The sparse rows are
// factorised, and each dense row costs one more solve per factorisation.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace pattern {

class LowRankUpdate {
 public:
  bool empty() const { return u_.cols() == 0; }

  // `u` (#n by k) for the matrix that `solve` (b -> M^-1 b) solves with. False where the k by k
  // capacitance I + U' M^-1 U cannot be factorised or is not finite (M + U U' then is not
  // positive definite to working precision, as M is): the caller treats it as M refused.
  template <class Solve>
  bool prepare(const Eigen::MatrixXd& u, Solve&& solve) {
    u_ = u;
    z_.resize(u.rows(), u.cols());
    for (int j = 0; j < u.cols(); ++j) z_.col(j) = solve(Eigen::VectorXd(u.col(j)));
    const Eigen::MatrixXd c = Eigen::MatrixXd::Identity(u.cols(), u.cols()) + u_.transpose() * z_;
    if (!c.allFinite()) return false;
    capacitance_.compute(c);
    return capacitance_.info() == Eigen::Success && capacitance_.isPositive();
  }

  // (M + U U')^-1 b from y = M^-1 b.
  Eigen::VectorXd correct(Eigen::VectorXd y) const {
    if (!empty()) y -= z_ * capacitance_.solve(u_.transpose() * y);
    return y;
  }

 private:
  Eigen::MatrixXd u_, z_;
  Eigen::LDLT<Eigen::MatrixXd> capacitance_;
};

}  // namespace pattern
