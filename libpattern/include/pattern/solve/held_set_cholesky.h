#pragma once
// Solves with a symmetric positive definite matrix M restricted to the free indices of a held
// set (the held rows and columns replaced by the identity), for a sequence of held sets that
// differ by a few indices: default mode's bound pivoting changes one or a few bars per solve,
// and M was factorised again for each set (the 10k-face cylinder: 20 factorisations in each
// of its iterations 11 to 15, 136 in 18; docs/solver.md item 22).
//
// One factorisation (the base: M with the held set H0) serves every later set H whose
// difference from H0 is at most `max_changes` indices, by block elimination (the Schur
// complement method of active-set QP solvers). With A = H \ H0 (newly held), F = H0 \ H (newly
// freed) and R = the base's free indices outside A:
//   M_RR^-1 r  = z - Y_A C_A^-1 z_A,  z = M0^-1 r,  Y_A = M0^-1 E_A,  C_A = (Y_A)_A;
//   S_F        = M_FF - M_FR M_RR^-1 M_RF   (M restricted to R and F is positive definite
//                                            exactly where S_F is, M_RR being a principal
//                                            submatrix of the base's);
//   x_F = S_F^-1 (b_F - M_FR M_RR^-1 b_R),  x_R = M_RR^-1 (b_R - M_RF x_F).
// Each index of A or F costs one back-substitution when it first differs from the base, and
// each solve two back-substitutions (one step of iterative refinement) plus dense work on
// those columns. Where the dense Cholesky refuses S_F (or C_A), M is factorised afresh with H,
// so that only the sparse factorisation refuses a set; a set the dense Cholesky accepts is
// accepted, which near singularity may differ from what CHOLMOD would have decided.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "pattern/solve/sparse_cholesky.h"

namespace pattern {

class HeldSetCholesky {
 public:
  explicit HeldSetCholesky(CholeskyBackend preferred = CholeskyBackend::automatic,
                           CholeskyThreads threads = CholeskyThreads::one, int max_changes = 48,
                           int min_unknowns = 10000);

  // Prepares solves with `m` (#n by #n, both triangles stored) restricted to the indices with
  // held[i] == 0: false where that matrix is not positive definite. The base is kept while
  // `m` is the base's matrix, bit for bit, and H differs from H0 by at most max_changes;
  // below min_unknowns every set is factorised afresh. Measured side by side with fresh
  // factorisations (docs/solver.md item 22): the sewn saddles (1066 unknowns) took 28 ms of
  // CPU per iteration against 23, the real-mesh benchmark (7k) 38.0 s against 38.7 with
  // some paths longer, the cylinders of 7.5k, 15k and 30k unknowns 1.33, 1.17 and 1.49
  // times less; so the update starts above the benchmark's garments.
  bool prepare(const Eigen::SparseMatrix<double>& m, const std::vector<std::uint8_t>& held);

  // x with (M restricted to the free indices) x_free = b_free and x_held = 0, for the last
  // prepare, which must have succeeded (Error internal otherwise); b's held entries are
  // ignored.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  std::string backend_name() const { return cholesky_.backend_name(); }
  int factorizations() const { return cholesky_.factorizations(); }
  int updates() const { return updates_; }

 private:
  bool factorize_base(const Eigen::SparseMatrix<double>& m, const std::vector<std::uint8_t>& held);
  bool same_matrix(const Eigen::SparseMatrix<double>& m) const;
  void add_columns(const std::vector<int>& indices);
  Eigen::VectorXd base_solve(Eigen::VectorXd r) const;
  void hold_newly_held(Eigen::VectorXd& z) const;
  Eigen::VectorXd solve_rr(const Eigen::VectorXd& r) const;
  Eigen::VectorXd eliminate(const Eigen::VectorXd& b) const;

  SparseCholesky cholesky_;
  int max_changes_;
  int min_unknowns_;
  int updates_ = 0;
  int unknowns_ = 0;
  bool prepared_ = false;  // the last prepare succeeded: a base and a current set exist
  Eigen::SparseMatrix<double> matrix_;   // the base's M, unmodified (empty below min_unknowns)
  std::vector<std::uint8_t> base_held_;  // H0
  // Per index that differs from the base: M0^-1 e_a for a newly held index, M0^-1 M[free0, f]
  // for a newly freed one. Kept while the base lives, so that growing sets pay once per index;
  // at most 4 max_changes of them (a set needing more is factorised afresh).
  std::map<int, Eigen::VectorXd> columns_;
  // The current set, relative to the base.
  std::vector<std::uint8_t> held_;
  std::vector<int> newly_held_, newly_freed_;
  Eigen::MatrixXd y_a_;      // M0^-1 E_A (n x |A|)
  Eigen::LLT<Eigen::MatrixXd> c_a_;
  Eigen::MatrixXd t_f_;      // M_RR^-1 M_RF (n x |F|)
  Eigen::SparseMatrix<double> m_rf_;  // M[R, F] (n x |F|, zero outside R)
  Eigen::LLT<Eigen::MatrixXd> s_f_;
};

}  // namespace pattern
