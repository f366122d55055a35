#include "pattern/solve/held_set_cholesky.h"

#include "pattern/error.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <vector>

namespace pattern {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;
using Held = std::vector<std::uint8_t>;

// A 2D grid Laplacian plus `shift` on the diagonal, plus `rho` G^T G for a random sparse G:
// the shape of default mode's matrix (curvature plus a heavy flatness penalty), badly
// conditioned for rho = 1e6.
SpMat grid_matrix(int side, double shift, double rho, unsigned seed) {
  const int n = side * side;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const int v = i * side + j;
      t.emplace_back(v, v, 4.0 + shift);
      if (i + 1 < side) {
        t.emplace_back(v, v + side, -1.0);
        t.emplace_back(v + side, v, -1.0);
      }
      if (j + 1 < side) {
        t.emplace_back(v, v + 1, -1.0);
        t.emplace_back(v + 1, v, -1.0);
      }
    }
  SpMat m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  if (rho > 0) {
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> index(0, n - 1);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    std::vector<Eigen::Triplet<double>> g;
    const int rows = n / 3;
    for (int r = 0; r < rows; ++r) {
      const int centre = index(random);
      for (int k = 0; k < 4; ++k) g.emplace_back(r, (centre + k * side) % n, value(random));
    }
    SpMat gm(rows, n);
    gm.setFromTriplets(g.begin(), g.end());
    m = SpMat(m + rho * SpMat(gm.transpose() * gm));
  }
  m.makeCompressed();
  return m;
}

SpMat reduced(const SpMat& m, const Held& held) {
  SpMat r = m;
  for (int col = 0; col < r.outerSize(); ++col)
    for (SpMat::InnerIterator v(r, col); v; ++v)
      if (held[v.row()] || held[col]) v.valueRef() = v.row() == col ? 1.0 : 0.0;
  return r;
}

Vec right_hand_side(int n, const Held& held) {
  Vec b(n);
  for (int i = 0; i < n; ++i) b[i] = held[i] ? 0.0 : std::sin(1.0 + 0.7 * i);
  return b;
}

// The held set of `base` with `changes` random indices flipped.
Held flipped(const Held& base, int changes, std::mt19937& random) {
  Held h = base;
  std::uniform_int_distribution<int> index(0, static_cast<int>(base.size()) - 1);
  for (int k = 0; k < changes; ++k) {
    const int i = index(random);
    h[i] = !h[i];
  }
  return h;
}

Held every_fifth_held(int n) {
  Held h(n, 0);
  for (int i = 0; i < n; i += 5) h[i] = 1;
  return h;
}

// Prepares `solver` with `m` and a base of every fifth index held, then with the base's set
// flipped at each count of `changes` in turn, and calls check(set, reduced matrix, fresh
// factorisation of it, right-hand side) after each.
template <class Check>
void for_flipped_sets(HeldSetCholesky& solver, const SpMat& m, unsigned seed, std::initializer_list<int> changes,
                      Check check) {
  const int n = static_cast<int>(m.rows());
  const Held base = every_fifth_held(n);
  ASSERT_TRUE(solver.prepare(m, base));
  std::mt19937 random(seed);
  for (int count : changes) {
    const Held h = flipped(base, count, random);
    ASSERT_TRUE(solver.prepare(m, h)) << count << " changes";
    const SpMat r = reduced(m, h);
    SparseCholesky fresh;
    fresh.factorize(r);
    check(h, r, fresh, right_hand_side(n, h), count);
  }
}

TEST(held_set_cholesky, solves_after_a_few_changes_match_a_fresh_factorisation_without_factorising) {
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 48, 0);
  for_flipped_sets(solver, grid_matrix(20, 0.5, 0.0, 1), 7, {1, 2, 5, 12, 30},
                   [&](const Held& h, const SpMat&, const SparseCholesky& fresh, const Vec& b, int count) {
                     const Vec expected = fresh.solve(b), x = solver.solve(b);
                     EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm()) << count << " changes";
                     for (size_t i = 0; i < h.size(); ++i)
                       if (h[i]) EXPECT_EQ(x[i], 0.0) << "held index " << i;
                   });
  EXPECT_EQ(solver.factorizations(), 1);
  EXPECT_EQ(solver.updates(), 5);
}

TEST(held_set_cholesky, penalty_matrices_keep_the_residual_of_a_fresh_factorisation) {
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 48, 0);
  for_flipped_sets(solver, grid_matrix(30, 1e-12, 1e6, 3), 11, {1, 4, 16, 40, 48},
                   [&](const Held&, const SpMat& r, const SparseCholesky& fresh, const Vec& b, int count) {
                     const double fresh_residual = (r * fresh.solve(b) - b).norm();
                     const double residual = (r * solver.solve(b) - b).norm();
                     EXPECT_LE(residual, 2.0 * fresh_residual + 1e-14 * b.norm()) << count << " changes";
                   });
  EXPECT_EQ(solver.factorizations(), 1);
}

TEST(held_set_cholesky, freeing_an_index_that_makes_the_matrix_indefinite_is_refused) {
  // Positive definite with index 3 or index 4 held; with both free, the block of 3 and 4 is
  // indefinite (0.5 * 2 < 1.5^2).
  Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(6, 6) * 2.0;
  dense(3, 3) = 0.5;
  dense(3, 4) = dense(4, 3) = 1.5;
  const SpMat m = dense.sparseView();
  Held base(6, 0);
  base[3] = 1;
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 48, 0);
  ASSERT_TRUE(solver.prepare(m, base));
  // Index 3 freed and 4 held: an update, positive definite.
  Held other(6, 0);
  other[4] = 1;
  ASSERT_TRUE(solver.prepare(m, other));
  EXPECT_EQ(solver.updates(), 1);
  const Vec b = right_hand_side(6, other), x = solver.solve(b);
  EXPECT_LT((reduced(m, other) * x - b).norm(), 1e-14);
  // Both free: refused by the update's Schur complement, then by the fresh factorisation.
  EXPECT_FALSE(solver.prepare(m, Held(6, 0)));
  SparseCholesky fresh;
  EXPECT_FALSE(fresh.try_factorize(reduced(m, Held(6, 0))));
  EXPECT_EQ(solver.updates(), 1);
}

TEST(held_set_cholesky, another_matrix_or_too_many_changes_factorise_afresh) {
  const SpMat m = grid_matrix(12, 0.5, 0.0, 1);
  const int n = static_cast<int>(m.rows());
  const Held base = every_fifth_held(n);
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 8, 0);
  ASSERT_TRUE(solver.prepare(m, base));
  std::mt19937 random(5);
  ASSERT_TRUE(solver.prepare(m, flipped(base, 3, random)));
  EXPECT_EQ(solver.factorizations(), 1);
  Held many = base;
  for (int i = 1; i < 40; i += 2) many[i] = !many[i];
  ASSERT_TRUE(solver.prepare(m, many));
  EXPECT_EQ(solver.factorizations(), 2);
  SpMat other = m;
  other.coeffRef(1, 1) += 1e-3;  // index 1 is free in every set here
  ASSERT_TRUE(solver.prepare(other, many));
  EXPECT_EQ(solver.factorizations(), 3);
  EXPECT_EQ(solver.updates(), 1);
  SparseCholesky fresh;
  fresh.factorize(reduced(other, many));
  const Vec b = right_hand_side(n, many);
  EXPECT_LT((solver.solve(b) - fresh.solve(b)).norm(), 1e-12 * b.norm());
}

TEST(held_set_cholesky, below_the_size_limit_every_set_is_a_plain_factorisation_to_the_bit) {
  const SpMat m = grid_matrix(15, 1e-3, 1e4, 2);
  const int n = static_cast<int>(m.rows());
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 48, n + 1);
  std::mt19937 random(3);
  Held h = every_fifth_held(n);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(solver.prepare(m, h));
    SparseCholesky plain;
    plain.factorize(reduced(m, h));
    const Vec b = right_hand_side(n, h);
    Vec expected = plain.solve(b);
    for (int i = 0; i < n; ++i)
      if (h[i]) expected[i] = 0;
    EXPECT_TRUE(solver.solve(b) == expected) << "set " << k;
    h = flipped(h, 3, random);
  }
  EXPECT_EQ(solver.factorizations(), 4);
  EXPECT_EQ(solver.updates(), 0);
}

TEST(held_set_cholesky, the_eigen_backend_updates_as_cholmod_does) {
  HeldSetCholesky solver(CholeskyBackend::eigen, CholeskyThreads::one, 48, 0);
  for_flipped_sets(solver, grid_matrix(12, 0.5, 0.0, 4), 17, {3, 10},
                   [&](const Held&, const SpMat&, const SparseCholesky& fresh, const Vec& b, int count) {
                     const Vec expected = fresh.solve(b);
                     EXPECT_LT((solver.solve(b) - expected).norm(), 1e-12 * expected.norm()) << count << " changes";
                   });
  EXPECT_EQ(solver.updates(), 2);
  EXPECT_EQ(solver.backend_name(), "Eigen SimplicialLDLT");
}

TEST(held_set_cholesky, solving_after_a_refused_set_is_an_internal_error) {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(3, 3);
  dense(0, 0) = -1.0;
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 48, 0);
  ASSERT_FALSE(solver.prepare(dense.sparseView(), Held(3, 0)));
  EXPECT_THROW(solver.solve(Vec::Ones(3)), Error);
  EXPECT_THROW(solver.prepare(dense.sparseView(), Held(2, 0)), Error);
}

TEST(held_set_cholesky, a_base_that_has_cached_its_share_of_columns_is_factorised_afresh) {
  const SpMat m = grid_matrix(12, 0.5, 0.0, 1);
  const int n = static_cast<int>(m.rows());
  HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 8, 0);  // at most 32 columns
  const Held base = every_fifth_held(n);
  ASSERT_TRUE(solver.prepare(m, base));
  // Sets of 6 changes each, none shared: the sixth needs columns 31 to 36.
  for (int k = 0; k < 6; ++k) {
    Held h = base;
    for (int j = 0; j < 6; ++j) h[1 + 6 * k + j] = !h[1 + 6 * k + j];
    ASSERT_TRUE(solver.prepare(m, h));
  }
  EXPECT_EQ(solver.updates(), 5);
  EXPECT_EQ(solver.factorizations(), 2);
}

TEST(held_set_cholesky, the_same_sequence_gives_the_same_bits) {
  const SpMat m = grid_matrix(25, 1e-2, 1e4, 9);
  const int n = static_cast<int>(m.rows());
  const auto run = [&] {
    HeldSetCholesky solver(CholeskyBackend::automatic, CholeskyThreads::one, 48, 0);
    std::mt19937 random(13);
    Held h = every_fifth_held(n);
    std::vector<Vec> out;
    EXPECT_TRUE(solver.prepare(m, h));
    for (int k = 0; k < 6; ++k) {
      h = flipped(h, 3, random);
      EXPECT_TRUE(solver.prepare(m, h));
      out.push_back(solver.solve(right_hand_side(n, h)));
    }
    EXPECT_EQ(solver.updates(), 6);
    return out;
  };
  const auto first = run(), second = run();
  ASSERT_EQ(first.size(), second.size());
  for (size_t k = 0; k < first.size(); ++k) EXPECT_TRUE(first[k] == second[k]) << "solve " << k;
}

}  // namespace
}  // namespace pattern
