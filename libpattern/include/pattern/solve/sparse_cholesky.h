// One small class for the sparse symmetric positive definite solves of the solver: CHOLMOD
// (supernodal; AMD ordering, or METIS where it gives a smaller factor on larger systems) when
// it is available and works, Eigen's SimplicialLDLT otherwise.
// The symbolic analysis is done once per sparsity pattern and reused by every factorisation
// with the same pattern. It says which backend ran.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>

namespace pattern {

enum class CholeskyBackend {
  automatic,  // CHOLMOD, falling back to Eigen's SimplicialLDLT if CHOLMOD fails
  cholmod,    // CHOLMOD only
  eigen,      // Eigen's SimplicialLDLT only
};

enum class CholeskyThreads {
  one,        // CHOLMOD's OpenMP regions and the BLAS run on the calling thread (restored after)
  libraries,  // leave OpenMP's and OpenBLAS's own thread settings alone
};

class SparseCholesky {
 public:
  // `threads`: one by default, because on a shared 2-core machine the libraries' own threads
  // made factorisations slower, not faster (docs/performance.md), and because results then do
  // not depend on the machine's core count (the BLAS thread count changes the last bits).
  explicit SparseCholesky(CholeskyBackend preferred = CholeskyBackend::automatic,
                          CholeskyThreads threads = CholeskyThreads::one);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Factorises the symmetric matrix `a` (#n by #n, both triangles or the lower one stored).
  // Reuses the symbolic analysis when `a` has the pattern of the previous call.
  // Throws Error(solver_failed) when the matrix is not positive definite for every backend
  // tried; `what` names the system in that message.
  void factorize(const Eigen::SparseMatrix<double>& a, const std::string& what = "normal equations");

  // Like factorize, but returns false instead of throwing when the matrix is not positive
  // definite (used to adapt a damping term), and without the fallback once CHOLMOD has said so.
  bool try_factorize(const Eigen::SparseMatrix<double>& a);

  // #n solution of a x = b for the last factorised matrix.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  // The same for the columns of `b` at once (one pass over the factor for all of them).
  Eigen::MatrixXd solve_columns(const Eigen::MatrixXd& b) const;

  // "CHOLMOD supernodal (AMD)", "CHOLMOD supernodal (METIS)" (the ordering of the last
  // analysis) or "Eigen SimplicialLDLT", for the backend that factorised last.
  std::string backend_name() const;
  int analyses() const { return analyses_; }
  int factorizations() const { return factorizations_; }

 private:
  enum class Fallback { after_cholmod, none };
  template <class Dense>
  Dense solve_dense(const Dense& b) const;
  void factorize(const Eigen::SparseMatrix<double>& a, const std::string& what, Fallback fallback);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CholeskyBackend preferred_;
  CholeskyThreads threads_;
  int analyses_ = 0;
  int factorizations_ = 0;
};

}  // namespace pattern
