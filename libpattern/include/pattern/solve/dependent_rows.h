#pragma once
// Which rows of a sparse matrix are linear combinations of the others, by a rank-revealing
// sparse QR (SuiteSparseQR). Default mode's multipliers' solve needs it: where the bound holds
// bars that some flatness rows of the working set need, those rows become dependent on the
// free bars, their Schur complement singular, and conjugate gradients on it diverge.
#include <cstdint>
#include <vector>

#include <Eigen/SparseCore>

namespace pattern {

// The rows of `g`, restricted to the columns with `column_free` set (one entry per column),
// that the QR of the transposed rows, each scaled to unit length, finds dependent on the rest:
// marked 1, one entry per row. A row with no nonzero entry on a free column is dependent.
// SuiteSparseQR does not pivot for rank: it orders the columns to limit fill and drops a
// column whose remaining norm is under its tolerance (Heath's method; the tolerance is
// SuiteSparseQR's default as Eigen passes it, 20 (g.cols() + g.rows()) eps for unit rows), so
// it can miss a dependence that rounding hides, and which row of a dependent set is marked
// follows that order. It is deterministic (one thread). Where the QR fails (out of memory), no
// row is marked.
std::vector<std::uint8_t> dependent_rows(const Eigen::SparseMatrix<double>& g, const std::vector<std::uint8_t>& column_free);

}  // namespace pattern
