// What relax.cpp and relax_default.cpp share. Private to src/solve.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "pattern/solve/relax_model.h"

namespace pattern::relax_detail {

using Clock = std::chrono::steady_clock;

// options.max_seconds, counted from the start of relax_lengths.
struct Deadline {
  std::optional<Clock::time_point> at;
  bool passed() const { return at && Clock::now() >= *at; }
};

// A bar below this strain counts as slack: paper mode's x^2 and the interior-point method's
// barrier only approach zero (the barrier leaves slack bars small but positive).
constexpr double slack_strain = 1e-9;

// How far one flatness row is from holding: |defect| at an interior vertex, the excess of a
// boundary angle sum over 2 pi (eq. 8), the shortfall of a triangle inequality (eq. 9, with the
// margin); 0 for other rows.
inline double flatness_row_violation(RowKind kind, double residual) {
  if (kind == RowKind::developability) return std::abs(residual);
  if (kind == RowKind::boundary_angle) return std::max(0.0, residual);
  if (kind == RowKind::triangle) return std::max(0.0, -residual);
  return 0.0;
}

}  // namespace pattern::relax_detail
