#include "pattern/solve/held_set_cholesky.h"

#include <cstring>
#include <string>

#include "pattern/error.h"

namespace pattern {

using Vec = Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;

HeldSetCholesky::HeldSetCholesky(CholeskyBackend preferred, CholeskyThreads threads, int max_changes,
                                 int min_unknowns)
    : cholesky_(preferred, threads), max_changes_(max_changes), min_unknowns_(min_unknowns) {}

bool HeldSetCholesky::same_matrix(const SpMat& m) const {
  if (m.rows() != matrix_.rows() || m.cols() != matrix_.cols() || m.nonZeros() != matrix_.nonZeros()) return false;
  if (!m.isCompressed()) return false;
  const size_t nnz = static_cast<size_t>(m.nonZeros());
  return std::memcmp(m.outerIndexPtr(), matrix_.outerIndexPtr(), sizeof(int) * (m.cols() + 1)) == 0 &&
         std::memcmp(m.innerIndexPtr(), matrix_.innerIndexPtr(), sizeof(int) * nnz) == 0 &&
         std::memcmp(m.valuePtr(), matrix_.valuePtr(), sizeof(double) * nnz) == 0;
}

bool HeldSetCholesky::factorize_base(const SpMat& m, const std::vector<std::uint8_t>& held) {
  prepared_ = false;
  columns_.clear();
  newly_held_.clear();
  newly_freed_.clear();
  SpMat reduced = m;
  for (int col = 0; col < reduced.outerSize(); ++col)
    for (SpMat::InnerIterator v(reduced, col); v; ++v)
      if (held[v.row()] || held[col]) v.valueRef() = v.row() == col ? 1.0 : 0.0;
  if (!cholesky_.try_factorize(reduced)) return false;
  // The unmodified M only serves later updates: below min_unknowns there are none, and a copy
  // per factorisation would be the one cost this class adds to the old path.
  if (m.rows() >= min_unknowns_) {
    matrix_ = m;
    matrix_.makeCompressed();
  } else {
    matrix_.resize(0, 0);
  }
  unknowns_ = static_cast<int>(m.rows());
  base_held_ = held;
  held_ = held;
  prepared_ = true;
  return true;
}

Vec HeldSetCholesky::base_solve(Vec r) const {
  for (int i = 0; i < r.size(); ++i)
    if (base_held_[i]) r[i] = 0;
  Vec x = cholesky_.solve(r);
  for (int i = 0; i < x.size(); ++i)
    if (base_held_[i]) x[i] = 0;
  return x;
}

// M0^-1 e_i for each index the base leaves free, M0^-1 M[free0, i] for each it holds: the
// missing ones in one multi-column solve, which costs a fraction of as many single solves.
void HeldSetCholesky::add_columns(const std::vector<int>& indices) {
  std::vector<int> missing;
  for (int i : indices)
    if (!columns_.count(i)) missing.push_back(i);
  if (missing.empty()) return;
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(matrix_.rows(), static_cast<Eigen::Index>(missing.size()));
  for (size_t k = 0; k < missing.size(); ++k) {
    const int index = missing[k];
    if (base_held_[index]) {
      for (SpMat::InnerIterator v(matrix_, index); v; ++v)
        if (!base_held_[v.row()]) r(v.row(), k) = v.value();
    } else {
      r(index, k) = 1.0;
    }
  }
  Eigen::MatrixXd x = cholesky_.solve_columns(r);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    if (base_held_[i]) x.row(i).setZero();
  for (size_t k = 0; k < missing.size(); ++k) columns_.emplace(missing[k], x.col(k));
}

// M0^-1 r made M_RR^-1 r: z - Y_A C_A^-1 z_A, exactly zero on A.
void HeldSetCholesky::hold_newly_held(Vec& z) const {
  if (newly_held_.empty()) return;
  Vec z_a(newly_held_.size());
  for (size_t k = 0; k < newly_held_.size(); ++k) z_a[k] = z[newly_held_[k]];
  z -= y_a_ * c_a_.solve(z_a);
  for (int a : newly_held_) z[a] = 0;
}

Vec HeldSetCholesky::solve_rr(const Vec& r) const {
  Vec z = base_solve(r);
  hold_newly_held(z);
  return z;
}

bool HeldSetCholesky::prepare(const SpMat& m, const std::vector<std::uint8_t>& held) {
  if (held.size() != static_cast<size_t>(m.rows()) || m.rows() != m.cols())
    throw Error(ErrorCode::internal, "HeldSetCholesky::prepare: a held set of " + std::to_string(held.size()) +
                                         " entries for a " + std::to_string(m.rows()) + " by " +
                                         std::to_string(m.cols()) + " matrix");
  if (!prepared_ || m.rows() < min_unknowns_ || !same_matrix(m)) return factorize_base(m, held);
  prepared_ = false;
  std::vector<int> a_set, f_set;
  for (int i = 0; i < static_cast<int>(held.size()); ++i) {
    if (held[i] && !base_held_[i]) a_set.push_back(i);
    if (!held[i] && base_held_[i]) f_set.push_back(i);
  }
  if (static_cast<int>(a_set.size() + f_set.size()) > max_changes_) return factorize_base(m, held);
  // The cached columns stay within 4 max_changes: a base kept through a long pivoting sequence
  // would otherwise hold one column of n doubles per index it ever saw change.
  size_t missing = 0;
  for (const auto* set : {&a_set, &f_set})
    for (int i : *set) missing += !columns_.count(i);
  if (columns_.size() + missing > static_cast<size_t>(4 * max_changes_)) return factorize_base(m, held);
  newly_held_ = std::move(a_set);
  newly_freed_ = std::move(f_set);
  held_ = held;
  const int n = static_cast<int>(matrix_.rows());
  const int ka = static_cast<int>(newly_held_.size()), kf = static_cast<int>(newly_freed_.size());
  std::vector<int> changed = newly_held_;
  changed.insert(changed.end(), newly_freed_.begin(), newly_freed_.end());
  add_columns(changed);
  if (ka > 0) {
    y_a_.resize(n, ka);
    for (int k = 0; k < ka; ++k) y_a_.col(k) = columns_.at(newly_held_[k]);
    Eigen::MatrixXd c(ka, ka);
    for (int j = 0; j < ka; ++j)
      for (int k = 0; k < ka; ++k) c(j, k) = 0.5 * (y_a_(newly_held_[j], k) + y_a_(newly_held_[k], j));
    c_a_.compute(c);
    if (!c.allFinite() || c_a_.info() != Eigen::Success) return factorize_base(m, held);
  }
  if (kf > 0) {
    std::vector<std::uint8_t> in_r(n, 0);
    for (int i = 0; i < n; ++i) in_r[i] = !held[i] && !base_held_[i];
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::MatrixXd m_ff = Eigen::MatrixXd::Zero(kf, kf);
    std::vector<int> f_position(n, -1), a_position(n, -1);
    for (int k = 0; k < kf; ++k) f_position[newly_freed_[k]] = k;
    for (int k = 0; k < ka; ++k) a_position[newly_held_[k]] = k;
    t_f_.resize(n, kf);
    for (int k = 0; k < kf; ++k) {
      const int f = newly_freed_[k];
      Vec m_af = Vec::Zero(ka);
      for (SpMat::InnerIterator v(matrix_, f); v; ++v) {
        const int i = static_cast<int>(v.row());
        if (in_r[i]) entries.emplace_back(i, k, v.value());
        if (f_position[i] >= 0) m_ff(f_position[i], k) = v.value();
        if (a_position[i] >= 0) m_af[a_position[i]] = v.value();
      }
      // M0^-1 M[free0, f] less its rows in A is M0^-1 M[R, f]; then M_RR^-1 M[R, f].
      Vec z = columns_.at(f);
      for (int j = 0; j < ka; ++j) z -= m_af[j] * y_a_.col(j);
      hold_newly_held(z);
      t_f_.col(k) = z;
    }
    m_rf_.resize(n, kf);
    m_rf_.setFromTriplets(entries.begin(), entries.end());
    Eigen::MatrixXd s = m_ff - Eigen::MatrixXd(m_rf_.transpose() * t_f_);
    s = 0.5 * (s + s.transpose()).eval();
    s_f_.compute(s);
    // Eigen's LLT refuses only pivots <= 0, so a NaN would pass it.
    if (!s.allFinite() || s_f_.info() != Eigen::Success) return factorize_base(m, held);
  }
  ++updates_;
  prepared_ = true;
  return true;
}

// With one step of iterative refinement: on the 10k-face cylinder's matrices (badly
// conditioned by the flatness rows' penalty) the block elimination alone left residuals up to
// 160 times a fresh factorisation's; refined, at most 1.0 times (median 0.67) for up to 48
// changed indices, but 11.6 times at 63 and 64, hence max_changes.
Vec HeldSetCholesky::solve(const Vec& b) const {
  if (!prepared_ || b.size() != unknowns_)
    throw Error(ErrorCode::internal, prepared_ ? "HeldSetCholesky::solve: a right-hand side of the wrong size"
                                               : "HeldSetCholesky::solve without a successful prepare");
  if (newly_held_.empty() && newly_freed_.empty()) return eliminate(b);
  Vec x = eliminate(b);
  Vec r = b - matrix_ * x;
  return x + eliminate(r);
}

Vec HeldSetCholesky::eliminate(const Vec& b) const {
  Vec r = b;
  for (int i = 0; i < r.size(); ++i)
    if (held_[i]) r[i] = 0;
  if (newly_freed_.empty()) return solve_rr(r);
  Vec b_f(newly_freed_.size());
  for (size_t k = 0; k < newly_freed_.size(); ++k) {
    b_f[k] = r[newly_freed_[k]];
    r[newly_freed_[k]] = 0;
  }
  Vec x = solve_rr(r);
  const Vec x_f = s_f_.solve(b_f - m_rf_.transpose() * x);
  x -= t_f_ * x_f;
  for (size_t k = 0; k < newly_freed_.size(); ++k) x[newly_freed_[k]] = x_f[k];
  for (int a : newly_held_) x[a] = 0;
  return x;
}

}  // namespace pattern
