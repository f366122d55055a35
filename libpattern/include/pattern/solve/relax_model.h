// The rows of the relaxed-length problem (the paper's eq. 11-18), evaluated with their
// Jacobian. relax_lengths() solves them; they are public so that tests can check every row's
// Jacobian against finite differences.
//
// Unknowns are one value per bar (edge) of the whole garment: bar b of piece p is
// model.bar_offset[p] + e. In `strain` variables the value is eps_b; in `root` variables it is
// the paper's x_b with eps_b = x_b^2. The relaxed length is l0_b = l_b / (1 + eps_b).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

enum class RelaxMode {
  standard,  // "default": membrane pressure, exact flatness, LM-style convergence, eps >= 0
  paper,     // "paper": the paper as written (eq. 5, weighted least squares, x <- x + delta)
};
std::string_view to_string(RelaxMode mode);  // "default" or "paper"

enum class RowKind {
  equilibrium,     // eq. 12-13 (and eq. 6 at sewn nodes): a tangent component of the net bar force
  pressure,        // eq. 14: pressure at a pressure anchor minus its target
  strain_anchor,   // eps of a bar at a strain anchor minus its target
  region_pressure, // the area-weighted mean pressure over a pressure region minus its target
  developability,  // eq. 15: angle sum of relaxed lengths minus 2 pi at an interior vertex
  boundary_angle,  // eq. 8 violated: angle sum minus (2 pi - margin) at a boundary vertex (active set)
  triangle,        // eq. 16: l0_i + l0_j - l0_k - margin * l0_k for the longest side k (active set)
  sewn,            // eq. 17: x_b of a sewn bar (root variables only)
  damping,         // eq. 18: delta_b = 0, residual 0 (root variables only)
  smoothing,       // default mode: difference of the normal loads at the two ends of a bar
};
std::string_view to_string(RowKind kind);

enum class RelaxVariables { strain, root };

// sum coeff * values[bar]: a row linear in the strains (a LinearRow's, a node's pressure) at
// `values` (one per bar, any indexable type).
template <typename Values>
double linear_value(const std::vector<std::pair<int, double>>& coeffs, const Values& values) {
  double s = 0.0;
  for (const auto& [bar, c] : coeffs) s += c * values[bar];
  return s;
}

struct RelaxModelOptions {
  RelaxMode mode = RelaxMode::standard;
  double developability_weight = 5.0;  // paper: 5.0 on eq. 15 rows (and on active eq. 8 rows)
  // Relative slack kept in the triangle inequality (eq. 9, whose strict "> 0" needs one). Unset:
  // 1e-2 in paper mode, whose triangle rows join only once violated, so a relaxed triangle can
  // come as close to degenerate as the margin lets it, where the linearised angles of eq. 15
  // (derivatives of order 1 / sin) go wrong (docs/solver.md, "The triangle margin"); 1e-3 in
  // default mode, whose working set keeps a triangle row while its multiplier binds.
  std::optional<double> triangle_margin;
  // rad kept below 2 pi in the boundary angle rows (eq. 8, whose strict "< 2 pi" needs one).
  // Unset: 0 in paper mode, as written; 1e-3 in default mode, where a boundary vertex whose
  // row binds at 2 pi exactly lays its two boundary edges on each other, a slit whose pattern
  // touches itself (docs/solver.md item 19).
  std::optional<double> boundary_angle_margin;
  // Default mode: weight of the smoothing rows (0: none). See RelaxOptions::smoothing.
  double smoothing_weight = 0.0;
  // Fill RelaxModel::node_pressure_coeffs, for every node (the garment's pressure map).
  bool node_pressures = false;
};

struct RelaxModel {
  const Garment* garment = nullptr;
  RelaxMode mode = RelaxMode::standard;
  PressureModel pressure_model = PressureModel::membrane;  // eq. 5 in paper mode
  int bar_count = 0;
  std::vector<int> bar_offset;      // #pieces + 1
  std::vector<double> lengths;      // #bars, 3D lengths l_b, mm
  // #bars, the membrane widths (cotan dual lengths, 0 where clamped; PressureGeometry::widths),
  // mm: a bar of width 0 carries no force under the membrane model.
  std::vector<double> widths;
  std::vector<std::uint8_t> sewn;   // #bars
  std::vector<int> face_offset;     // #pieces + 1
  std::vector<std::array<int, 3>> face_bars;  // #faces (global): bar opposite corner k

  // Nodes: a vertex, or a group of sewn vertices (eq. 6).
  std::vector<std::vector<VertexRef>> nodes;
  std::vector<std::vector<int>> node_of;  // [piece][vertex] -> node
  std::vector<Vec3> node_normal;
  std::vector<std::array<Vec3, 2>> node_tangents;
  std::vector<double> node_area;  // mixed Voronoi, summed over members, mm^2

  // Rows linear in eps: residual = sum coeff * eps - target.
  struct LinearRow {
    RowKind kind = RowKind::equilibrium;
    std::vector<std::pair<int, double>> coeffs;  // (bar, coefficient), bars ascending
    double target = 0.0;
    double weight = 1.0;
    int node = -1;
    int anchor_piece = -1, anchor_index = -1;  // for anchor rows
    int region = -1;                           // for region rows: into Garment::pressure_regions
    // A region's mean row: a coefficient on every bar of the region, whose outer product would
    // make the normal equations dense there; the solves add it as a low-rank term instead
    // (low_rank_update.h). A region's evenness rows have a node and are sparse.
    bool dense() const { return kind == RowKind::region_pressure && node < 0; }
  };
  std::vector<LinearRow> linear_rows;
  // Node i's balance rows (tangent components c = 0, 1): build_relax_model puts them first, two
  // per node in the nodes' order.
  const LinearRow& balance_row(int node, int c) const { return linear_rows[2 * node + c]; }
  // The node's tangential traction (its two balance rows' values) at the strains `values`.
  template <typename Values>
  std::array<double, 2> traction(int node, const Values& values) const {
    return {linear_value(balance_row(node, 0).coeffs, values), linear_value(balance_row(node, 1).coeffs, values)};
  }
  // Unit-weight (paper eq. 22) equilibrium coefficients, for E_F in every mode: 2 per node.
  std::vector<std::array<std::vector<std::pair<int, double>>, 2>> paper_equilibrium;

  // Angle-sum rows, one per vertex of every piece (interior: developability; boundary: eq. 8).
  struct AngleRow {
    int piece = -1, vertex = -1;
    bool interior = true;
    std::vector<std::pair<int, int>> corners;  // (global face, corner 0..2)
  };
  std::vector<AngleRow> angle_rows;

  struct AnchorInfo {
    int piece = -1, index = -1, node = -1;
    AnchorTarget target = AnchorTarget::pressure;
    double value = 0.0;
    bool has_row = true;  // false where eq. 5 is undefined (kappa_H ~ 0)
    std::vector<std::pair<int, double>> pressure_coeffs;  // p = sum coeff * eps (model's pressure)
  };
  std::vector<AnchorInfo> anchors;
  struct RegionInfo {
    int region = -1;     // into Garment::pressure_regions
    double value = 0.0;  // Pa asked
    bool has_row = true; // false where the model is undefined at every vertex it holds
    int nodes = 0;       // the nodes its mean is over
    int undefined_nodes = 0;  // the nodes it holds where the model is undefined (eq. 5 at kappa_H ~ 0)
    double area = 0.0;   // mm^2, the areas its mean is weighted by
    std::vector<std::pair<int, double>> pressure_coeffs;  // mean pressure = sum coeff * eps
  };
  std::vector<RegionInfo> regions;  // one per Garment::pressure_regions, in order
  // With RelaxModelOptions::node_pressures, #nodes: the node's pressure under the model as
  // (bar, coefficient) on the strains, as an anchor's; nullopt where the model is undefined
  // there (eq. 5 at kappa_H about 0, or a node without area). Empty otherwise.
  std::vector<std::optional<std::vector<std::pair<int, double>>>> node_pressure_coeffs;
  double anchor_weight = 1.0;        // N_v(M) / N_v(Gamma), each pressure region counted as one anchor
  double developability_weight = 5.0;
  double triangle_margin = 1e-3;
  double boundary_angle_margin = 1e-3;  // rad
  std::vector<std::string> warnings;
};

// Builds the rows' geometry. Pieces must have topology, edge kinds and snapped anchors.
// Throws Error(bad_mesh) for a piece with no faces, Error(internal) for inconsistent sizes.
RelaxModel build_relax_model(const Garment& garment, const RelaxModelOptions& options);

struct RowEvaluation {
  Eigen::VectorXd residual;  // unweighted
  Eigen::VectorXd weight;    // row weights (the paper multiplies both sides by them)
  std::vector<RowKind> kinds;
  std::vector<int> where;    // linear row index, angle row index or face, or bar
  Eigen::SparseMatrix<double> jacobian;  // d residual / d value, #rows by #bars
};

// Relaxed lengths for values in the given variables.
std::vector<double> relaxed_lengths(const RelaxModel& model, const Eigen::VectorXd& values, RelaxVariables vars);

// Angle sum of the relaxed lengths at every angle row.
std::vector<double> relaxed_angle_sums(const RelaxModel& model, const std::vector<double>& rest);

// Which rows evaluate_rows emits, and whether it builds their Jacobian.
enum class InequalityRows {
  violated,  // eq. 8 / eq. 9 violated (a triangle within the margin counts as violated)
  all,       // every row, holding or not (residual as is)
};
struct RowSelection {
  bool linear_rows = true;  // equilibrium, pressure and strain-anchor rows
  InequalityRows boundary_angle_rows = InequalityRows::violated;
  InequalityRows triangle_rows = InequalityRows::violated;
  // Without it `jacobian` is left empty: a merit or flatness test reads residuals only, and the
  // Jacobian is most of the cost (every line-search trial evaluates the rows).
  bool jacobian = true;
};

// The flatness rows only (developability, every boundary-angle row, the triangle rows asked
// for): what a working set or a flatness test reads.
inline RowSelection flatness_rows(InequalityRows triangle_rows, bool jacobian) {
  RowSelection s;
  s.linear_rows = false;
  s.boundary_angle_rows = InequalityRows::all;
  s.triangle_rows = triangle_rows;
  s.jacobian = jacobian;
  return s;
}

// Evaluates the rows at `values`: the linear rows, the developability rows of interior
// vertices, the boundary-angle and triangle rows `selection` asks for and, in root variables,
// one sewn or damping row per bar. Keeping rows that hold lets a working set keep a row that
// holds (default mode's sticky rows) and tests follow a row across perturbations.
RowEvaluation evaluate_rows(const RelaxModel& model, const Eigen::VectorXd& values, RelaxVariables vars,
                            const RowSelection& selection = {});

// Sum over angle rows r of multipliers[r] * (Hessian of row r's angle sum by eps), #bars by
// #bars, in strain variables: the constraint-curvature term of the Lagrangian's Hessian that
// Gauss-Newton leaves out. `multipliers` has one entry per model.angle_rows (0 for rows that are
// not constraints). It is a sum of 3 x 3 blocks, one per face with a weighted corner, kept
// apart so that a share of their negative curvature can be cut without computing them again.
struct AngleSumCurvature {
  int bar_count = 0;
  std::vector<std::array<int, 3>> bars;  // each block's face bars
  std::vector<Eigen::Matrix3d> blocks;
};
AngleSumCurvature angle_sum_curvature(const RelaxModel& model, const Eigen::VectorXd& eps,
                                      const std::vector<double>& multipliers);
// The blocks summed, each keeping only `negative_kept` of its negative eigenvalues (0: its
// positive semidefinite part; docs/solver.md item 18).
Eigen::SparseMatrix<double> assemble_curvature(const AngleSumCurvature& curvature, double negative_kept = 1.0);
// angle_sum_curvature, assembled.
Eigen::SparseMatrix<double> angle_sum_hessian(const RelaxModel& model, const Eigen::VectorXd& eps,
                                              const std::vector<double>& multipliers,
                                              double negative_kept = 1.0);

// The same term for triangle rows, which is diagonal: a side's rest length l / (1 + eps) has
// second derivative 2 l / (1 + eps)^3. Adds multiplier * coefficient * that to `diagonal` for
// each (face, multiplier) of `rows`, in their order, the coefficients those of the face's row
// in evaluate_rows (1, 1 and -(1 + triangle_margin) on its longest side); a negative term times
// `negative_kept`.
void add_triangle_row_curvature(const RelaxModel& model, const Eigen::VectorXd& eps,
                                const std::vector<std::pair<int, double>>& rows, Eigen::VectorXd& diagonal,
                                double negative_kept = 1.0);

}  // namespace pattern
