#include "pattern/solve/sparse_cholesky.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <vector>

#include "pattern/error.h"
#include "solve/single_threaded.h"

namespace pattern {

struct SparseCholesky::Impl {
  using Matrix = Eigen::SparseMatrix<double>;
  Eigen::CholmodSupernodalLLT<Matrix, Eigen::Lower> cholmod;
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower> ldlt;
  bool cholmod_analysed = false, ldlt_analysed = false;
  bool using_cholmod = false;
  std::vector<int> outer, inner;  // the pattern of the last analysis
  int rows = -1;

  Impl() {
    auto& common = cholmod.cholmod();
    common.method[0].ordering = CHOLMOD_AMD;
    common.method[1].ordering = CHOLMOD_METIS;
    common.postorder = 1;
    // The library never prints: CHOLMOD's own messages (e.g. "not positive definite") are
    // turned into our errors instead.
    common.print = 0;
    common.error_handler = nullptr;
  }

  // From this many unknowns on, the analysis tries METIS besides AMD and keeps the ordering
  // with the smaller factor. The toolchain notes chose AMD alone because METIS costs ten times
  // more to analyse, which matters for one factorisation (LSCM); the solver factorises one
  // pattern dozens of times, and on its systems (about 50 nonzeros per column) METIS's factor
  // needs 38 to 46% fewer flops (15k and 61k unknowns; docs/performance.md). Below, the
  // analysis would cost more than it saves. Both orderings and the choice are deterministic.
  static constexpr Eigen::Index metis_min_unknowns = 4000;

  void analyse(const Matrix& a) {
    auto& common = cholmod.cholmod();
    common.nmethods = a.rows() >= metis_min_unknowns ? 2 : 1;
    cholmod.analyzePattern(a);
    const int selected = common.selected >= 0 && common.selected < common.nmethods ? common.selected : 0;
    ordering = common.method[selected].ordering == CHOLMOD_METIS ? "METIS" : "AMD";
  }
  std::string ordering = "AMD";  // of the last CHOLMOD analysis

  bool same_pattern(const Matrix& a) const {
    if (a.rows() != rows) return false;
    if (static_cast<size_t>(a.nonZeros()) != inner.size()) return false;
    for (Eigen::Index j = 0; j <= a.cols(); ++j)
      if (a.outerIndexPtr()[j] != outer[j]) return false;
    for (size_t k = 0; k < inner.size(); ++k)
      if (a.innerIndexPtr()[k] != inner[k]) return false;
    return true;
  }
  void remember_pattern(const Matrix& a) {
    rows = static_cast<int>(a.rows());
    outer.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1);
    inner.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
  }
};

SparseCholesky::SparseCholesky(CholeskyBackend preferred, CholeskyThreads threads)
    : impl_(std::make_unique<Impl>()), preferred_(preferred), threads_(threads) {}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& a_in, const std::string& what) {
  factorize(a_in, what, Fallback::after_cholmod);
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& a_in, const std::string& what, Fallback fallback) {
  Impl& m = *impl_;
  // Callers pass compressed matrices: no copy then.
  Eigen::SparseMatrix<double> copy;
  if (!a_in.isCompressed()) {
    copy = a_in;
    copy.makeCompressed();
  }
  const Eigen::SparseMatrix<double>& a = a_in.isCompressed() ? a_in : copy;
  const bool same = m.same_pattern(a);
  if (!same) {
    m.cholmod_analysed = m.ldlt_analysed = false;
    m.remember_pattern(a);
  }
  ++factorizations_;
  const SingleThreaded single(threads_ == CholeskyThreads::one);
  std::string cholmod_failure;
  if (preferred_ != CholeskyBackend::eigen) {
    if (!m.cholmod_analysed) {
      m.analyse(a);
      m.cholmod_analysed = true;
      ++analyses_;
    }
    m.cholmod.factorize(a);
    if (m.cholmod.info() == Eigen::Success) {
      m.using_cholmod = true;
      return;
    }
    cholmod_failure = "CHOLMOD reports the matrix is not positive definite";
    if (preferred_ == CholeskyBackend::cholmod || fallback == Fallback::none)
      throw Error(ErrorCode::solver_failed, what + ": " + cholmod_failure + " (" + std::to_string(a.rows()) + " unknowns)",
                  "the rows do not determine every unknown: add anchors or damping, or try solver mode 'default'");
  }
  if (!m.ldlt_analysed) {
    m.ldlt.analyzePattern(a);
    m.ldlt_analysed = true;
    ++analyses_;
  }
  m.ldlt.factorize(a);
  bool ok = m.ldlt.info() == Eigen::Success;
  if (ok) {
    // LDLT succeeds on indefinite matrices too; positive definiteness needs D > 0.
    const Eigen::VectorXd d = m.ldlt.vectorD();
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (!(d[i] > 0)) {
        ok = false;
        break;
      }
  }
  if (!ok)
    throw Error(ErrorCode::solver_failed,
                what + ": the matrix is not positive definite (" + std::to_string(a.rows()) + " unknowns" +
                    (cholmod_failure.empty() ? std::string() : "; " + cholmod_failure) + ")",
                "the rows do not determine every unknown: add anchors or damping, or try solver mode 'default'");
  m.using_cholmod = false;
}

bool SparseCholesky::try_factorize(const Eigen::SparseMatrix<double>& a) {
  try {
    // CHOLMOD's verdict stands: SimplicialLDLT agreed with it in every one of 95 refusals
    // traced on the real-mesh benchmark, and factorising again cost up to a quarter of a solve
    // (0.15 s each at 6.9k unknowns). The caller adapts (more damping) instead.
    factorize(a, "normal equations", Fallback::none);
    return true;
  } catch (const Error& e) {
    if (e.code() != ErrorCode::solver_failed) throw;
    return false;
  }
}

// One right-hand side or several, with whichever backend factorised last.
template <class Dense>
Dense SparseCholesky::solve_dense(const Dense& b) const {
  if (impl_->using_cholmod) {
    const SingleThreaded single(threads_ == CholeskyThreads::one);
    return impl_->cholmod.solve(b);
  }
  return impl_->ldlt.solve(b);
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const { return solve_dense(b); }

Eigen::MatrixXd SparseCholesky::solve_columns(const Eigen::MatrixXd& b) const { return solve_dense(b); }

std::string SparseCholesky::backend_name() const {
  return impl_->using_cholmod ? "CHOLMOD supernodal (" + impl_->ordering + ")" : "Eigen SimplicialLDLT";
}

}  // namespace pattern
