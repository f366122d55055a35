// Running CHOLMOD, SuiteSparseQR and the BLAS on the calling thread only. Private to
// src/solve.
#pragma once

namespace pattern {

// While alive (and `active`), OpenMP regions run with one thread (max active levels 0) and
// OpenBLAS with one thread; the previous settings come back afterwards. Both libraries are
// loaded as SuiteSparse's dependencies and reached through their C entry points, looked up at
// run time; where one is missing, its setting is left alone.
class SingleThreaded {
 public:
  explicit SingleThreaded(bool active);
  ~SingleThreaded();
  SingleThreaded(const SingleThreaded&) = delete;
  SingleThreaded& operator=(const SingleThreaded&) = delete;

 private:
  int levels_ = -1, blas_threads_ = -1;
};

}  // namespace pattern
