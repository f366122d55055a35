// The symmetric positive definite sparse solves of the flattening (normal equations, Gauss-
// Newton matrices), through the project's one sparse Cholesky class (solve/sparse_cholesky.h:
// CHOLMOD supernodal with AMD ordering, Eigen's SimplicialLDLT as fallback), which analyses a
// pattern once and refactorises while it stays the same. Private to src/flatten. Matrices are
// read from their lower triangle.
#pragma once

#include <Eigen/SparseCore>
#include <string>

#include "pattern/error.h"
#include "pattern/solve/sparse_cholesky.h"

namespace pattern::flatten_detail {

using SparseMatrix = Eigen::SparseMatrix<double>;

class SpdSolver {
 public:
  // False when the matrix is not positive definite for any backend (a singular system).
  bool factorize(const SparseMatrix& a, const std::string& what = "flattening normal equations") {
    try {
      cholesky_.factorize(a, what);
      return true;
    } catch (const Error& e) {
      if (e.code() != ErrorCode::solver_failed) throw;
      return false;
    }
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return cholesky_.solve(b); }
  std::string backend_name() const { return cholesky_.backend_name(); }

 private:
  SparseCholesky cholesky_;
};

}  // namespace pattern::flatten_detail
