#include "pattern/solve/relax.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/solve/area_stretch_bound.h"
#include "pattern/solve/cetm.h"

namespace pattern {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;
constexpr double two_pi = 2.0 * std::numbers::pi;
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
double flatness_row_violation(RowKind kind, double residual) {
  if (kind == RowKind::developability) return std::abs(residual);
  if (kind == RowKind::boundary_angle) return std::max(0.0, residual);
  if (kind == RowKind::triangle) return std::max(0.0, -residual);
  return 0.0;
}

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
      } else if (a.has_row) {
        double c = 0;
        for (const auto& [b, v] : a.pressure_coeffs) c += model.sewn[b] ? 0.0 : v;
        if (c > 0 && a.value > 0) {
          sum += a.value / c;
          ++count;
        }
      }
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
    const SpMat n = weighted_normal_matrix(ev.jacobian, ev.weight);
    const Vec rhs = -(SpMat(ev.jacobian.transpose()) * ev.weight.cwiseProduct(wr));
    cholesky.factorize(n, "paper-mode normal equations (eq. 20)");
    const Vec delta = cholesky.solve(rhs);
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

struct ConstraintKey {
  RowKind kind;
  int where;
  friend auto operator<=>(const ConstraintKey&, const ConstraintKey&) = default;
};

// The largest uniform start strain of the free bars at which every triangle that mixes held
// bars (sewn, strain-anchored, at their values in `eps`) and free ones keeps a + b >= 1.2 c;
// +infinity where no triangle limits it. Free bars shrink by 1 / (1 + strain) while held ones
// keep their lengths, so too large a start breaks those triangles: above a strain of 1 every
// seam triangle with two free sides is degenerate. Measured on the cut leg (start 1.24): 177
// degenerate corners, whose angle Hessians (1 / sin^2) made the Lagrangian's Hessian indefinite
// beyond any damping, and the solve gave up. With s = 1 / (1 + strain) every side is linear in
// s: free ones s * l, held ones fixed. Used for a second attempt only: as the first start it
// kept the tights' pieces (every boundary sewn, start capped from 0.32 to 0.03) from flatness.
double largest_start_keeping_triangles(const RelaxModel& model, const std::vector<std::uint8_t>& fixed, const Vec& eps) {
  double s_min = 0;
  for (const auto& fb : model.face_bars)
    for (int k = 0; k < 3; ++k) {
      double slope = 0, offset = 0;
      for (int j = 0; j < 3; ++j) {
        const int b = fb[j];
        const double coeff = j == k ? -1.2 : 1.0;
        if (fixed[b])
          offset += coeff * model.lengths[b] / (1.0 + eps[b]);
        else
          slope += coeff * model.lengths[b];
      }
      // Only triangles valid at the 3D lengths (s = 1) that shrinking can break.
      if (slope > 0 && offset < 0 && slope + offset >= 0) s_min = std::max(s_min, -offset / slope);
    }
  return s_min > 0 ? 1.0 / s_min - 1.0 : std::numeric_limits<double>::infinity();
}

// Default mode: minimise the weighted equilibrium and pressure rows (linear in eps) subject to
// exact flatness (developability, active eq. 8 and eq. 9 rows as equalities), sewn bars and
// strain anchors fixed, and eps >= 0 by an active set (by a primal-dual barrier where that
// breaks down or stalls, docs/solver.md item 12). Each step is the equality-constrained
// Gauss-Newton (KKT) step, computed with one positive definite factorisation of
// H + rho G^T G and Uzawa updates of the multipliers; a backtracking line search on an exact
// penalty merit function globalises it.
// With `cap_start`, the uniform start is capped by largest_start_keeping_triangles (and the
// call does nothing, reporting `gave_up`, where the cap would not lower it); `gave_up` says
// whether the system could not be factorised even with the largest damping.
void solve_default(const RelaxModel& model, const RelaxOptions& options, const Deadline& deadline, RelaxResult& result,
                   Vec& eps, bool cap_start, bool& gave_up) {
  gave_up = false;
  const int nb = model.bar_count;
  result.tolerance = options.tolerance.value_or(1e-12);
  // Fixed bars and their values.
  std::vector<std::uint8_t> fixed(nb, 0);
  eps = Vec::Zero(nb);
  for (const auto& row : model.linear_rows)
    if (row.kind == RowKind::strain_anchor) {
      const int b = row.coeffs[0].first;
      fixed[b] = 1;
      eps[b] = std::max(0.0, row.target);
    }
  for (int b = 0; b < nb; ++b)
    if (model.sewn[b]) {
      if (fixed[b] && eps[b] != 0)
        result.warnings.push_back("a strain anchor asks strain " + format_number(eps[b]) +
                                  " of a sewn bar; sewn bars stay unstretched (Assumption 5)");
      fixed[b] = 1;
      eps[b] = 0;
    }
  // Start: the uniform strain that meets the pressure anchors on average (0 without anchors).
  {
    double sum = 0;
    int count = 0;
    for (const auto& an : model.anchors)
      if (an.target == AnchorTarget::pressure && an.has_row) {
        double c = 0;
        for (const auto& [b, v] : an.pressure_coeffs) c += model.sewn[b] ? 0.0 : v;
        // Only where a few bars under tension can give the pressure (not at a flat or concave
        // point, where the estimate would be huge).
        if (c > 0 && an.value > 0 && an.value / c < 2.0) {
          sum += an.value / c;
          ++count;
        }
      }
    double start_strain = count > 0 ? sum / count : 0.0;
    if (cap_start) {
      const double cap = largest_start_keeping_triangles(model, fixed, eps);
      // Nothing to try again where the cap does not lower the start.
      if (!(cap < start_strain)) {
        gave_up = true;
        return;
      }
      start_strain = cap;
    }
    for (int b = 0; b < nb; ++b)
      if (!fixed[b]) eps[b] = start_strain;
    result.initial_strain = start_strain;
  }
  // Objective rows: equilibrium and pressure.
  std::vector<Eigen::Triplet<double>> at;
  std::vector<double> target, weight;
  for (const auto& row : model.linear_rows) {
    if (row.kind == RowKind::strain_anchor) continue;
    const int r = static_cast<int>(target.size());
    for (const auto& [b, c] : row.coeffs) at.emplace_back(r, b, c);
    target.push_back(row.target);
    weight.push_back(row.weight);
  }
  SpMat a(static_cast<int>(target.size()), nb);
  a.setFromTriplets(at.begin(), at.end());
  const Vec t = Eigen::Map<Vec>(target.data(), static_cast<int>(target.size()));
  const Vec w2 = Eigen::Map<Vec>(weight.data(), static_cast<int>(weight.size())).cwiseAbs2();
  SpMat h = SpMat(a.transpose()) * w2.asDiagonal() * a;
  double scale = 0;
  for (int b = 0; b < nb; ++b) scale += h.coeff(b, b);
  scale = scale > 0 ? scale / nb : 1.0;
  // No bias towards any particular strain: a vanishing ridge only keeps H positive definite;
  // directions that no row determines are held by the Levenberg-Marquardt damping, whose floor
  // is options.regularization, so the iteration stops moving in them (as the paper's damping
  // rows do) instead of drifting.
  const double mu = 1e-14 * scale;
  SpMat identity(nb, nb);
  identity.setIdentity();
  // Among equally good solutions, the one nearest the uniform start (the role the paper's
  // damping rows play): + mu/2 ||eps - eps_start||^2.
  h += mu * identity;
  Vec start_eps = eps;
  h.makeCompressed();
  const Vec at_t = SpMat(a.transpose()) * w2.asDiagonal() * t + mu * start_eps;
  auto objective = [&](const Vec& e) {
    const Vec r = a * e - t;
    return 0.5 * r.dot(w2.asDiagonal() * r) + 0.5 * mu * (e - start_eps).squaredNorm();
  };
  // Interior-point mode (switched on where the bound active set breaks down, see there): the
  // bounds eps >= 0 become the barrier -mu sum log eps over the free bars, in primal-dual form
  // (the bounds' multipliers z with z eps -> mu). No bar is then on the bound, so no flatness
  // row is left without a free bar. mu = theta * |gradient| * mean strain, theta from 0.01 down
  // to 1e-10 (from 0.1, the 8 mm cylinder with one strain anchor did not become flat in 500
  // iterations; from 0.01 it converged in 70, and the free knee sleeve ends at the same point
  // from either).
  bool barrier = false;
  double barrier_theta = 0, barrier_unit = 0;
  constexpr double barrier_theta_min = 1e-10;
  auto barrier_mu = [&] { return barrier ? barrier_theta * barrier_unit : 0.0; };
  auto lower_barrier = [&] {
    barrier_theta = std::max(barrier_theta_min, std::min(0.2 * barrier_theta, std::pow(barrier_theta, 1.5)));
  };
  Vec bound_dual = Vec::Zero(nb);
  auto merit_objective = [&](const Vec& e) {
    double f = objective(e);
    if (!barrier) return f;
    const double m = barrier_mu();
    for (int b = 0; b < nb; ++b)
      if (!fixed[b]) {
        if (!(e[b] > 0)) return std::numeric_limits<double>::infinity();
        f -= m * std::log(e[b]);
      }
    return f;
  };

  std::vector<std::uint8_t> at_bound(nb, 0);
  // Anti-cycling: a bar freed from the bound this many times stays on it. Without this the
  // active set can alternate between two sets whose steps undo each other, the line search
  // rejects both in turn and the damping climbs while nothing moves.
  std::vector<int> times_freed(nb, 0);
  constexpr int max_times_freed = 3;
  constexpr int max_lock_releases = 5;
  constexpr int stall_window = 15;
  int lock_releases = 0;
  int next_release = 0;
  std::map<ConstraintKey, double> multipliers;
  // Inequality rows kept active while their multiplier is >= 0: boundary-angle rows always,
  // triangle rows only in the interior-point mode. A triangle row that is not kept enters the
  // step once violated, the step pulls the triangle back, and the next step violates it again:
  // on the free knee sleeve that zig-zag at a free-cuff bar near strain 1.02 held the
  // stationarity at 8e-3 and stalled the solve after 123 iterations; kept, it converges in 37.
  // Kept in the active-set mode too, it made the anchored knee cases converge, but the socks
  // scene no longer did (500 iterations, 2.5e-5 rad, instead of 47) and the 2 mm FEA row
  // R 64.75 mm, 150 Pa took 275 iterations instead of 145 (docs/solver.md item 10).
  std::map<ConstraintKey, int> sticky;
  SparseCholesky cholesky(options.backend);

  struct Constraints {
    Vec c;
    SpMat g;
    std::vector<ConstraintKey> keys;
    double max_defect = 0;
  };
  // Without `with_gradient`, `g` is left empty: a line-search trial needs the values only, and
  // the accepted point is evaluated again with its gradient.
  auto constraints_at = [&](const Vec& e, bool with_gradient = true) {
    RowSelection selection;
    selection.linear_rows = false;
    selection.boundary_angle_rows = InequalityRows::all;
    selection.triangle_rows = barrier ? InequalityRows::all : InequalityRows::violated;
    selection.jacobian = with_gradient;
    const RowEvaluation ev = evaluate_rows(model, e, RelaxVariables::strain, selection);
    std::vector<int> rows;
    Constraints out;
    for (size_t i = 0; i < ev.kinds.size(); ++i) {
      const RowKind k = ev.kinds[i];
      const ConstraintKey key{k, ev.where[i]};
      bool use = false;
      if (k == RowKind::developability) {
        use = true;
        out.max_defect = std::max(out.max_defect, std::abs(ev.residual[i]));
      } else if (k == RowKind::boundary_angle || k == RowKind::triangle) {
        const bool violated = ev.residual[i] * (k == RowKind::boundary_angle ? 1.0 : -1.0) > 0;
        use = violated || (sticky.count(key) && (k == RowKind::boundary_angle || barrier));
      }
      if (!use) continue;
      rows.push_back(static_cast<int>(i));
      out.keys.push_back(key);
    }
    out.c.resize(static_cast<int>(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r) out.c[static_cast<int>(r)] = ev.residual[rows[r]];
    if (!with_gradient) return out;
    std::vector<Eigen::Triplet<double>> gt;
    SpMat jt = ev.jacobian.transpose();  // column i = row i's gradient
    for (size_t r = 0; r < rows.size(); ++r)
      for (SpMat::InnerIterator it(jt, rows[r]); it; ++it) gt.emplace_back(static_cast<int>(r), it.row(), it.value());
    out.g.resize(static_cast<int>(rows.size()), nb);
    out.g.setFromTriplets(gt.begin(), gt.end());
    return out;
  };
  // Flat: the developability rows hold, and the inequality rows hold where they are violated.
  auto flat_enough = [&](const Constraints& con) {
    double worst = 0;
    for (int i = 0; i < con.c.size(); ++i) worst = std::max(worst, flatness_row_violation(con.keys[i].kind, con.c[i]));
    return worst <= options.flatness_tolerance;
  };

  auto held = [&](int b) { return fixed[b] || at_bound[b]; };
  double nu = 0;          // penalty of the merit function, only increased
  double damping = 1e-2;  // Levenberg-Marquardt factor on diag(H) + mean diag(H)
  const Vec hdiag = h.diagonal();
  const SpMat a_t = a.transpose();
  Constraints con = constraints_at(eps);
  // Projection onto flat lengths (discrete conformal equivalence, boundary kept); bars it
  // would compress, and held bars, are reset. Returns whether it reduced the defect.
  auto project_flat = [&](Vec& e, Constraints& c) {
    std::vector<double> rest(nb);
    for (int b = 0; b < nb; ++b) rest[b] = model.lengths[b] / (1.0 + e[b]);
    const CetmResult flat = conformal_flatten(model, rest);
    if (!(flat.max_defect < c.max_defect)) return false;
    Vec projected(nb);
    for (int b = 0; b < nb; ++b) {
      const double v = model.lengths[b] / flat.lengths[b] - 1.0;
      // A nearly closed piece (a sock's toe) needs extreme conformal factors: no projection.
      if (!std::isfinite(v) || v > 3.0) return false;
      projected[b] = fixed[b] ? e[b] : std::max(0.0, v);
    }
    Constraints pc = constraints_at(projected);
    if (!(pc.max_defect < c.max_defect)) return false;
    e = projected;
    c = pc;
    return true;
  };
  // Without pressure anchors (a free or sewn-rim piece that only has to be flattened), start
  // from the conformal projection. With anchors the penalty phase's path was measured to be
  // better (the projection's start put hundreds of bars on the bound on the FEA cylinders).
  bool has_pressure_rows = false;
  for (const auto& row : model.linear_rows) has_pressure_rows |= row.kind == RowKind::pressure;
  if (!has_pressure_rows && con.max_defect > 1e-4 && project_flat(eps, con)) start_eps = eps;
  // Far from flat, the KKT step's linearisation is poor and may be inconsistent with the bounds;
  // a penalty phase (flatness as heavily weighted least squares, rho_p raised until the defect
  // falls) brings the iterate near, then the KKT phase makes it exact.
  bool penalty_phase = con.max_defect > 1e-4;
  double rho_p = -1;
  int rejections_in_a_row = 0;
  int breakdowns_in_a_row = 0;  // KKT iterations whose multiplier solve broke down
  // A flat iterate the solve went on from, and returns to should the going-on not do better:
  // the active set's stall (continued by the interior-point method), or its step-test
  // convergence with locked bars that keep it from first-order optimality (continued with the
  // locks released).
  enum class SavedBecause { stalled, locked_bars };
  struct SavedIterate {
    Vec eps;
    RelaxIteration record;
    int give_up_at = 0;  // the going-on's last iteration
    SavedBecause because = SavedBecause::stalled;
    int iteration = 0;  // 1-based
  };
  std::optional<SavedIterate> saved;
  int next_stall_check = 0;
  int non_finite_steps = 0;
  double grad_scale = -1;  // |gradient|_inf at the first KKT iteration
  // The iterations a release of the locks gets to reach a first-order optimal point.
  constexpr int lock_release_budget = 40;
  double last_locked_stationarity = 0;  // at the last release at convergence
  bool locked_again = false;            // and the release did not lower it
  bool steps_not_finite = false;        // the going-on from a saved iterate ended so
  // From the current lengths: slack bars lifted to `lift` times the mean strain (at least 1e-4),
  // the barrier at `theta`.
  auto enter_interior_point = [&](int it, double lift, double theta) {
    barrier = true;
    result.interior_point_from = it + 1;
    std::fill(at_bound.begin(), at_bound.end(), 0);
    multipliers.clear();
    sticky.clear();
    double mean = 0;
    int count = 0;
    for (int b = 0; b < nb; ++b)
      if (!fixed[b]) {
        mean += eps[b];
        ++count;
      }
    mean = count ? mean / count : 0.0;
    const double floor = std::max(lift * mean, 1e-4);
    for (int b = 0; b < nb; ++b)
      if (!fixed[b]) eps[b] = std::max(eps[b], floor);
    barrier_unit = grad_scale * std::max(mean, 1e-3);
    barrier_theta = theta;
    nu = 0;  // broken-down multipliers had raised it to their own size
    for (int b = 0; b < nb; ++b) bound_dual[b] = fixed[b] ? 0.0 : barrier_mu() / eps[b];
    con = constraints_at(eps);
    penalty_phase = con.max_defect > 1e-4;
    damping = 1e-2;
    rejections_in_a_row = 0;
  };
  for (int it = 0; it < options.max_iterations; ++it) {
    if (deadline.passed()) {
      result.time_limited = true;
      break;
    }
    if (saved && it > saved->give_up_at) break;
    const bool pen = penalty_phase;
    // From the residual, not as H eps - A^T W t: the two terms are large and nearly cancel.
    Vec grad = a_t * (w2.asDiagonal() * (a * eps - t)) + mu * (eps - start_eps);
    Vec barrier_diag = Vec::Zero(nb);
    if (barrier)
      for (int b = 0; b < nb; ++b)
        if (!fixed[b]) {
          grad[b] -= barrier_mu() / eps[b];
          barrier_diag[b] = bound_dual[b] / eps[b];
        }
    Vec lambda = Vec::Zero(con.c.size());
    for (int i = 0; i < con.c.size(); ++i) {
      auto f = multipliers.find(con.keys[i]);
      if (f != multipliers.end()) lambda[i] = f->second;
    }
    // The constraints' curvature (the multipliers times the angle sums' Hessians): without it
    // the steps along the flat manifold converge only linearly.
    std::vector<double> row_multiplier(model.angle_rows.size(), 0.0);
    for (int i = 0; i < con.c.size(); ++i)
      if (con.keys[i].kind != RowKind::triangle) row_multiplier[con.keys[i].where] = lambda[i];
    SpMat hl = pen ? SpMat(h) : SpMat(h + angle_sum_hessian(model, eps, row_multiplier));
    for (int b = 0; b < nb; ++b) hl.coeffRef(b, b) += damping * (hdiag[b] + scale) + barrier_diag[b];
    hl.makeCompressed();
    const SpMat gtg = SpMat(con.g.transpose()) * con.g;
    double gscale = 0;
    for (int b = 0; b < nb; ++b) gscale += gtg.coeff(b, b);
    gscale = gscale > 0 ? gscale / nb : 1.0;
    if (rho_p < 0) rho_p = 1e2 * scale / gscale;
    const double rho = pen ? rho_p : 1e6 * scale / gscale;
    SpMat m0 = hl + rho * gtg;
    m0.makeCompressed();
    const SpMat gt = con.g.transpose();

    // The step solves the QP  min 1/2 d' H_L d + grad' d  s.t.  G d = -c,  eps + d >= 0,
    // by an active set on the bounds: bars that would go negative are put on the bound, bars
    // on it whose multiplier is negative are freed, until neither happens.
    // With the current factorisation of M (held bars eliminated).
    auto solve_free = [&](Vec v) {
      for (int b = 0; b < nb; ++b)
        if (held(b)) v[b] = 0;
      Vec x = cholesky.solve(v);
      for (int b = 0; b < nb; ++b)
        if (held(b)) x[b] = 0;
      return x;
    };
    // (G M^-1 G') x = rhs by conjugate gradients, from x.
    auto schur_solve = [&](const Vec& rhs, Vec& x) {
      const SpMat& g = con.g;
      Vec res = rhs - g * solve_free(gt * x);
      Vec dir = res;
      double rr = res.squaredNorm();
      const double stop = std::max(1e-30, 1e-26 * rhs.squaredNorm());
      for (int k = 0; k < 200 && rr > stop; ++k) {
        const Vec sd = g * solve_free(gt * dir);
        const double denom = dir.dot(sd);
        if (!(denom > 0)) break;
        const double step = rr / denom;
        if (!std::isfinite(step)) break;
        x += step * dir;
        res -= step * sd;
        const double rr_new = res.squaredNorm();
        dir = res + (rr_new / rr) * dir;
        rr = rr_new;
      }
    };
    Vec delta = Vec::Zero(nb);
    bool factorised = true;
    int bound_changes = 0;
    for (int inner = 0; inner < 20; ++inner) {
      SpMat m = m0;
      for (int col = 0; col < m.outerSize(); ++col)
        for (SpMat::InnerIterator v(m, col); v; ++v)
          if (held(static_cast<int>(v.row())) || held(col)) v.valueRef() = v.row() == col ? 1.0 : 0.0;
      if (!cholesky.try_factorize(m)) {
        factorised = false;
        break;
      }
      result.backend = cholesky.backend_name();
      // Held bars move to their bound (or stay); the free ones see that move in grad and c.
      Vec fixed_step = Vec::Zero(nb);
      for (int b = 0; b < nb; ++b)
        if (at_bound[b]) fixed_step[b] = -eps[b];
      const Vec grad_f = grad + hl * fixed_step;
      const Vec c_f = con.c + con.g * fixed_step;
      // delta_f = -M^-1 (grad + rho G' c + G' lambda), lambda from the Schur complement
      // (G M^-1 G') lambda = c - G M^-1 (grad + rho G' c) by conjugate gradients.
      const Vec m_base = solve_free(grad_f + rho * (gt * c_f));
      if (pen) lambda.setZero();
      if (c_f.size() > 0 && !pen) schur_solve(c_f - con.g * m_base, lambda);
      delta = fixed_step - (m_base + solve_free(gt * lambda));
      int added = 0;
      for (int b = 0; b < nb; ++b)
        if (!barrier && !held(b) && eps[b] + delta[b] < 0) {
          at_bound[b] = 1;
          ++added;
        }
      int freed = 0;
      if (added == 0) {
        const Vec stationarity =
            pen ? Vec(hl * delta + grad + rho * (gt * (con.c + con.g * delta))) : Vec(hl * delta + grad + gt * lambda);
        const double tol = 1e-12 * (grad.lpNorm<Eigen::Infinity>() + scale * 1e-12);
        for (int b = 0; b < nb; ++b)
          if (at_bound[b] && stationarity[b] < -tol && times_freed[b] < max_times_freed) {
            at_bound[b] = 0;
            ++times_freed[b];
            ++freed;
          }
      }
      bound_changes += added + freed;
      if (added == 0 && freed == 0) break;
    }
    RelaxIteration rec;
    // Largest violation of first-order optimality over the bars not locked on the bound, and
    // over the locked ones (unscaled; -1 where this iteration did not compute them).
    double worst_open = -1, worst_locked = -1;
    Vec stat;
    // First-order optimality of the current iterate, relative to the gradient at the start:
    // the multipliers balance the gradient on the free bars, and no bar on the bound would
    // rather move off it. Small steps alone do not show it: heavy damping makes them small too.
    if (grad_scale < 0 && !pen) grad_scale = std::max(grad.lpNorm<Eigen::Infinity>(), 1e-300);
    if (!pen && factorised && delta.allFinite() && lambda.allFinite()) {
      stat = grad + gt * lambda;
      // A bar locked on the bound early, while the active set was still settling, can be all
      // that keeps a settled iterate from first-order optimality (seen on the 2 mm FEA cylinder,
      // R 64.75 mm, 50 Pa: 8 bars locked by iteration 11 held the stationarity at 1.3e-3 for 490
      // iterations, while the rest fell below 1e-6). When the iterate is stuck (stationarity
      // down by less than a tenth over stall_window iterations), nearly flat (defect below 1e-8)
      // and otherwise first-order optimal (the rest below 1e-6, the locked bars' violation larger
      // by two orders), they get one more release each; a few times per solve at most.
      // (Releasing whenever the locked bars dominated slowed the socks, forearm and liner;
      // waiting for exact flatness missed R 54.75 mm, 100 Pa, whose iterate never got below
      // 3.6e-10 rad with the lock; without the stuck test a release stopped R 54.75 mm, 150 Pa
      // from converging.)
      worst_open = worst_locked = 0;
      for (int b = 0; b < nb; ++b) {
        if (fixed[b]) continue;
        const double v = at_bound[b] ? std::max(0.0, -stat[b]) : std::abs(stat[b]);
        double& worst = at_bound[b] && times_freed[b] >= max_times_freed ? worst_locked : worst_open;
        worst = std::max(worst, v);
      }
      rec.stationarity = std::max(worst_open, worst_locked) / grad_scale;
      // Stuck: the stationarity has not fallen by a tenth over the last stall_window iterations.
      const auto& history = result.history;
      const bool stuck = history.size() >= static_cast<size_t>(stall_window) &&
                         history[history.size() - stall_window].stationarity >= 0 &&
                         rec.stationarity >= 0.9 * history[history.size() - stall_window].stationarity;
      if (stuck && con.max_defect <= 1e-8 && worst_open <= 1e-6 * grad_scale && worst_locked > 100.0 * worst_open &&
          lock_releases < max_lock_releases && it >= next_release) {
        for (int b = 0; b < nb; ++b)
          if (!fixed[b] && at_bound[b] && times_freed[b] >= max_times_freed && -stat[b] > 0.01 * worst_locked)
            times_freed[b] = max_times_freed - 1;
        ++lock_releases;
        next_release = it + stall_window;
      }
    }
    const Vec r0 = a * eps - t;
    rec.residual_norm2 = r0.dot(w2.asDiagonal() * r0);
    rec.max_angle_defect = con.max_defect;
    rec.step = damping;
    rec.barrier = barrier_theta;
    // The bound active set breaks down where the optimum has most bars slack (the free knee
    // sleeve: 3,118 of 7,275 bars at zero): its step drives bars negative, the bound takes
    // them, the flatness rows are left with no free bar or one of tiny gradient, and the
    // multipliers' Schur complement loses rank (multipliers 1e43 to 1e61). A single such
    // iteration recovers (the anchored knee sleeve shows one or two); three in a row never did,
    // so the solve goes on as an interior-point method from the current lengths, the slack bars
    // lifted to a tenth of the mean strain. (Penalty iterations end a row.)
    if (pen) {
      breakdowns_in_a_row = 0;
    } else if (factorised) {
      const bool breakdown = !lambda.allFinite() || !delta.allFinite() || rec.stationarity > 1e6;
      breakdowns_in_a_row = breakdown ? breakdowns_in_a_row + 1 : 0;
    }
    if (!barrier && breakdowns_in_a_row >= 3) {
      // After a release of locks (below) the interior-point phase gets the budget it gets
      // after a stall.
      if (saved) saved->give_up_at = it + std::max(60, it + 1);
      enter_interior_point(it, 0.1, 0.01);
      next_stall_check = it + stall_window;
      rec.delta_norm2 = 0;
      result.history.push_back(rec);
      result.iterations = it + 1;
      continue;
    }
    // The objective is a sum of squares: a feasible point where it is zero is optimal, whatever
    // the factorisation says (at eps = 0 the system can be only semi-definite, and whether
    // CHOLMOD accepts it then depended on the BLAS thread count).
    if (!pen && rec.residual_norm2 <= 1e-30 && flat_enough(con)) {
      rec.delta_norm2 = 0;
      result.history.push_back(rec);
      result.iterations = it + 1;
      result.converged = true;
      break;
    }
    if (!factorised) {
      if (damping >= 1e8) {
        result.warnings.push_back("default mode: the system could not be factorised even with the largest damping; "
                                  "stopped at iteration " + std::to_string(it + 1));
        gave_up = true;
        break;
      }
      damping = std::min(std::max(damping * 10.0, 1e-10), 1e8);
      rec.delta_norm2 = 0;
      result.history.push_back(rec);
      result.iterations = it + 1;
      continue;
    }
    if (!delta.allFinite() || !lambda.allFinite()) {
      // A breakdown of the multiplier solve (an inconsistent linearisation): damp harder and
      // fall back to the penalty phase rather than take the step.
      if (++non_finite_steps > 20 && saved) {
        steps_not_finite = true;
        break;  // back to the saved iterate, below
      }
      if (non_finite_steps > 20)
        throw Error(ErrorCode::solver_failed, "default-mode step is not finite at iteration " + std::to_string(it + 1),
                    "the mesh may have degenerate triangles; validate it first");
      for (int b = 0; b < nb; ++b)
        if (at_bound[b] && eps[b] > 0) at_bound[b] = 0;
      multipliers.clear();
      sticky.clear();
      penalty_phase = true;
      damping = std::min(std::max(damping * 10.0, 1e-4), 1e8);
      rec.delta_norm2 = 0;
      result.history.push_back(rec);
      result.iterations = it + 1;
      continue;
    }
    if (pen) lambda = rho * (con.c + con.g * delta);
    nu = std::max(nu, 1.1 * (lambda.size() ? lambda.lpNorm<Eigen::Infinity>() : 0.0));
    auto merit = [&](double f, const Vec& c) { return pen ? f + 0.5 * rho * c.squaredNorm() : f + nu * c.lpNorm<1>(); };
    // Backtracking line search along delta on the merit f + nu |c|_1. A step is accepted on a
    // decrease of the merit or, against the Maratos effect (which rejects good full steps near
    // the solution because the violation grows by O(|delta|^2)), when the objective decreases
    // and the violation stays small.
    const double f0 = merit_objective(eps);
    const double c0 = con.c.size() ? con.c.lpNorm<Eigen::Infinity>() : 0.0;
    const double phi0 = merit(f0, con.c);
    // The exception is for a step of ordinary size; a step larger than the state itself (a
    // multiplier solve gone wild) must earn its way through the merit function.
    const bool maratos_allowed = !pen && delta.norm() <= 1.0 + eps.norm();
    bool accept = false;
    // Interior-point mode: no further than 0.995 of the way to the bound.
    double alpha_first = 1.0;
    if (barrier)
      for (int b = 0; b < nb; ++b)
        if (!fixed[b] && delta[b] < 0) alpha_first = std::min(alpha_first, -0.995 * eps[b] / delta[b]);
    double alpha = alpha_first;
    Vec trial;
    Constraints ct;
    for (int ls = 0; ls < 16 && !accept; ++ls, alpha *= 0.5) {
      trial = eps + alpha * delta;
      for (int b = 0; b < nb; ++b)
        if (!barrier && (trial[b] < 0 || (alpha == 1.0 && at_bound[b]))) trial[b] = 0;  // exactly on the bound
      ct = constraints_at(trial, false);
      const double f1 = merit_objective(trial);
      const double c1 = ct.c.size() ? ct.c.lpNorm<Eigen::Infinity>() : 0.0;
      const double phi = merit(f1, ct.c);
      // (The absolute slack lets a step that changes nothing be accepted at phi0 = 0.)
      accept = phi <= phi0 + 1e-12 * std::abs(phi0) + 1e-24 * scale ||
               (maratos_allowed && alpha == 1.0 && f1 <= f0 + 1e-12 * std::abs(f0) && c1 <= std::max(10.0 * c0, 1e-7));
      if (!accept && !pen && alpha == 1.0 && con.c.size() > 0) {
        // Second-order correction (Nocedal and Wright, 18.3): the full step left the curved
        // flat manifold by O(|delta|^2); pull it back with the least-change step that cancels
        // the constraint values at the trial point, then judge the corrected point.
        std::map<ConstraintKey, double> at_trial;
        for (int i = 0; i < ct.c.size(); ++i) at_trial[ct.keys[i]] = ct.c[i];
        Vec c_soc = Vec::Zero(con.c.size());
        for (int i = 0; i < con.c.size(); ++i) {
          auto f = at_trial.find(con.keys[i]);
          if (f != at_trial.end()) c_soc[i] = f->second;
        }
        Vec mu_soc = Vec::Zero(con.c.size());
        schur_solve(c_soc, mu_soc);
        Vec corrected = trial - solve_free(gt * mu_soc);
        bool inside = corrected.allFinite();
        if (barrier)
          for (int b = 0; b < nb && inside; ++b) inside = fixed[b] || corrected[b] > 0;
        if (inside) {
          for (int b = 0; b < nb; ++b)
            if (corrected[b] < 0 || at_bound[b]) corrected[b] = 0;
          Constraints cc = constraints_at(corrected, false);
          const double f2 = merit_objective(corrected);
          const double c2 = cc.c.size() ? cc.c.lpNorm<Eigen::Infinity>() : 0.0;
          if (merit(f2, cc.c) <= phi0 + 1e-12 * std::abs(phi0) + 1e-24 * scale ||
              (maratos_allowed && f2 <= f0 + 1e-12 * std::abs(f0) && c2 <= std::max(10.0 * c0, 1e-7))) {
            trial = corrected;
            ct = cc;
            accept = true;
          }
        }
      }
    }
    alpha *= 2.0;
    const bool first_trial = alpha == alpha_first;
    // A step the fraction to the boundary cut short is small because a bar is near its bound,
    // not because the iterate has stopped moving.
    const bool step_cut = barrier && alpha_first < 1.0;
    if (accept && alpha < 1.0)
      for (int b = 0; b < nb; ++b)
        if (at_bound[b] && trial[b] > 0) at_bound[b] = 0;
    if (accept) {
      ct = constraints_at(trial);  // before the working set below changes
      multipliers.clear();
      sticky.clear();
      for (int i = 0; i < con.c.size(); ++i) {
        multipliers[con.keys[i]] = lambda[i];
        // Boundary angle rows are g <= 0, binding with lambda >= 0; triangle rows are r >= 0,
        // binding with lambda <= 0.
        const double sign = con.keys[i].kind == RowKind::boundary_angle ? 1.0 : -1.0;
        if (con.keys[i].kind != RowKind::developability && sign * lambda[i] > 0) sticky[con.keys[i]] = 1;
      }
      // Without pressure anchors, a KKT step that left the flat manifold noticeably is
      // projected back (with anchors this was measured to slow the FEA cylinders down).
      if (!pen && !barrier && !has_pressure_rows && ct.max_defect > 1e-5) project_flat(trial, ct);
      rec.delta_norm2 = (trial - eps).squaredNorm();
      if (barrier) {
        // The bounds' multipliers follow their Newton step, no further than 0.995 of the way to
        // zero, and within a factor 1e10 of mu / eps (as IPOPT keeps them).
        Vec dz = Vec::Zero(nb);
        double alpha_z = 1.0;
        for (int b = 0; b < nb; ++b)
          if (!fixed[b]) {
            dz[b] = barrier_mu() / eps[b] - bound_dual[b] - bound_dual[b] / eps[b] * delta[b];
            if (dz[b] < 0) alpha_z = std::min(alpha_z, -0.995 * bound_dual[b] / dz[b]);
          }
        for (int b = 0; b < nb; ++b)
          if (!fixed[b]) {
            const double z = bound_dual[b] + alpha_z * dz[b];
            const double central = barrier_mu() / trial[b];
            bound_dual[b] = std::clamp(z, central / 1e10, central * 1e10);
          }
      }
      eps = trial;
      if (pen) {
        if (ct.max_defect > 0.9 * con.max_defect) rho_p = std::min(rho_p * 10.0, 1e6 * scale / gscale);
        if (ct.max_defect < 3e-2) {
          penalty_phase = false;
          damping = std::max(damping, 1e-4);
        }
      }
      con = ct;
      rejections_in_a_row = 0;
      damping = first_trial ? std::max(damping / 4.0, options.regularization) : std::min(damping * 4.0, 1e8);
      // The barrier is lowered once its own problem is nearly solved (first-order optimal to
      // ten times the barrier parameter, and nearly flat), or once the steps have died out.
      if (barrier && !pen && barrier_theta > barrier_theta_min &&
          ((rec.stationarity >= 0 && rec.stationarity <= 10.0 * barrier_theta && con.max_defect <= 1e-6) ||
           (rec.delta_norm2 <= result.tolerance && damping < 1.0 && !step_cut))) {
        lower_barrier();
        damping = std::max(damping, 1e-4);
      }
    } else {
      rec.delta_norm2 = 0;
      // The bound set was chosen for a step that is not taken: keep only bars that are at zero.
      for (int b = 0; b < nb; ++b)
        if (at_bound[b] && eps[b] > 0) at_bound[b] = 0;
      damping = std::min(damping * 30.0, 1e8);
      if (!pen && ++rejections_in_a_row >= 4 && con.max_defect > 1e-9) {
        // The KKT phase is stuck away from flatness: back to the penalty phase, stiffer.
        penalty_phase = true;
        rho_p = std::min(rho_p * 10.0, 1e6 * scale / gscale);
        damping = 1e-2;
        rejections_in_a_row = 0;
      }
    }
    rec.bars_at_zero = static_cast<int>(std::count(at_bound.begin(), at_bound.end(), 1));
    if (barrier)
      for (int b = 0; b < nb; ++b) rec.bars_at_zero += !fixed[b] && eps[b] < slack_strain;
    result.history.push_back(rec);
    result.iterations = it + 1;
    // Converged: a small step that is not small only because of heavy damping, and flat. In
    // the interior-point mode, at the last barrier parameter, also when first-order optimal to
    // ten times that parameter: a slack garment's steps keep creeping along directions that
    // no row determines (seen at 5e-12 for 400 iterations on the 8 mm cylinder with one strain
    // anchor, stationarity 1e-10) while nothing that matters moves.
    if (accept && !pen && damping < 1.0 && flat_enough(con) && (!barrier || barrier_theta <= barrier_theta_min) &&
        ((rec.delta_norm2 <= result.tolerance && !step_cut) ||
         (barrier && rec.stationarity >= 0 && rec.stationarity <= 10.0 * barrier_theta_min))) {
      // The step test also passes where bars locked on the bound by the anti-cycling rule want
      // to leave it while the rest is optimal: 11 of the 16 real-mesh cases that converged in
      // the sixth session did so at stationarity 0.09 to 1.8, the free bars at 1e-9 to 2e-7.
      // The locks are released and the solve goes on: the forearm, the liner with 3 and 4
      // anchors and the socks with 1 then converge first-order optimal. Where the bars lock
      // again with no progress, or going on takes longer than lock_release_budget, the
      // converged iterate is the answer, as before. (Going on from it by the interior-point
      // method instead was measured: within 60 iterations it converged only on the socks with
      // 4 anchors and the free forearm.)
      if (!barrier && worst_locked > 100.0 * worst_open && worst_locked > 1e-6 * grad_scale) {
        if (saved) {
          // Locked again: released again while each release lowers the stationarity by 30 %
          // or more (the forearm: 0.64, 0.017, then optimal; 0.13, 5.3e-3, 3.0e-3, then
          // optimal); otherwise back to the first converged iterate (the socks with 3 anchors:
          // 1.85, then 1.83).
          // Either way this iterate, flat and past the step test too, replaces the saved one
          // where it is lower by the objective.
          if (objective(eps) < objective(saved->eps)) *saved = {eps, result.history.back(), 0, SavedBecause::locked_bars, it + 1};
          if (!(rec.stationarity <= 0.7 * last_locked_stationarity)) {
            locked_again = true;
            break;
          }
        } else {
          saved = SavedIterate{eps, result.history.back(), 0, SavedBecause::locked_bars, it + 1};
        }
        saved->give_up_at = it + lock_release_budget;
        next_stall_check = it + stall_window;  // the window held the steps before the release
        last_locked_stationarity = rec.stationarity;
        // Every lock, not only those of the bars that want to leave (releasing only those, the
        // forearm with 1, 3 and 4 anchors did not converge within 60 iterations).
        for (int b = 0; b < nb; ++b) times_freed[b] = std::min(times_freed[b], max_times_freed - 1);
        continue;
      }
      result.converged = true;
      break;
    }
    // Stalled: flat, in the KKT phase, and the objective has not moved by more than 1e-7 of
    // itself over the last `stall_window` iterations while every step was below the tolerance.
    // Measured on the cut tights and the socks: the iterate then stays where it is for the rest
    // of max_iterations (stationarity stuck, steps 0 or 1e-15), so running on only costs time.
    if (!pen && flat_enough(con) && it + 1 >= stall_window && it >= next_stall_check) {
      const auto begin = result.history.end() - stall_window;
      double lo = begin->residual_norm2, hi = lo, biggest_step = 0;
      bool all_kkt = true;
      for (auto h = begin; h != result.history.end(); ++h) {
        lo = std::min(lo, h->residual_norm2);
        hi = std::max(hi, h->residual_norm2);
        biggest_step = std::max(biggest_step, h->delta_norm2);
        all_kkt &= h->stationarity >= 0;
      }
      if (all_kkt && hi - lo <= 1e-7 * std::abs(hi) && biggest_step <= result.tolerance) {
        // A stalled active set (flat, but short of first-order optimality; the liner and the
        // anchored knee sleeve) goes on as the interior-point method, entered gently (slack
        // bars lifted to 1e-3 of the mean strain or 1e-4, whichever is larger; theta 1e-6) so
        // as not to undo the progress. Should that phase fail, the stalled iterate is the
        // answer, as before; after a release of locks (above), the converged one before it.
        if (!barrier) {
          if (!saved) saved = SavedIterate{eps, result.history.back(), 0, SavedBecause::stalled, it + 1};
          // It gets as many iterations as the solve had, and at least 60 (it needed 27 to 37
          // on the liner and the knee sleeve).
          saved->give_up_at = it + std::max(60, it + 1);
          enter_interior_point(it, 1e-3, 1e-6);
          next_stall_check = it + stall_window;
          continue;
        }
        if (barrier_theta <= barrier_theta_min) {
          result.stalled = true;
          break;
        }
        // Stuck at this barrier parameter: lower it, and give the next one a full window.
        lower_barrier();
        damping = std::max(std::min(damping, 1e-2), 1e-4);
        next_stall_check = it + stall_window;
      }
    }
  }
  // Where going on from a saved iterate failed, that iterate is the answer; after a stall also
  // where the interior-point phase stalled itself no lower.
  if (saved && !result.converged &&
      (saved->because == SavedBecause::locked_bars || !result.stalled || objective(saved->eps) <= objective(eps))) {
    const std::string why = locked_again          ? "the bars locked again"
                            : steps_not_finite    ? "its steps were not finite"
                            : result.stalled      ? "it stalled"
                            : result.time_limited ? "time limit"
                            : gave_up             ? "gave up"
                            : result.iterations >= options.max_iterations ? "out of iterations"
                                                                          : "out of its iteration budget";
    if (saved->because == SavedBecause::stalled) {
      result.warnings.push_back("default mode: the interior-point phase after the stall at iteration " +
                                std::to_string(result.interior_point_from) + " did not converge (" + why +
                                "); the result is the stalled flat iterate it started from");
      result.stalled = true;
    } else {
      result.warnings.push_back(
          "default mode: converged at iteration " + std::to_string(saved->iteration) +
          " short of first-order optimality (stationarity " + format_number(saved->record.stationarity) +
          "): bars locked on the bound want to leave it; going on from there" +
          (result.interior_point_from > saved->iteration ? ", the locks released and then by the interior-point method,"
                                                         : " with the locks released") +
          " did not converge (" + why + "), so the result is that iterate");
      result.converged = true;
      result.stalled = false;
    }
    eps = saved->eps;
    result.history.push_back(saved->record);
    gave_up = false;
  }
  const Vec r = a * eps - t;
  result.final_residual_norm2 = r.dot(w2.asDiagonal() * r);
  result.final_delta_norm2 = result.history.empty() ? 0.0 : result.history.back().delta_norm2;
}

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

// The largest violation of flatness over every flatness row (flatness_row_violation).
double flatness_violation(const RelaxModel& model, const Vec& eps) {
  RowSelection selection;
  selection.linear_rows = false;
  selection.boundary_angle_rows = InequalityRows::all;
  selection.triangle_rows = InequalityRows::all;
  selection.jacobian = false;
  const RowEvaluation ev = evaluate_rows(model, eps, RelaxVariables::strain, selection);
  double worst = 0;
  for (size_t i = 0; i < ev.kinds.size(); ++i)
    worst = std::max(worst, flatness_row_violation(ev.kinds[i], ev.residual[static_cast<int>(i)]));
  return worst;
}

// Default mode, where the iteration ended without flat lengths (iteration or time limit, or it
// gave up): the nearest conformally flat tensile lengths of the last iterate, so that the
// pattern can still be cut; failing that, and only where the iterate is far from flat (a failed
// iteration, not one stopped on its way), those of the 3D surface. Both must keep the strain
// anchors. Returns whether it replaced `eps`.
bool project_to_flat_tensile(const RelaxModel& model, const RelaxOptions& options, RelaxResult& result, Vec& eps,
                             double violation_before) {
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
  result.warnings.push_back("default mode: the relaxed lengths are not flat (largest violation " +
                            format_number(violation_before) + " rad) and could not be made flat in tension (" + failure +
                            "); the pattern will not lie flat exactly");
  return false;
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
  const RelaxModel model = build_relax_model(garment, mo);
  RelaxResult result;
  result.mode = options.mode;
  result.pressure_model = model.pressure_model;
  result.warnings = model.warnings;
  Vec eps;
  if (model.bar_count == 0) {
    eps = Vec();
  } else if (options.mode == RelaxMode::paper) {
    solve_paper(model, options, deadline, result, eps);
  } else {
    bool gave_up = false;
    const RelaxResult before = result;
    solve_default(model, options, deadline, result, eps, false, gave_up);
    if (gave_up) {
      // Once more from a start that keeps every triangle (solve_default says why).
      RelaxResult again = before;
      Vec eps_again;
      bool gave_up_again = false;
      solve_default(model, options, deadline, again, eps_again, true, gave_up_again);
      if (!gave_up_again) {
        again.warnings.insert(again.warnings.begin(),
                              "default mode: the start strain " + format_number(result.initial_strain) +
                                  " degenerated triangles and the solve gave up after " + std::to_string(result.iterations) +
                                  " iterations; solved again from " + format_number(again.initial_strain) +
                                  ", the largest start that keeps them");
        result = std::move(again);
        eps = std::move(eps_again);
      }
    }
    if (!result.converged && !result.stalled) {
      const double violation = flatness_violation(model, eps);
      if (violation > options.flatness_tolerance) project_to_flat_tensile(model, options, result, eps, violation);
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
    double msq = 0;
    for (int c = 0; c < 2; ++c) {
      double s = 0;
      for (const auto& [b, v] : model.linear_rows[2 * i + c].coeffs) s += v * eps[b];
      msq += s * s;
    }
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
  // Where tension alone cannot balance: the nodes with the largest equilibrium residual.
  if (options.mode == RelaxMode::standard) {
    double pscale = 0;
    for (const auto& a : model.anchors)
      if (a.target == AnchorTarget::pressure) pscale = std::max(pscale, std::abs(a.value));
    std::vector<std::pair<double, int>> worst;
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      double sq = 0;
      for (int c = 0; c < 2; ++c) {
        double s = 0;
        for (const auto& [b, v] : model.linear_rows[2 * i + c].coeffs) s += v * eps[b];
        sq += s * s;
      }
      const double mag = std::sqrt(sq);
      if (mag > 1e-3 * std::max(pscale, 1.0)) worst.emplace_back(-mag, static_cast<int>(i));
    }
    std::sort(worst.begin(), worst.end());
    for (size_t k = 0; k < std::min<size_t>(5, worst.size()); ++k) {
      const VertexRef& ref = model.nodes[worst[k].second][0];
      result.diagnoses.push_back(
          {"needs_compression", ref.piece, ref.vertex, -1,
           "piece '" + garment.pieces[ref.piece].name + "', vertex " + std::to_string(ref.vertex) +
               ": the bars cannot balance in the tangent plane with tension alone (residual " + format_number(-worst[k].first) +
               " Pa" + (worst.size() > 5 ? ", one of " + std::to_string(worst.size()) + " such vertices" : "") +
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
