// The stall rule conjugate_gradients and minimum_residual share (their options' stall_window,
// stall_factor and stalled_above): where a window of iterations has not cut the squared
// residual below stall_factor times its value at the window's start, from the second window
// on, while it is still above stalled_above times the right-hand side's, the iteration has
// stalled (docs/solver.md items 26 and 27).
#pragma once

namespace pattern::solve_detail {

class ResidualStall {
 public:
  template <class Options>
  ResidualStall(const Options& options, double rhs_norm2, double start_norm2)
      : window_(options.stall_window),
        factor_(options.stall_factor),
        floor_(options.stalled_above * rhs_norm2),
        window_start_(start_norm2) {}

  // After `iterations` iterations, the squared residual at `norm2`.
  bool stalled(int iterations, double norm2) {
    if (window_ <= 0 || iterations % window_ != 0) return false;
    if (iterations >= 2 * window_ && norm2 > factor_ * window_start_ && norm2 > floor_) return true;
    window_start_ = norm2;
    return false;
  }

 private:
  int window_;
  double factor_;
  double floor_;
  double window_start_;
};

}  // namespace pattern::solve_detail
