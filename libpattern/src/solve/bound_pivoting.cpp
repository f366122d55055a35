#include "pattern/solve/bound_pivoting.h"

namespace pattern {

BoundPivotingResult pivot_bounds(
    std::vector<std::uint8_t>& on_bound,
    const std::function<bool(const std::vector<std::uint8_t>& on_bound, std::vector<int>& infeasible)>&
        solve_and_find_infeasible,
    const BoundPivotingOptions& options) {
  BoundPivotingResult result;
  size_t best = on_bound.size() + 1;
  int trials_left = options.block_trials;
  std::vector<int> infeasible;
  while (result.solves < options.max_solves) {
    if (result.solves > 0 && options.stop && options.stop()) {
      result.stopped = true;
      return result;
    }
    infeasible.clear();
    ++result.solves;
    if (!solve_and_find_infeasible(on_bound, infeasible)) {
      result.solve_failed = true;
      return result;
    }
    if (infeasible.empty()) {
      result.optimal = true;
      return result;
    }
    // The last solve's set is the one returned: no exchange after the last allowed solve.
    if (result.solves == options.max_solves) break;
    if (infeasible.size() < best) {
      best = infeasible.size();
      trials_left = options.block_trials;
    } else if (trials_left > 0) {
      --trials_left;
    } else {
      infeasible = {infeasible.back()};
      ++result.single_pivots;
    }
    for (int i : infeasible) on_bound[static_cast<size_t>(i)] = !on_bound[static_cast<size_t>(i)];
  }
  return result;
}

}  // namespace pattern
