#include "pattern/solve/relax.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/solve/area_stretch_bound.h"
#include "pattern/solve/cetm.h"
#include "pattern/solve/friction_cone.h"
#include "pattern/solve/low_rank_update.h"
#include "solve/relax_default.h"
#include "solve/restore_flatness.h"

namespace pattern {

std::string_view to_string(MultiplierSolve solve) {
  switch (solve) {
    case MultiplierSolve::conjugate_gradients: return "conjugate_gradients";
    case MultiplierSolve::minres: return "minres";
  }
  return "?";
}
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;
constexpr double two_pi = 2.0 * std::numbers::pi;
using relax_detail::Clock;
using relax_detail::Deadline;
using relax_detail::flatness_row_violation;
using relax_detail::GaveUp;
using relax_detail::held_bars;
using relax_detail::NonlinearTerms;
using relax_detail::slack_strain;
using relax_detail::solve_default;
using relax_detail::uniform_reach;
using relax_detail::without_rows;

SpMat weighted_normal_matrix(const SpMat& j, const Vec& w) {
  const SpMat wj = w.asDiagonal() * j;
  SpMat n = SpMat(wj.transpose()) * wj;
  n.makeCompressed();
  return n;
}

// Paper mode: x <- x + delta with delta from the normal equations of eq. 19 (eq. 20).
void solve_paper(const RelaxModel& model, const RelaxOptions& options, const Deadline& deadline, RelaxResult& result,
                 Vec& eps) {
  const int nb = model.bar_count;
  double eps0 = 0.05;
  if (options.initial_strain) {
    eps0 = *options.initial_strain;
  } else {
    double sum = 0;
    int count = 0;
    for (const auto& a : model.anchors) {
      if (a.target == AnchorTarget::strain) {
        sum += a.value;
        ++count;
      } else if (const double c = uniform_reach(model, a.pressure_coeffs); a.has_row && c > 0 && a.value > 0) {
        sum += a.value / c;
        ++count;
      }
    }
    for (const auto& r : model.regions)
      if (const double c = uniform_reach(model, r.pressure_coeffs); r.has_row && c > 0 && r.value > 0) {
        sum += r.value / c;
        ++count;
      }
    if (count > 0 && sum > 0) eps0 = sum / count;
  }
  if (!(eps0 > 0) || !std::isfinite(eps0)) eps0 = 0.05;
  result.initial_strain = eps0;
  Vec x(nb);
  for (int b = 0; b < nb; ++b) x[b] = model.sewn[b] ? 0.0 : std::sqrt(eps0);

  SparseCholesky cholesky(options.backend);
  result.tolerance = options.tolerance.value_or(1e-5);
  for (int it = 0; it < options.max_iterations; ++it) {
    if (deadline.passed()) {
      result.time_limited = true;
      break;
    }
    const RowEvaluation ev = evaluate_rows(model, x, RelaxVariables::root);
    const Vec wr = ev.weight.cwiseProduct(ev.residual);
    const Vec rhs = -(SpMat(ev.jacobian.transpose()) * ev.weight.cwiseProduct(wr));
    // A region's mean row is dense: its outer product joins by Woodbury (low_rank_update.h),
    // the normal matrix holding the other rows (the damping rows keep it positive definite).
    std::vector<int> dense;
    std::vector<std::uint8_t> is_dense(ev.kinds.size(), 0);
    for (size_t i = 0; i < ev.kinds.size(); ++i)
      if (ev.kinds[i] == RowKind::region_pressure && model.linear_rows[ev.where[i]].dense()) {
        dense.push_back(static_cast<int>(i));
        is_dense[i] = 1;
      }
    if (dense.empty())
      cholesky.factorize(weighted_normal_matrix(ev.jacobian, ev.weight), "paper-mode normal equations (eq. 20)");
    else
      cholesky.factorize(weighted_normal_matrix(without_rows(ev.jacobian, is_dense), ev.weight),
                         "paper-mode normal equations (eq. 20)");
    LowRankUpdate dense_rows;
    if (!dense.empty()) {
      const SpMat jt = ev.jacobian.transpose();
      Eigen::MatrixXd u(nb, static_cast<int>(dense.size()));
      for (size_t j = 0; j < dense.size(); ++j) u.col(static_cast<int>(j)) = Vec(jt.col(dense[j])) * ev.weight[dense[j]];
      if (!dense_rows.prepare(u, [&](const Vec& v) { return cholesky.solve(v); }))
        throw Error(ErrorCode::solver_failed,
                    "paper-mode normal equations (eq. 20) with the pressure regions' mean rows are not positive definite",
                    "check the regions' pressures are finite, or solve in default mode");
    }
    const Vec delta = dense_rows.correct(cholesky.solve(rhs));
    RelaxIteration rec;
    rec.residual_norm2 = wr.squaredNorm();
    rec.delta_norm2 = delta.squaredNorm();
    for (size_t i = 0; i < ev.kinds.size(); ++i)
      if (ev.kinds[i] == RowKind::developability)
        rec.max_angle_defect = std::max(rec.max_angle_defect, std::abs(ev.residual[i]));
    if (!delta.allFinite())
      throw Error(ErrorCode::solver_failed, "paper-mode step is not finite at iteration " + std::to_string(it + 1),
                  "the mesh may have degenerate triangles; validate it first");
    x += delta;
    result.history.push_back(rec);
    result.iterations = it + 1;
    result.backend = cholesky.backend_name();
    if (rec.delta_norm2 < result.tolerance) {
      result.converged = true;
      break;
    }
  }
  const RowEvaluation ev = evaluate_rows(model, x, RelaxVariables::root);
  result.final_residual_norm2 = ev.weight.cwiseProduct(ev.residual).squaredNorm();
  result.final_delta_norm2 = result.history.empty() ? 0.0 : result.history.back().delta_norm2;
  eps = x.cwiseProduct(x);
}

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

// What made a default-mode solve give up, for the warning of the second attempt.
std::string describe(GaveUp why) {
  switch (why) {
    case GaveUp::unfactorisable: return "no damping factorised its system";
    case GaveUp::no_progress: return "the interior-point method's steps died out short of flatness";
    case GaveUp::refused_at_cap: return "every step was refused at the damping's cap";
    case GaveUp::start_not_lowered: return "the capped start was no lower";
    case GaveUp::no: break;
  }
  return "it did not give up";
}

// The largest violation of flatness over every flatness row (flatness_row_violation).
double flatness_violation(const RelaxModel& model, const Vec& eps) {
  const RowEvaluation ev = evaluate_rows(model, eps, RelaxVariables::strain, flatness_rows(InequalityRows::all, false));
  double worst = 0;
  for (size_t i = 0; i < ev.kinds.size(); ++i)
    worst = std::max(worst, flatness_row_violation(ev.kinds[i], ev.residual[static_cast<int>(i)]));
  return worst;
}

// Default mode, where the iteration ended without flat lengths (iteration or time limit, or it
// gave up): the nearest conformally flat tensile lengths of the last iterate, so that the
// pattern can still be cut; failing that, and only where the iterate is far from flat (a failed
// iteration, not one stopped on its way), those of the 3D surface. Both must keep the strain
// anchors. Failing both, Gauss-Newton on flatness alone from the last iterate
// (restore_flatness). Returns whether it replaced `eps`.
bool make_flat_tensile(const RelaxModel& model, const RelaxOptions& options, const Deadline& deadline,
                       RelaxResult& result, Vec& eps, double violation_before) {
  // Measured on the 10k-face FEA cylinder stopped at 40 iterations: nearly flat, its own
  // projection lengthened sewn-side bars, and the 3D surface (zero strain, flat because the
  // cylinder is developable) would have thrown the whole answer away.
  constexpr double far_from_flat = 1e-3;  // rad
  std::string failure;
  for (int from = 0; from < 2; ++from) {
    if (from == 1 && !(violation_before > far_from_flat)) break;
    const std::vector<double> base = from == 0 ? std::vector<double>(eps.data(), eps.data() + eps.size())
                                               : std::vector<double>(eps.size(), 0.0);
    const TensileFlatResult flat = tensile_conformal_flatten(model, base);
    if (!flat.failure.empty()) {
      failure = flat.failure;
      continue;
    }
    const Vec projected = Eigen::Map<const Vec>(flat.strains.data(), static_cast<int>(flat.strains.size()));
    const double violation = flatness_violation(model, projected);
    if (!(violation <= options.flatness_tolerance)) {
      failure = "the flattened lengths still violate flatness by " + format_number(violation);
      continue;
    }
    // Strain anchors are fixed values, not objectives: a flattening that moves them is no answer.
    bool anchors_kept = true;
    for (const auto& row : model.linear_rows)
      if (row.kind == RowKind::strain_anchor) {
        const int b = row.coeffs[0].first;
        anchors_kept &= model.sewn[b] || std::abs(projected[b] - std::max(0.0, row.target)) <= 1e-12 * (1.0 + row.target);
      }
    if (!anchors_kept) {
      failure = "the flattening would change the strain-anchored bars";
      continue;
    }
    eps = projected;
    result.projected_flat = true;
    result.warnings.push_back(
        std::string("default mode: the iteration ended without flat lengths (largest violation ") +
        format_number(violation_before) + " rad), so they were replaced by the conformally nearest flat tensile lengths of " +
        (from == 0 ? "its last iterate" : "the 3D surface") +
        (flat.scaled_pieces ? " (" + std::to_string(flat.scaled_pieces) + " piece(s) shrunk as a whole to stay in tension)"
                            : std::string()) +
        ": the pattern can be cut, but its balance and pressures are only the compromise the metrics report");
    return true;
  }
  // Gauss-Newton on flatness alone from the last iterate: measured on the tights chain at 16 mm,
  // stopped at 150 iterations 3.2e-3 rad from flat, where every piece is sewn all round and the
  // conformal flattening would lengthen bars by up to 6.6 %.
  relax_detail::FlatnessRestorationOptions restoration;
  restoration.tolerance = options.flatness_tolerance;
  restoration.deadline = deadline;
  const relax_detail::FlatnessRestoration restored = relax_detail::restore_flatness(model, eps, restoration);
  result.time_limited |= restored.time_limited;
  if (restored.flat) {
    result.restored_flat = true;
    result.warnings.push_back(
        "default mode: the iteration ended without flat lengths (largest violation " + format_number(violation_before) +
        " rad) and no conformal flattening kept them in tension (" + failure + "), so " +
        std::to_string(restored.steps) +
        " Gauss-Newton steps on flatness alone made them flat, with the least change of the strains: the pattern can "
        "be cut, but its balance and pressures are only the compromise the metrics report");
    return true;
  }
  result.warnings.push_back("default mode: the relaxed lengths are not flat (largest violation " +
                            format_number(violation_before) + " rad) and could not be made flat in tension (" + failure +
                            "; Gauss-Newton on flatness alone " +
                            (restored.time_limited ? "was stopped by the time limit (max_seconds) " : "ended ") +
                            format_number(restored.violation) +
                            " rad from flat); the pattern will not lie flat exactly");
  return false;
}

// Default mode's given start (RelaxStart::piece_strains): each piece's strains at its bars,
// NaN for a piece whose strains do not match its edges; empty for a uniform start.
Vec given_start(const Garment& garment, const RelaxModel& model, const RelaxOptions& options) {
  if (options.start != RelaxStart::piece_strains) return Vec();
  Vec start = Vec::Constant(model.bar_count, std::numeric_limits<double>::quiet_NaN());
  for (size_t p = 0; p < garment.pieces.size(); ++p) {
    const std::vector<double>& strains = garment.pieces[p].strains;
    const int offset = model.bar_offset[p];
    if (static_cast<int>(strains.size()) != model.bar_offset[p + 1] - offset) continue;
    for (size_t e = 0; e < strains.size(); ++e) start[offset + static_cast<int>(e)] = strains[e];
  }
  return start;
}

// Bars of membrane width 0 carry no force, so only flatness holds their strain; where the
// balance cannot be met, the least-squares compromise may stretch them far beyond every other
// bar, shearing their triangles (the frictionless tapered sleeve: a ring of grid diagonals at
// strains up to 6.2 where the other bars' 95 % quantile is 0.368). Per piece, over the bars
// neither sewn nor held by a strain anchor, where the largest such strain is over 1 and over 3
// times that quantile, a diagnosis names the bar's first vertex.
void diagnose_force_free_shear(const Garment& garment, const RelaxModel& model, const Vec& eps,
                               RelaxResult& result) {
  const std::vector<std::uint8_t> held = held_bars(model);
  for (size_t p = 0; p < garment.pieces.size(); ++p) {
    std::vector<double> carrying;
    int worst = -1, count = 0;
    for (int b = model.bar_offset[p]; b < model.bar_offset[p + 1]; ++b) {
      if (held[b]) continue;
      if (model.widths[b] > 1e-6 * model.lengths[b]) {
        carrying.push_back(eps[b]);
        continue;
      }
      if (worst < 0 || eps[b] > eps[worst]) worst = b;
      ++count;
    }
    if (worst < 0 || carrying.empty()) continue;
    const size_t k = static_cast<size_t>(0.95 * static_cast<double>(carrying.size() - 1));
    std::nth_element(carrying.begin(), carrying.begin() + static_cast<std::ptrdiff_t>(k), carrying.end());
    const double q95 = carrying[k];
    if (!(eps[worst] > 1.0 && eps[worst] > 3.0 * q95)) continue;
    const Piece& piece = garment.pieces[p];
    const int vertex = piece.topology.edges[worst - model.bar_offset[p]][0];
    result.diagnoses.push_back(
        {"force_free_shear", static_cast<int>(p), vertex, -1,
         "piece '" + piece.name + "': " + std::to_string(count) +
             " bars carry no force (membrane width 0, as the diagonals of a grid of rectangles), and one at vertex " +
             std::to_string(vertex) + " ended at strain " + format_number(eps[worst]) +
             " where 95 % of the other bars are at or below " + format_number(q95) +
             ": the compromise sheared its triangles, and the pattern with them; give "
             "solver.rest_metric_smoothing (e.g. " +
             format_number(rest_metric_smoothing_with_friction) + ") to hold their shape"});
  }
}

}  // namespace

RelaxResult relax_lengths(const Garment& garment, const RelaxOptions& options) {
  const auto start = Clock::now();
  if (options.max_iterations < 1)
    throw Error(ErrorCode::bad_usage, "solver: max_iterations must be at least 1", "give a positive number, e.g. 500");
  RelaxModelOptions mo;
  mo.mode = options.mode;
  mo.developability_weight = options.developability_weight;
  mo.smoothing_weight = options.smoothing;
  if (options.max_seconds && !(*options.max_seconds > 0))
    throw Error(ErrorCode::bad_usage, "solver: max_seconds must be positive", "give a number of seconds, e.g. 60, or leave it unset");
  Deadline deadline;
  if (options.max_seconds)
    deadline.at = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*options.max_seconds));
  // Friction lets the balance rows go up to mu p (friction_cone.h), in default mode only: the
  // paper's balance is frictionless.
  const double mu = garment.material.friction;
  if (!(mu >= 0 && std::isfinite(mu)))
    throw Error(ErrorCode::bad_usage, "material.friction is " + format_number(mu) + ", not a non-negative number",
                "give the fabric's friction coefficient on skin, e.g. 0.3, or 0 for a frictionless balance");
  if (!(options.friction_weight > 0 && std::isfinite(options.friction_weight)) ||
      !(options.friction_margin >= 0 && std::isfinite(options.friction_margin)))
    throw Error(ErrorCode::bad_usage, "solver: friction_weight must be positive and friction_margin non-negative",
                "leave them at their defaults (1 and 0.1) or give finite numbers");
  if (options.rest_metric_smoothing &&
      !(*options.rest_metric_smoothing >= 0 && std::isfinite(*options.rest_metric_smoothing)))
    throw Error(ErrorCode::bad_usage, "solver: rest_metric_smoothing must be a non-negative number",
                "leave it unset (" + format_number(rest_metric_smoothing_with_friction) +
                    " with friction, 0 without) or give a weight such as that, or 0 for none");
  const bool with_friction = mu > 0 && options.mode == RelaxMode::standard;
  if (with_friction && garment.material.pressure_model != PressureModel::membrane)
    throw Error(ErrorCode::bad_usage, "material.friction needs the membrane pressure model",
                "under eq. 5 the balance rows are forces, not tractions, and cannot be compared with the pressure: "
                "drop friction or use the membrane model");
  mo.node_pressures = with_friction;
  const RelaxModel model = build_relax_model(garment, mo);
  const std::optional<FrictionCone> cone =
      with_friction ? std::optional<FrictionCone>(build_friction_cone(model, mu, options.friction_weight)) : std::nullopt;
  RelaxResult result;
  result.mode = options.mode;
  result.pressure_model = model.pressure_model;
  result.warnings = model.warnings;
  if (mu > 0 && !with_friction)
    result.warnings.push_back("paper mode's balance is frictionless, as the paper's: material.friction " +
                              format_number(mu) + " is not used");
  const FrictionCone* friction = cone ? &*cone : nullptr;
  if (friction) result.friction = mu;
  const double metric_weight = options.rest_metric_smoothing.value_or(friction ? rest_metric_smoothing_with_friction : 0.0);
  const RestMetricSmoothing rest_metric = options.mode == RelaxMode::standard
                                              ? build_rest_metric_smoothing(model, metric_weight)
                                              : RestMetricSmoothing();
  const NonlinearTerms terms{friction, rest_metric.pairs.empty() ? nullptr : &rest_metric};
  if (terms.rest_metric) result.rest_metric_smoothing = metric_weight;
  if (options.mode == RelaxMode::paper && options.rest_metric_smoothing.value_or(0.0) > 0)
    result.warnings.push_back("paper mode has no rest metric rows, as the paper: rest_metric_smoothing " +
                              format_number(*options.rest_metric_smoothing) + " is not used");
  Vec eps;
  if (model.bar_count == 0) {
    eps = Vec();
  } else if (options.mode == RelaxMode::paper) {
    solve_paper(model, options, deadline, result, eps);
  } else {
    GaveUp gave_up = GaveUp::no;
    const RelaxResult before = result;
    solve_default(model, terms, options, deadline, result, eps, false, given_start(garment, model, options), gave_up);
    if (gave_up != GaveUp::no && result.bars_started_from_strains > 0) {
      // A given start that gave up is dropped for the uniform one: from there on the solve
      // goes as a fresh one would, the capped start below included.
      RelaxResult fresh = before;
      Vec eps_fresh;
      GaveUp gave_up_fresh = GaveUp::no;
      solve_default(model, terms, options, deadline, fresh, eps_fresh, false, Vec(), gave_up_fresh);
      fresh.warnings.insert(fresh.warnings.begin(),
                            "default mode: from the pieces' strains (" + std::to_string(result.bars_started_from_strains) +
                                " bars) the solve gave up after " + std::to_string(result.iterations) + " iterations (" +
                                describe(gave_up) + "); solved again from the uniform start");
      result = std::move(fresh);
      eps = std::move(eps_fresh);
      gave_up = gave_up_fresh;
    }
    if (gave_up != GaveUp::no) {
      // Once more from a start that keeps every triangle (largest_start_keeping_triangles in
      // relax_default.cpp says why).
      RelaxResult again = before;
      Vec eps_again;
      GaveUp gave_up_again = GaveUp::no;
      solve_default(model, terms, options, deadline, again, eps_again, true, Vec(), gave_up_again);
      if (gave_up_again == GaveUp::no) {
        again.warnings.insert(again.warnings.begin(),
                              "default mode: from the start strain " + format_number(result.initial_strain) +
                                  " the solve gave up after " + std::to_string(result.iterations) + " iterations (" +
                                  describe(gave_up) + "); solved again from " +
                                  format_number(again.initial_strain) + ", the largest start that keeps every triangle");
        result = std::move(again);
        eps = std::move(eps_again);
      }
    }
    if (!result.converged && !result.stalled) {
      const double violation = flatness_violation(model, eps);
      if (violation > options.flatness_tolerance) make_flat_tensile(model, options, deadline, result, eps, violation);
    }
  }
  if (!eps.allFinite())
    throw Error(ErrorCode::solver_failed, "the solver produced non-finite strains",
                "this is a bug or a degenerate mesh; validate the mesh and report it");

  // Results per piece.
  const std::vector<double> rest = relaxed_lengths(model, eps, RelaxVariables::strain);
  const std::vector<double> sums = relaxed_angle_sums(model, rest);
  const int np = static_cast<int>(garment.pieces.size());
  result.pieces.resize(np);
  for (int p = 0; p < np; ++p) {
    PieceRelaxResult& pr = result.pieces[p];
    pr.name = garment.pieces[p].name;
    const int n = model.bar_offset[p + 1] - model.bar_offset[p];
    pr.rest_lengths.assign(rest.begin() + model.bar_offset[p], rest.begin() + model.bar_offset[p + 1]);
    pr.strains.resize(n);
    RelaxMetrics& mt = pr.metrics;
    mt.bars = n;
    mt.strain_min = n ? 1e300 : 0;
    mt.strain_max = n ? -1e300 : 0;
    for (int e = 0; e < n; ++e) {
      const double s = eps[model.bar_offset[p] + e];
      pr.strains[e] = s;
      mt.strain_min = std::min(mt.strain_min, s);
      mt.strain_max = std::max(mt.strain_max, s);
      mt.strain_mean += s / n;
      if (s < slack_strain) ++mt.bars_at_zero;
    }
  }
  if (options.mode == RelaxMode::standard && !terms.rest_metric && model.pressure_model == PressureModel::membrane)
    diagnose_force_free_shear(garment, model, eps, result);
  for (int p = 0; p < np; ++p) {
    const std::optional<AreaStretchBound> bound = area_stretch_bound(garment.pieces[p]);
    if (!bound) continue;
    result.pieces[p].metrics.area_stretch_bound = bound->stretch;
    if (bound->stretch > needs_cut_stretch)
      result.diagnoses.push_back(
          {"needs_cut", p, -1, -1,
           "piece '" + garment.pieces[p].name + "': any flat pattern of it in tension must stretch its area " +
               format_number(bound->stretch) + " times on average (its boundary of " + format_mm(bound->boundary_length) +
               " can only shorten, so the pattern encloses at most " + format_number(bound->pattern_area_max) +
               " mm^2 against the surface's " + format_number(bound->surface_area) +
               " mm^2); it cannot be laid flat at garment strains: cut it, e.g. into two halves or with a seam "
               "from its opening towards its closed end"});
  }
  for (size_t r = 0; r < model.angle_rows.size(); ++r) {
    const auto& row = model.angle_rows[r];
    if (!row.interior) continue;
    RelaxMetrics& mt = result.pieces[row.piece].metrics;
    const double d = std::abs(two_pi - sums[r]);
    mt.E_theta_mean += d;
    mt.E_theta_max = std::max(mt.E_theta_max, d);
    ++mt.interior_vertices;
  }
  result.equilibrium_nodes = static_cast<int>(model.nodes.size());
  std::vector<double> eq_sum(np, 0.0);
  std::vector<int> eq_rows(np, 0), eq_nodes(np, 0);
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    double sq = 0;
    for (int c = 0; c < 2; ++c) {
      double s = 0;
      for (const auto& [b, v] : model.paper_equilibrium[i][c]) s += v * eps[b];
      sq += s * s;
    }
    result.E_F += sq;
    const auto [t0, t1] = model.traction(static_cast<int>(i), eps);
    const double msq = t0 * t0 + t1 * t1;
    std::vector<int> seen;
    for (const VertexRef& ref : model.nodes[i]) {
      if (std::find(seen.begin(), seen.end(), ref.piece) != seen.end()) continue;
      seen.push_back(ref.piece);
      result.pieces[ref.piece].metrics.E_F += sq;
      ++eq_nodes[ref.piece];
      eq_sum[ref.piece] += msq;
      eq_rows[ref.piece] += 2;
    }
  }
  for (int p = 0; p < np; ++p) {
    RelaxMetrics& mt = result.pieces[p].metrics;
    if (mt.interior_vertices) mt.E_theta_mean /= mt.interior_vertices;
    mt.equilibrium_rms = eq_rows[p] ? std::sqrt(eq_sum[p] / eq_rows[p]) : 0.0;
    double free_strain = 0;
    int free_bars = 0;
    for (int b = model.bar_offset[p]; b < model.bar_offset[p + 1]; ++b)
      if (!model.sewn[b]) {
        free_strain += eps[b];
        ++free_bars;
      }
    free_strain = free_bars ? free_strain / free_bars : 0.0;
    if (eq_nodes[p] && free_strain > 0) mt.E_F_relative = std::sqrt(mt.E_F / eq_nodes[p]) / free_strain;
    mt.equilibrium_nodes = eq_nodes[p];
  }
  // Anchors.
  std::vector<double> ep_sum(np, 0.0), p0_sum(np, 0.0);
  std::vector<int> ep_count(np, 0);
  for (const auto& a : model.anchors) {
    const Piece& piece = garment.pieces[a.piece];
    const Anchor& anchor = piece.anchors[a.index];
    AnchorResult ar;
    ar.index = a.index;
    ar.vertex = anchor.vertex;
    ar.target = a.target;
    ar.value = a.value;
    const std::string where = "piece '" + piece.name + "', anchor " + std::to_string(a.index) + " (vertex " +
                              std::to_string(anchor.vertex) + ")";
    if (a.target == AnchorTarget::pressure) {
      if (a.has_row) {
        double p = 0, reachable = 0;
        for (const auto& [b, c] : a.pressure_coeffs) {
          p += c * eps[b];
          if (!model.sewn[b]) reachable = std::max(reachable, c);
        }
        ar.achieved = p;
        ep_sum[a.piece] += std::abs(p - a.value);
        p0_sum[a.piece] += std::abs(a.value);
        ++ep_count[a.piece];
        const double tol = 1e-3 * std::max(std::abs(a.value), 1e-9);
        if (std::abs(p - a.value) > tol) {
          if (a.value > 0 && reachable <= 0)
            result.diagnoses.push_back({"concave_anchor", a.piece, anchor.vertex, a.index,
                                        where + ": asks " + format_number(a.value) + " Pa where no bar under tension pushes "
                                        "on the body (the surface is concave or flat there); got " + format_number(p) + " Pa"});
          else if (options.mode == RelaxMode::standard)
            result.diagnoses.push_back({"pressure_not_reached", a.piece, anchor.vertex, a.index,
                                        where + ": asks " + format_number(a.value) + " Pa, the best tensile compromise gives " +
                                            format_number(p) + " Pa"});
        }
      } else {
        result.diagnoses.push_back({"undefined_pressure", a.piece, anchor.vertex, a.index,
                                    where + ": eq. 5 is undefined at zero mean curvature; the anchor was ignored"});
      }
    } else {
      double s = 0;
      int count = 0;
      for (const auto& row : model.linear_rows)
        if (row.kind == RowKind::strain_anchor && row.anchor_piece == a.piece && row.anchor_index == a.index) {
          s += eps[row.coeffs[0].first];
          ++count;
        }
      if (count) ar.achieved = s / count;
    }
    result.pieces[a.piece].anchors.push_back(ar);
  }
  for (int p = 0; p < np; ++p)
    if (ep_count[p]) {
      RelaxMetrics& mt = result.pieces[p].metrics;
      mt.E_P = ep_sum[p] / ep_count[p];
      const double mean_p0 = p0_sum[p] / ep_count[p];
      if (mean_p0 > 0) mt.E_P_relative = *mt.E_P / mean_p0;
    }
  // Pressure regions: the mean the solve gives.
  for (const auto& info : model.regions) {
    const PressureRegion& region = garment.pressure_regions[info.region];
    RegionResult rr;
    rr.index = info.region;
    rr.name = region.name;
    rr.value = info.value;
    rr.nodes = info.nodes;
    rr.undefined_nodes = info.undefined_nodes;
    rr.area = info.area;
    if (info.has_row) {
      const double p = linear_value(info.pressure_coeffs, eps);
      if (std::isfinite(p)) rr.achieved = p;
      // With evenness the mean is traded for an even spread on purpose: only a miss beyond that
      // trade (2 %: the graduated liner's is 0.4 to 0.8 %) is worth a warning.
      const double allowed = region.evenness > 0 ? 2e-2 : 1e-3;
      if (std::isfinite(p) && std::abs(p - info.value) > allowed * std::max(std::abs(info.value), 1e-9) &&
          options.mode == RelaxMode::standard)
        result.diagnoses.push_back(
            {"region_not_reached", -1, -1, -1,
             "pressure region '" + region.name + "': asks a mean of " + format_number(info.value) + " Pa, the solve gives " +
                 format_number(p) + " Pa, its best compromise with balance" +
                 (region.evenness > 0 ? std::string(" and evenness") : std::string()) +
                 " (tension cannot press into a hollow: see the region's share pulling away)",
             info.region});
    }
    result.regions.push_back(std::move(rr));
  }
  // Where tension alone cannot balance: the nodes with the largest equilibrium residual.
  if (options.mode == RelaxMode::standard) {
    double pscale = 0;
    for (const auto& a : model.anchors)
      if (a.target == AnchorTarget::pressure) pscale = std::max(pscale, std::abs(a.value));
    for (const auto& r : model.regions) pscale = std::max(pscale, std::abs(r.value));
    std::vector<std::pair<double, int>> worst;
    const auto note = [&](double mag, int node) {
      if (mag > 1e-3 * std::max(pscale, 1.0)) worst.emplace_back(-mag, node);
    };
    if (friction) {
      // What is beyond the cone: a traction within mu p is held by the skin.
      const std::vector<double> beyond = friction_excess(*friction, eps);
      for (size_t k = 0; k < friction->nodes.size(); ++k) note(beyond[k], friction->nodes[k].node);
    } else {
      for (size_t i = 0; i < model.nodes.size(); ++i) {
        const auto [t0, t1] = model.traction(static_cast<int>(i), eps);
        note(std::sqrt(t0 * t0 + t1 * t1), static_cast<int>(i));
      }
    }
    std::sort(worst.begin(), worst.end());
    for (size_t k = 0; k < std::min<size_t>(5, worst.size()); ++k) {
      const VertexRef& ref = model.nodes[worst[k].second][0];
      result.diagnoses.push_back(
          {"needs_compression", ref.piece, ref.vertex, -1,
           "piece '" + garment.pieces[ref.piece].name + "', vertex " + std::to_string(ref.vertex) +
               ": the bars cannot balance in the tangent plane with tension alone (residual " + format_number(-worst[k].first) +
               " Pa" + (friction ? " beyond what friction " + format_number(friction->mu) + " holds" : "") + (worst.size() > 5 ? ", one of " + std::to_string(worst.size()) + " such vertices" : "") +
               "); flatness under the sewn boundary would need compression here"});
    }
  }
  for (auto& pr : result.pieces) {
    auto& mt = pr.metrics;
    mt.E_F = finite_or_zero(mt.E_F);
    mt.E_F_relative = finite_or_zero(mt.E_F_relative);
    mt.E_theta_mean = finite_or_zero(mt.E_theta_mean);
    mt.E_theta_max = finite_or_zero(mt.E_theta_max);
  }
  result.E_F = finite_or_zero(result.E_F);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace pattern
