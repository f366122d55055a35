#include "pattern/solve/dependent_rows.h"

#include <cmath>

#include <Eigen/SPQRSupport>

#include "solve/single_threaded.h"

namespace pattern {

std::vector<std::uint8_t> dependent_rows(const Eigen::SparseMatrix<double>& g, const std::vector<std::uint8_t>& column_free) {
  using SpMat = Eigen::SparseMatrix<double>;
  const Eigen::Index rows = g.rows();
  std::vector<std::uint8_t> dependent(static_cast<size_t>(rows), 0);
  if (rows == 0) return dependent;
  // Each row scaled to unit length, so that the QR's rank tolerance is relative to each row
  // (the rows' scales differ: angle sums against triangle inequalities).
  Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(rows);
  for (int col = 0; col < g.outerSize(); ++col)
    if (column_free[static_cast<size_t>(col)])
      for (SpMat::InnerIterator v(g, col); v; ++v) norm2[v.row()] += v.value() * v.value();
  std::vector<Eigen::Triplet<double>> entries;
  for (int col = 0; col < g.outerSize(); ++col)
    if (column_free[static_cast<size_t>(col)])
      for (SpMat::InnerIterator v(g, col); v; ++v)
        if (norm2[v.row()] > 0)  // a row of stored zeros stays empty, so dependent
          entries.emplace_back(col, static_cast<int>(v.row()), v.value() / std::sqrt(norm2[v.row()]));
  SpMat gt(g.cols(), rows);
  gt.setFromTriplets(entries.begin(), entries.end());
  gt.makeCompressed();
  // One thread: the QR's BLAS calls, threaded, could round differently from run to run
  // (single_threaded.cpp).
  const SingleThreaded single(true);
  Eigen::SPQR<SpMat> qr;
  qr.compute(gt);
  // Not qr.info(), which asserts where the factorisation failed.
  if (qr.cholmodCommon()->status < CHOLMOD_OK) return dependent;
  // SuiteSparseQR moves the columns it finds dependent past the rank; no permutation is the
  // identity.
  const auto* order = qr.colsPermutation().indices().data();
  for (Eigen::Index k = qr.rank(); k < rows; ++k) dependent[static_cast<size_t>(order ? order[k] : k)] = 1;
  return dependent;
}

}  // namespace pattern
