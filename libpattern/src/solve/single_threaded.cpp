#include "solve/single_threaded.h"

#include <dlfcn.h>

#include <type_traits>

namespace pattern {
namespace {

// CHOLMOD's supernodal factorisation (SuiteSparse 5.12) asks OpenMP for 4 threads in its
// scatter loops of every supernode larger than 128, and OpenBLAS starts one thread per core.
// On the 2-core machine the threads mostly spin and wait: on the solver's 15k-unknown system a
// factorisation cost 0.19 s of CPU with them and 0.11 s without (docs/performance.md). Both
// libraries are reached through their C entry points, looked up at run time because they are
// loaded as CHOLMOD's dependencies rather than linked by us; where one is missing, its
// setting is left alone. It also makes results independent of the machine: the OpenMP loops
// only scatter, but with 2 BLAS threads the 1k-face solve's strains differed from those with 1.
struct ThreadControls {
  int (*omp_get_max_active_levels)() = nullptr;
  void (*omp_set_max_active_levels)(int) = nullptr;
  int (*openblas_get_num_threads)() = nullptr;
  void (*openblas_set_num_threads)(int) = nullptr;
  ThreadControls() {
    auto find = [](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(RTLD_DEFAULT, name));
    };
    find(omp_get_max_active_levels, "omp_get_max_active_levels");
    find(omp_set_max_active_levels, "omp_set_max_active_levels");
    find(openblas_get_num_threads, "openblas_get_num_threads");
    find(openblas_set_num_threads, "openblas_set_num_threads");
    if (!omp_get_max_active_levels || !omp_set_max_active_levels) omp_get_max_active_levels = nullptr;
    if (!openblas_get_num_threads || !openblas_set_num_threads) openblas_get_num_threads = nullptr;
  }
};
const ThreadControls& thread_controls() {
  static const ThreadControls controls;
  return controls;
}

}  // namespace

SingleThreaded::SingleThreaded(bool active) {
  if (!active) return;
  const ThreadControls& c = thread_controls();
  if (c.omp_get_max_active_levels) {
    levels_ = c.omp_get_max_active_levels();
    if (levels_ != 0) c.omp_set_max_active_levels(0);
  }
  if (c.openblas_get_num_threads) {
    blas_threads_ = c.openblas_get_num_threads();
    if (blas_threads_ != 1) c.openblas_set_num_threads(1);
  }
}

SingleThreaded::~SingleThreaded() {
  const ThreadControls& c = thread_controls();
  if (levels_ > 0) c.omp_set_max_active_levels(levels_);
  if (blas_threads_ > 1) c.openblas_set_num_threads(blas_threads_);
}

}  // namespace pattern
