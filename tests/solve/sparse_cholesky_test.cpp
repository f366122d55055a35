#include "pattern/solve/sparse_cholesky.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pattern/error.h"

namespace pattern {
namespace {

// Path graph Laplacian plus `shift` on the diagonal: positive definite for shift > 0, singular
// at 0, indefinite below.
Eigen::SparseMatrix<double> shifted_path_laplacian(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    const double degree = (i > 0) + (i + 1 < n);
    t.emplace_back(i, i, degree + shift);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -1.0);
      t.emplace_back(i + 1, i, -1.0);
    }
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

TEST(sparse_cholesky, solves_a_positive_definite_system_with_either_backend) {
  const Eigen::SparseMatrix<double> a = shifted_path_laplacian(50, 0.1);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(50, -1.0, 2.0);
  const Eigen::VectorXd b = a * x;
  for (const CholeskyBackend backend : {CholeskyBackend::automatic, CholeskyBackend::eigen}) {
    SparseCholesky chol(backend);
    ASSERT_TRUE(chol.try_factorize(a));
    EXPECT_LE((chol.solve(b) - x).lpNorm<Eigen::Infinity>(), 1e-10) << chol.backend_name();
  }
}

// try_factorize is the damping loop's probe: a refusal is an answer, and the factorisation
// that follows (with more damping) reuses the analysis.
TEST(sparse_cholesky, try_factorize_refuses_an_indefinite_matrix_with_every_backend_and_factorize_names_it) {
  const Eigen::SparseMatrix<double> indefinite = shifted_path_laplacian(40, -0.5);
  for (const CholeskyBackend backend : {CholeskyBackend::automatic, CholeskyBackend::cholmod, CholeskyBackend::eigen}) {
    SparseCholesky chol(backend);
    EXPECT_FALSE(chol.try_factorize(indefinite));
    try {
      chol.factorize(indefinite, "test system");
      ADD_FAILURE() << "factorize accepted an indefinite matrix";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::solver_failed);
      EXPECT_NE(e.message().find("test system"), std::string::npos) << e.message();
      EXPECT_NE(e.message().find("not positive definite"), std::string::npos) << e.message();
    }
    // The same pattern, now definite: the analysis is kept.
    const int analyses = chol.analyses();
    EXPECT_TRUE(chol.try_factorize(shifted_path_laplacian(40, 0.5)));
    EXPECT_EQ(chol.analyses(), analyses);
  }
}

TEST(sparse_cholesky, automatic_backend_probe_does_not_fall_back_after_cholmod_refuses) {
  SparseCholesky chol(CholeskyBackend::automatic);
  const Eigen::SparseMatrix<double> indefinite = shifted_path_laplacian(30, -0.5);
  EXPECT_FALSE(chol.try_factorize(indefinite));
  // One analysis (CHOLMOD's), not a second one for SimplicialLDLT.
  EXPECT_EQ(chol.analyses(), 1);
  EXPECT_FALSE(chol.try_factorize(indefinite));
  EXPECT_EQ(chol.analyses(), 1);
}

}  // namespace
}  // namespace pattern
