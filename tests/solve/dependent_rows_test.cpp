#include "pattern/solve/dependent_rows.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <vector>

namespace pattern {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

SpMat sparse(const Eigen::MatrixXd& dense) { return dense.sparseView(); }

int rank_of(const Eigen::MatrixXd& m) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(m);
  qr.setThreshold(1e-10);
  return static_cast<int>(qr.rank());
}

// The rows left unmarked, restricted to the free columns.
Eigen::MatrixXd kept_rows(const Eigen::MatrixXd& m, const std::vector<std::uint8_t>& dependent,
                          const std::vector<std::uint8_t>& column_free) {
  std::vector<int> rows, cols;
  for (int i = 0; i < m.rows(); ++i)
    if (!dependent[i]) rows.push_back(i);
  for (int j = 0; j < m.cols(); ++j)
    if (column_free[j]) cols.push_back(j);
  Eigen::MatrixXd k(rows.size(), cols.size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < cols.size(); ++j) k(i, j) = m(rows[i], cols[j]);
  return k;
}

int count(const std::vector<std::uint8_t>& marks) {
  int n = 0;
  for (auto v : marks) n += v;
  return n;
}

TEST(dependent_rows, rows_of_full_rank_are_not_marked) {
  Eigen::MatrixXd m(3, 4);
  m << 1, 2, 0, 0,  //
      0, 1, 3, 0,   //
      0, 0, 1, 5;
  const auto dependent = dependent_rows(sparse(m), std::vector<std::uint8_t>(4, 1));
  EXPECT_EQ(count(dependent), 0);
}

TEST(dependent_rows, one_of_two_parallel_rows_is_marked_whatever_their_scales) {
  Eigen::MatrixXd m(3, 4);
  m << 1e-6, 2e-6, 0, 0,  // the third row divided by 1e6: scaling must not hide it
      0, 1, 3, 0,         //
      1, 2, 0, 0;
  const auto dependent = dependent_rows(sparse(m), std::vector<std::uint8_t>(4, 1));
  EXPECT_EQ(count(dependent), 1);
  EXPECT_EQ(dependent[1], 0);
  EXPECT_EQ(dependent[0] + dependent[2], 1);
}

TEST(dependent_rows, a_row_only_on_held_columns_is_marked) {
  Eigen::MatrixXd m(3, 4);
  m << 1, 0, 0, 0,  //
      0, 1, 3, 0,   //
      0, 0, 1, 5;
  std::vector<std::uint8_t> column_free = {0, 1, 1, 1};
  const auto dependent = dependent_rows(sparse(m), column_free);
  EXPECT_EQ(dependent, (std::vector<std::uint8_t>{1, 0, 0}));
}

TEST(dependent_rows, rows_dependent_once_columns_are_held_are_marked) {
  // Independent on all columns; rows 0 and 1 agree once column 3 is held.
  Eigen::MatrixXd m(3, 4);
  m << 1, 1, 0, 1,  //
      1, 1, 0, -1,  //
      0, 1, 1, 0;
  EXPECT_EQ(count(dependent_rows(sparse(m), std::vector<std::uint8_t>(4, 1))), 0);
  const auto dependent = dependent_rows(sparse(m), {1, 1, 1, 0});
  EXPECT_EQ(count(dependent), 1);
  EXPECT_EQ(dependent[0] + dependent[1], 1);
}

// Random sparse rows, a fifth of them combinations of others, some columns held: as many rows
// marked as the rank falls short of the rows, and the rows left have full rank.
TEST(dependent_rows, marks_as_many_rows_as_the_rank_lacks_and_leaves_full_rank) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> column(0, 59);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(40, 60);
    for (int i = 0; i < 32; ++i)
      for (int k = 0; k < 4; ++k) m(i, column(random)) = value(random);
    for (int i = 32; i < 40; ++i) m.row(i) = value(random) * m.row(i - 32) + value(random) * m.row(i - 31);
    std::vector<std::uint8_t> column_free(60, 1);
    for (int j = 0; j < 60; j += 7) column_free[j] = 0;
    const auto dependent = dependent_rows(sparse(m), column_free);
    const Eigen::MatrixXd all = kept_rows(m, std::vector<std::uint8_t>(40, 0), column_free);
    const Eigen::MatrixXd kept = kept_rows(m, dependent, column_free);
    EXPECT_EQ(count(dependent), 40 - rank_of(all)) << "trial " << trial;
    EXPECT_EQ(rank_of(kept), kept.rows()) << "trial " << trial;
  }
}

TEST(dependent_rows, gives_the_same_marks_on_every_call) {
  Eigen::MatrixXd m(4, 5);
  m << 1, 2, 0, 0, 1,  //
      2, 4, 0, 0, 2,   //
      0, 1, 1, 0, 0,   //
      0, 1, 1, 0, 0;
  const auto first = dependent_rows(sparse(m), std::vector<std::uint8_t>(5, 1));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(dependent_rows(sparse(m), std::vector<std::uint8_t>(5, 1)), first);
  EXPECT_EQ(count(first), 2);
}

TEST(dependent_rows, no_rows_give_no_marks) {
  EXPECT_TRUE(dependent_rows(SpMat(0, 5), std::vector<std::uint8_t>(5, 1)).empty());
}

}  // namespace
}  // namespace pattern
