// What relax.cpp and relax_default.cpp share. Private to src/solve.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/SparseCore>

#include "pattern/solve/relax_model.h"

namespace pattern::relax_detail {

using Clock = std::chrono::steady_clock;

// options.max_seconds, counted from the start of relax_lengths.
struct Deadline {
  std::optional<Clock::time_point> at;
  bool passed() const { return at && Clock::now() >= *at; }
};

// The bars no step may move: sewn bars (unstretched, Assumption 5) and strain-anchored ones,
// whose strain is given. One entry per bar.
inline std::vector<std::uint8_t> held_bars(const RelaxModel& model) {
  std::vector<std::uint8_t> held(model.sewn.begin(), model.sewn.end());
  for (const auto& row : model.linear_rows)
    if (row.kind == RowKind::strain_anchor) held[static_cast<size_t>(row.coeffs[0].first)] = 1;
  return held;
}

// The pressure a uniform strain of 1 on every bar that is not sewn would give a pressure row
// (an anchor's, a region's), Pa: a uniform start meets its target at target / reach.
inline double uniform_reach(const RelaxModel& model, const std::vector<std::pair<int, double>>& coeffs) {
  double c = 0;
  for (const auto& [b, v] : coeffs) c += model.sewn[b] ? 0.0 : v;
  return c;
}

// `m` with the rows `drop` marks removed from its pattern, not zeroed: a zero kept in the pattern
// would keep a dense row's block in the normal equations' product (LinearRow::dense).
inline Eigen::SparseMatrix<double> without_rows(Eigen::SparseMatrix<double> m, const std::vector<std::uint8_t>& drop) {
  m.prune([&](Eigen::Index r, Eigen::Index, double) { return !drop[static_cast<size_t>(r)]; });
  return m;
}

// A bar below this strain counts as slack: paper mode's x^2 and the interior-point method's
// barrier only approach zero (the barrier leaves slack bars small but positive).
constexpr double slack_strain = 1e-9;

// How far one flatness row is from holding: |defect| at an interior vertex, the excess of a
// boundary angle sum over 2 pi less the model's boundary_angle_margin (eq. 8), the shortfall of
// a triangle inequality (eq. 9, with the margin); 0 for other rows.
inline double flatness_row_violation(RowKind kind, double residual) {
  if (kind == RowKind::developability) return std::abs(residual);
  if (kind == RowKind::boundary_angle) return std::max(0.0, residual);
  if (kind == RowKind::triangle) return std::max(0.0, -residual);
  return 0.0;
}

}  // namespace pattern::relax_detail
