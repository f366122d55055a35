// Material calibration from measured cylinder rows (radius, pressure, strain), e.g. the FEA
// table of the paper (Table 2).
#pragma once

#include <vector>

namespace pattern {

struct CalibrationRow {
  double radius = 0;    // mm
  double pressure = 0;  // Pa
  double strain = 0;    // hoop strain eps
};

// The paper's Table 2 (FEA of neoprene cylinders), in its order.
const std::vector<CalibrationRow>& paper_fea_table();

struct CalibrationResult {
  double value = 0;  // the fitted stiffness (N/m) or s
  std::vector<double> predicted_strain;   // per row
  std::vector<double> relative_residual;  // per row, (predicted - measured) / measured
  double max_relative_residual = 0;
};

// Fits the membrane stiffness k (N/m) of Laplace's law on a cylinder, eps = p R / k (p in Pa,
// R in mm, hence a factor 1/1000), by least squares on the strains. Throws Error(bad_usage) for
// no rows, or a row with a non-positive radius or strain.
CalibrationResult calibrate_membrane_stiffness(const std::vector<CalibrationRow>& rows);

// Fits the paper's s of eq. 5, p = s C eps, with C = sum (-t.n) theta / (2 pi kappa_H) evaluated
// at a mid-height vertex of a generated cylinder of each row's radius at the given edge length
// (alternating diagonals), every bar at the same strain. s depends on the edge length: C is
// proportional to it (docs/solver.md).
CalibrationResult calibrate_paper_s(const std::vector<CalibrationRow>& rows, double edge_length);

// C of eq. 5 for a cylinder of `radius` at `edge_length` (see calibrate_paper_s), mm.
double paper_cylinder_coefficient(double radius, double edge_length);

}  // namespace pattern
