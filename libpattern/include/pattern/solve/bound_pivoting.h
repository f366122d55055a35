#pragma once
// The bounds of a convex QP by block principal pivoting (Judice and Pires 1994), with Murty's
// single-pivot rule as the backup that keeps it from cycling (as Kim and Park 2011 do for
// nonnegative least squares). Exchanging every infeasible variable at once is fast but can
// cycle: it did on 3 of 1,200 random positive definite QPs of 3 to 6 variables (and on 18 of
// 40,000 of 3 to 10 in a reviewer's search). Where the number of
// infeasible variables has not fallen below its best for `block_trials` exchanges in a row,
// only the infeasible variable of largest index is exchanged, which terminates on every
// problem with a positive definite reduced Hessian; once the count falls below its best, block
// exchanges resume.
#include <cstdint>
#include <functional>
#include <vector>

namespace pattern {

struct BoundPivotingOptions {
  int max_solves = 60;   // of the QP with a held set
  int block_trials = 3;  // block exchanges allowed without a new best count
  // Asked before each solve after the first: true stops pivoting there, without that solve
  // (a time limit: one step's pivoting on a 29k-bar piece ran 20 solves of seconds each).
  std::function<bool()> stop;
};

struct BoundPivotingResult {
  bool optimal = false;       // the last solve had no infeasible variable
  bool solve_failed = false;  // the callback could not solve
  bool stopped = false;       // options.stop said so; the last solve's set is not the one returned
  int solves = 0;
  int single_pivots = 0;  // exchanges by the backup rule
};

// `on_bound[i]`: variable i is held on its bound; it is updated in place, and on return holds
// the set of the last solve. `solve_and_find_infeasible(on_bound, infeasible)` solves the QP
// with that set held, then lists in `infeasible`, in increasing order, every variable that is
// infeasible: a free one past its bound, or a held one whose bound multiplier says it would
// leave the bound. It returns false where it could not solve (then pivoting stops).
BoundPivotingResult pivot_bounds(
    std::vector<std::uint8_t>& on_bound,
    const std::function<bool(const std::vector<std::uint8_t>& on_bound, std::vector<int>& infeasible)>&
        solve_and_find_infeasible,
    const BoundPivotingOptions& options = {});

}  // namespace pattern
