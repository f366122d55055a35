// The relaxed-length solver (stage solve.relax): for every bar of the garment, the relaxed
// (cut) length l0 = l / (1 + eps) such that the bars' forces balance in the tangent planes
// (eq. 3 and 6), the anchors get their pressure (eq. 5, or the membrane model) or strain, the
// sewn-boundary bars stay unstretched (Assumption 5), and the relaxed lengths lay flat
// (eq. 7-9). docs/solver.md describes both modes and what was measured.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/garment.h"
#include "pattern/solve/relax_model.h"
#include "pattern/solve/sparse_cholesky.h"

namespace pattern {

// Default mode: how the bounds eps >= 0 are kept.
enum class BoundMethod {
  // An active set, found for each step's QP by bound pivoting (bound_pivoting.h); where its
  // multiplier solve breaks down three times in a row, or it stalls, the solve goes on by the
  // interior-point method.
  active_set,
  // The interior-point method (a barrier on the bounds) from the first iteration: for a garment
  // most of whose bars are slack. Slower where few are: on the 4 mm FEA cylinders it stopped at
  // 500 iterations or failed (sixth session).
  interior_point,
};

// Default mode: how the KKT step's multipliers solve (G M^-1 G') lambda = rhs, a system that is
// inconsistent where the working set's rows depend on the free bars (docs/solver.md item 27).
enum class MultiplierSolve {
  // Conjugate gradients, stopped where they stall (conjugate_gradients.h); where they diverge
  // the dependent rows are dropped, and their unbalanced multipliers count as breakdowns that
  // send a stuck active set on by the interior-point method.
  conjugate_gradients,
  // MINRES (minimum_residual.h): the residual never grows, and an inconsistent system ends at a
  // least-squares solution. On the tights scene 105 iterations against 158, 191 s against
  // 556 s; the liner, the 16 real-mesh cases and bench_friction the same to rounding; but on
  // the sewn saddles 448 of 480 converge against 450 (two 10 mm ones cycled or stood still,
  // not flat, until a rule switched such solves to the interior-point method), and the 16 mm
  // tights' warm-started second solve gives up (docs/solver.md item 27).
  minres,
};

std::string_view to_string(MultiplierSolve solve);  // "conjugate_gradients" or "minres", as the scene spells it

// Default mode: where the iteration starts.
enum class RelaxStart {
  // The uniform strain that meets the pressure anchors on average (0 without anchors).
  uniform,
  // Each piece's `strains` (Piece::strains), as an earlier solve left them or split_piece
  // carried them over to a split's parts: a garment solved again after a small change (a
  // split's new seam) starts next to its last optimum instead of from nothing. Sewn bars and
  // strain anchors' bars start at their fixed values all the same; a piece whose strains do
  // not match its edges, and a value that is not finite, start uniform; a negative one at 0.
  // The strains are taken by count alone: set them from a solve of this garment's meshes.
  piece_strains,
};

// RelaxOptions::rest_metric_smoothing where it is unset and the garment has friction.
inline constexpr double rest_metric_smoothing_with_friction = 0.005;

struct RelaxOptions {
  RelaxMode mode = RelaxMode::standard;
  BoundMethod bounds = BoundMethod::active_set;
  MultiplierSolve multipliers = MultiplierSolve::conjugate_gradients;
  int max_iterations = 500;
  // Stop when ||delta||^2 < tolerance. Unset: 1e-5 in paper mode (the paper's), 1e-12 in default.
  std::optional<double> tolerance;
  double developability_weight = 5.0;  // paper mode: weight of eq. 15 rows
  // Paper mode: the initial x_b = sqrt(initial_strain) on every non-sewn bar (sewn bars start
  // at 0). Unset: the uniform strain that meets the anchors' targets on average (for pressure
  // anchors, target / sum of the row's coefficients), or 0.05 with no anchors. x = 0 itself is
  // a stationary point of the paper's iteration (every Jacobian entry is 2 x), so it is never
  // the start.
  std::optional<double> initial_strain;
  // Default mode's start (paper mode starts from initial_strain whatever this says). Where a
  // solve from piece_strains gives up, it is solved again from the uniform start, and from
  // there on as a fresh solve (the capped start where that gives up too).
  RelaxStart start = RelaxStart::uniform;
  CholeskyBackend backend = CholeskyBackend::automatic;
  // Default mode: the floor of the Levenberg-Marquardt damping, relative to the mean diagonal
  // of the least-squares normal matrix. It holds the directions no row determines (bars that
  // carry no force and no flatness condition) where the iteration put them. Where the objective
  // has fallen below 1e-6 of its start (an optimum that meets every row), the active-set phase
  // lets the damping fall to a thousandth of it until the objective stops falling.
  double regularization = 1e-7;
  // Default mode: weight of the smoothing rows, which ask neighbouring vertices for the same
  // normal load (relative to the equilibrium rows, whose weight is 1). Tangent equilibrium and
  // flatness do not determine the strain everywhere (a tube with one anchor balances with any
  // hoop strain linear along its axis); the smoothing picks the most even pressure. 0 turns it off.
  double smoothing = 0.1;
  // Default mode: weight of the rows asking each two triangles that share a bar for the same
  // rest metric (rest_metric_smoothing.h), relative to the traction a strain jump as large
  // would leave. Bars of membrane width 0 carry no force, so balance and pressure leave their
  // triangles' shear open; these rows pick the least sheared rest shape. A uniform scaling, or
  // an even stretch of a cylinder (Laplace's law), makes them zero; a cone stretched evenly
  // around does not. Unset: 0.005 where the garment has friction
  // (whose cones hold the tangential balance only weakly, so that the shear is nearly free),
  // 0 otherwise (docs/solver.md, "The rest metric's smoothness"). 0 turns them off.
  std::optional<double> rest_metric_smoothing;
  // Default mode, where the garment's material has friction: the weight of the friction cones'
  // rows (friction_cone.h), relative to the frictionless balance rows' 1. At 1 a friction that
  // tends to 0 gives the frictionless garment back; raised, the cones outweigh evenness and the
  // smoothing, but so would the frictionless balance weighted alike (docs/solver.md, "Friction").
  double friction_weight = 1.0;
  // Default mode, with friction: the weight of the frictionless balance rows kept beside the
  // cones. Inside a cone nothing else asks the traction to be small, so without them the solve
  // spends all the friction there is (every vertex ends on its cone's edge, at the point of
  // slipping) and, the cone being round, leaves the traction's direction free there, which
  // stalled the solves of a tapered sleeve at 500 iterations. 0: the cones alone.
  double friction_margin = 0.1;
  // Default mode: the largest angle defect (rad) at which the relaxed lengths count as flat.
  double flatness_tolerance = 1e-11;
  // Stop iterating after this many seconds of wall time (result.time_limited). A time-limited
  // result depends on the machine's speed, so it is not bit-reproducible. Unset: no limit.
  std::optional<double> max_seconds;
};

struct RelaxIteration {
  double delta_norm2 = 0;     // ||delta||^2 of the step taken (in the mode's variables)
  double residual_norm2 = 0;  // ||b_a||^2 + ||b_i||^2 (paper: weighted rows; default: weighted objective rows)
  double max_angle_defect = 0;  // rad, over interior vertices, before the step
  double step = 1.0;            // paper mode: 1; default mode: the step's Levenberg-Marquardt damping
  int bars_at_zero = 0;  // default mode: bars held at eps = 0 by the bound, or below 1e-9 in the interior-point mode
  // Default mode, KKT phase: the largest violation of first-order optimality (gradient plus
  // multipliers times the constraint gradients, on free bars; its negative part on bars at
  // the bound), relative to the gradient at the first KKT iteration. -1 where not computed.
  double stationarity = -1;
  // Default mode after the switch to the interior-point method: the barrier parameter theta
  // (mu relative to |gradient| x mean strain); 0 before it.
  double barrier = 0;
  // Default mode: the solves of the step's QP that bound pivoting took (bound_pivoting.h; 1 in
  // the interior-point mode, 0 in paper mode), and whether the step was cut short by an
  // inequality row outside the working set, which then joined it (the ratio test).
  int qp_solves = 0;
  bool blocked = false;
  // Default mode: the line search's step length (0 where no step was taken), the flatness
  // rows of the working set, the second-order corrections the taken step needed, and how
  // often the damping was raised within the iteration because the damped system was not
  // positive definite (each a factorisation more).
  double step_length = 0;
  int working_rows = 0;
  int corrections = 0;
  int damping_raises = 0;
  int rows_joined = 0;
  // Default mode: the share of the flatness rows' negative curvature the step's matrix kept
  // (1, 0.9, 0.5 or 0), and how many shares were tried and refused before it
  // (docs/solver.md item 18).
  double curvature_kept = 1.0;
  int curvature_cuts = 0;
  // Default mode: the working set's rows the step's multiplier solve dropped as dependent on
  // the free bars, where conjugate gradients on all of them diverged (docs/solver.md item 21).
  int rows_dropped = 0;
};

struct RelaxMetrics {
  std::optional<double> E_P;           // eq. 21, Pa (absent without pressure anchors)
  std::optional<double> E_P_relative;  // E_P / mean |p0|
  double E_F = 0;           // eq. 22: sum over nodes of the squared tangent components of sum t_e eps_e
  // E_F does not scale: it grows with the node count and the square of the strain. This is its
  // size-free form, sqrt(E_F / nodes) / mean strain of the piece's non-sewn bars: the RMS
  // tangent residual per node relative to the strain level (0 where there is no strain).
  double E_F_relative = 0;
  int equilibrium_nodes = 0;  // the nodes E_F sums over: E_F / this is its mean per node
  double equilibrium_rms = 0;  // RMS of the mode's equilibrium rows (Pa for membrane forces)
  double E_theta_mean = 0;  // eq. 23, rad, over interior vertices
  double E_theta_max = 0;   // eq. 24, rad
  double strain_min = 0, strain_mean = 0, strain_max = 0;
  int bars = 0;
  int bars_at_zero = 0;  // eps < 1e-9 (the bound's exact zeros, and the barrier's small positive strains)
  int interior_vertices = 0;
  // The least mean area stretch any flat tensile pattern of the piece needs (area_stretch_bound.h);
  // absent for a piece without boundary.
  std::optional<double> area_stretch_bound;
};

struct AnchorResult {
  int index = -1;   // into Piece::anchors
  int vertex = -1;
  AnchorTarget target = AnchorTarget::pressure;
  double value = 0;                 // asked
  std::optional<double> achieved;   // pressure (Pa) or mean strain of its bars; absent if undefined
};

struct PieceRelaxResult {
  std::string name;
  std::vector<double> rest_lengths;  // #E, mm
  std::vector<double> strains;       // #E, eps = l / l0 - 1
  RelaxMetrics metrics;
  std::vector<AnchorResult> anchors;
};

// A pressure region (Garment::pressure_regions) as solved.
struct RegionResult {
  int index = -1;  // into Garment::pressure_regions
  std::string name;
  double value = 0;                // Pa asked, the region's mean
  std::optional<double> achieved;  // Pa, the mean under the solve's strains; absent if undefined
  int nodes = 0;                   // the nodes the mean is over (a sewn node once)
  int undefined_nodes = 0;         // left out, where eq. 5 is undefined
  double area = 0;                 // mm^2
};

// Where no tensile solution exists, or an anchor cannot be honoured.
struct RelaxDiagnosis {
  // "undefined_pressure", "pressure_not_reached", "concave_anchor", "region_not_reached",
  // "needs_compression", "needs_cut", "force_free_shear"
  std::string kind;
  int piece = -1, vertex = -1, anchor = -1;
  std::string message;
  int region = -1;  // region_not_reached: into Garment::pressure_regions
};

struct RelaxResult {
  RelaxMode mode = RelaxMode::standard;
  PressureModel pressure_model = PressureModel::membrane;
  // The friction coefficient the balance was solved with (friction_cone.h); 0: frictionless.
  double friction = 0.0;
  // The weight of the rest metric's rows the solve used (rest_metric_smoothing.h); 0: none.
  double rest_metric_smoothing = 0.0;
  std::vector<PieceRelaxResult> pieces;  // in garment order
  std::vector<RelaxIteration> history;
  int iterations = 0;
  bool converged = false;
  // Default mode: not converged, but flat and no longer moving (the objective unchanged to 1e-7
  // over 15 iterations, every step below the tolerance): the best tensile compromise the
  // iteration finds. The history's last stationarity says how far from optimal it is.
  bool stalled = false;
  // Stopped by options.max_seconds: the iteration, or default mode's Gauss-Newton on flatness
  // alone after it (restored_flat), which then leaves the lengths as the iteration left them.
  bool time_limited = false;
  // Default mode: the iteration ended neither converged nor stalled, and not flat, so the
  // relaxed lengths were replaced by the nearest conformally flat tensile ones
  // (tensile_conformal_flatten): a pattern that can be cut, whose balance and pressures are
  // only the compromise the metrics report.
  bool projected_flat = false;
  // Default mode: where that projection could not keep the lengths in tension, they were made
  // flat by Gauss-Newton steps on the flatness rows alone from the last iterate instead
  // (restore_flatness.h), with a warning.
  bool restored_flat = false;
  // Default mode: the index in `history` of the first iteration that kept the bounds eps >= 0
  // by a barrier instead of the active set, because the active set's multiplier solve broke
  // down three KKT iterations in a row or the active set stalled; 0 where `bounds` asked for the
  // barrier from the start; -1 where none did. (After a stall the result may still be the
  // stalled iterate, with a warning, where the barrier phase did not do better.)
  int interior_point_from = -1;
  double tolerance = 0;
  double final_delta_norm2 = 0;
  double final_residual_norm2 = 0;
  double initial_strain = 0;  // paper mode: the start; default mode: the uniform start
  // Default mode: the bars that started from the pieces' strains (RelaxStart::piece_strains),
  // the fixed ones not counted, in the solve that gave this result; 0 for a uniform start
  // (also where a given start gave up and a uniform one replaced it).
  int bars_started_from_strains = 0;
  double seconds = 0;
  double E_F = 0;       // eq. 22 over the whole garment, each sewn node counted once
  int equilibrium_nodes = 0;  // the garment's nodes, each sewn node once
  std::string backend;  // which sparse Cholesky ran
  std::vector<std::string> warnings;
  std::vector<RelaxDiagnosis> diagnoses;
  std::vector<RegionResult> regions;  // one per Garment::pressure_regions
};

// Solves the whole garment at once (sewn nodes couple pieces). Throws Error(bad_mesh) or
// Error(internal) for unusable input, Error(solver_failed) when no Cholesky backend can factorise
// the system; "did not converge" and infeasibility are data in the result. Every number in the
// result is finite.
RelaxResult relax_lengths(const Garment& garment, const RelaxOptions& options);

}  // namespace pattern
