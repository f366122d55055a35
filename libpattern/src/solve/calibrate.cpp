#include "pattern/solve/calibrate.h"

#include <cmath>
#include <string>

#include "pattern/error.h"
#include "pattern/mesh/generate.h"
#include "pattern/solve/pressure.h"

namespace pattern {
namespace {

void check_rows(const std::vector<CalibrationRow>& rows) {
  if (rows.empty())
    throw Error(ErrorCode::bad_usage, "calibrate: no rows given", "give rows as radius,pressure,strain");
  for (size_t i = 0; i < rows.size(); ++i) {
    const CalibrationRow& r = rows[i];
    if (!(r.radius > 0) || !(r.strain > 0) || !std::isfinite(r.pressure) || !std::isfinite(r.radius) ||
        !std::isfinite(r.strain))
      throw Error(ErrorCode::bad_usage,
                  "calibrate: row " + std::to_string(i + 1) + " needs a positive radius and a positive strain",
                  "give rows as radius_mm,pressure_pa,strain, e.g. 64.75,50,0.3225");
  }
}

// Fits eps_i = x_i / value by least squares in eps: 1/value = sum x eps / sum x^2.
CalibrationResult fit(const std::vector<CalibrationRow>& rows, const std::vector<double>& x) {
  double sxe = 0, sxx = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    sxe += x[i] * rows[i].strain;
    sxx += x[i] * x[i];
  }
  if (!(sxe > 0))
    throw Error(ErrorCode::bad_usage, "calibrate: the rows give no positive stiffness",
                "pressures and strains must be positive together");
  CalibrationResult out;
  out.value = sxx / sxe;
  for (size_t i = 0; i < rows.size(); ++i) {
    const double predicted = x[i] / out.value;
    out.predicted_strain.push_back(predicted);
    out.relative_residual.push_back((predicted - rows[i].strain) / rows[i].strain);
    out.max_relative_residual = std::max(out.max_relative_residual, std::abs(out.relative_residual.back()));
  }
  return out;
}

}  // namespace

const std::vector<CalibrationRow>& paper_fea_table() {
  static const std::vector<CalibrationRow> rows = {
      {64.75, 150, 0.9675}, {64.75, 100, 0.6450}, {64.75, 50, 0.3225},
      {54.75, 150, 0.8176}, {54.75, 100, 0.5450}, {54.75, 50, 0.2725},
  };
  return rows;
}

CalibrationResult calibrate_membrane_stiffness(const std::vector<CalibrationRow>& rows) {
  check_rows(rows);
  std::vector<double> tension;  // N/m = Pa * mm / 1000
  for (const auto& r : rows) tension.push_back(r.pressure * r.radius / 1000.0);
  return fit(rows, tension);
}

double paper_cylinder_coefficient(double radius, double edge_length) {
  CylinderSpec spec;
  spec.radius = radius;
  spec.edge_length = edge_length;
  spec.height = 4 * edge_length;
  const TriangleMesh mesh = make_cylinder_tube(spec);
  const Topology topo = build_topology(mesh, "calibration cylinder");
  const std::vector<double> unit(topo.edge_count(), 1.0);
  const auto p = paper_pressures(mesh, topo, unit, 1.0);
  // The vertex at mid-height on the first generator.
  int best = -1;
  double best_d = 1e300;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    if (topo.is_boundary_vertex[v] || !p[v]) continue;
    const double d = std::abs(mesh.positions[v].z() - spec.height / 2) + std::abs(mesh.positions[v].y());
    if (mesh.positions[v].x() > 0 && d < best_d) {
      best_d = d;
      best = v;
    }
  }
  if (best < 0)
    throw Error(ErrorCode::internal, "calibrate: no interior vertex on the calibration cylinder", "report this");
  return *p[best];
}

CalibrationResult calibrate_paper_s(const std::vector<CalibrationRow>& rows, double edge_length) {
  check_rows(rows);
  if (!(edge_length > 0))
    throw Error(ErrorCode::bad_usage, "calibrate: the edge length must be positive", "give it in mm, e.g. 8");
  std::vector<double> x;  // eps = p / (s C)  ->  x = p / C
  for (const auto& r : rows) x.push_back(r.pressure / paper_cylinder_coefficient(r.radius, edge_length));
  return fit(rows, x);
}

}  // namespace pattern
