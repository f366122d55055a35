#include "solve/relax_default.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/solve/bound_pivoting.h"
#include "pattern/solve/cetm.h"
#include "pattern/solve/conjugate_gradients.h"
#include "pattern/solve/dependent_rows.h"
#include "pattern/solve/friction_cone.h"
#include "pattern/solve/held_set_cholesky.h"
#include "pattern/solve/minimum_residual.h"
#include "pattern/solve/low_rank_update.h"

namespace pattern::relax_detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;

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

// Interior-point mode: the smallest barrier parameter theta (see DefaultSolve::barrier).
constexpr double barrier_theta_min = 1e-10;
constexpr int stall_window = 15;
// Second-order corrections of a rejected first trial, at most (IPOPT's max_soc is 4; each must
// lower the violation by 1 %, as its kappa_soc asks).
constexpr int max_corrections = 6;
// Inequality rows a step would cross that join the working set within one iteration, at most
// (damped_step). Measured on the tights at 16 mm: 2 at most in one iteration.
constexpr size_t max_rows_joined = 3;
// The shares of the flatness rows' negative curvature the step's matrix keeps, tried in turn
// where it is refused, and the damping above which the damping rises instead
// (DefaultSolve::damped_step, docs/solver.md item 18). The 0.99 rung is for the way out of a
// saddle point of the flat manifold, where the whole curvature's matrix is barely indefinite:
// along the way out, a step whose matrix has the curvature lambda' > 0 where the Hessian has
// lambda < 0 grows the gradient by 1 + |lambda| / lambda' a step, so the less curvature the
// convexified matrix adds, the sooner the iterate is out. The tights at 16 mm took 17 full
// steps at 0.9, the stationarity growing 1.06 to 1.2 times a step, before the whole curvature
// was accepted: 89 iterations, against 71 with this rung (twenty-second session, item 24).
constexpr std::array<double, 5> curvature_ladder = {1.0, 0.99, 0.9, 0.5, 0.0};
constexpr double curvature_cut_damping = 1e-2;
// A KKT step whose multipliers leave a stationarity above this has multipliers that do not
// balance the gradient: the step broke down (enter_interior_point_on_breakdowns), and its
// multipliers are not kept (take_step).
constexpr double unbalanced_stationarity = 1e6;

// The flatness rows of the working set at some lengths: their values, their gradients (the
// rows of `g`) and which rows they are; and the inequality rows that hold outside it, for the
// line search's ratio test (values and gradients, built with `g`).
struct Constraints {
  Vec c;
  SpMat g;
  std::vector<ConstraintKey> keys;
  double max_defect = 0;
  bool has_gradient = false;  // `g` built (constraints_at's with_gradient)
  Vec inactive_c;
  SpMat inactive_g;
  std::vector<ConstraintKey> inactive_keys;
};

// How far each row of `k` is from holding (flatness_row_violation), and the largest of those
// (0 without rows).
Vec violations(const Constraints& k) {
  Vec v(k.c.size());
  for (int i = 0; i < k.c.size(); ++i) v[i] = flatness_row_violation(k.keys[i].kind, k.c[i]);
  return v;
}

double largest_violation(const Constraints& k) { return k.c.size() ? violations(k).lpNorm<Eigen::Infinity>() : 0.0; }

// What a row that joins the working set within an iteration changes, to be put back should the
// step it gives break down (DefaultSolve::damped_step).
struct WorkingSet {
  Constraints con;
  std::vector<std::uint8_t> at_bound;
  std::set<ConstraintKey> sticky;
  double damping = 0;
  size_t rung = 0;
};

// The active set's stalled flat iterate, which the interior-point method goes on from; the
// answer should that not do better.
struct SavedIterate {
  Vec eps;
  RelaxIteration record;
  int give_up_at = 0;  // the going-on's last iteration
};

// What a part of an iteration leaves the loop to do.
enum class Next { go_on, next_iteration, stop };

// One iteration's linearisation at the current iterate, and the step computed from it.
struct Step {
  int it = 0;
  bool pen = false;  // a penalty-phase iteration
  Vec grad;
  Vec lambda;  // the multipliers of the working set's rows
  SpMat hl;    // the Lagrangian's Hessian, damped, without the dense rows' u u' (hl_times adds it)
  double gscale = 0;
  double rho = 0;
  SpMat gtg;  // G^T G
  SpMat m0;   // hl + rho G^T G, without u u' (solve_free adds it)
  SpMat gt;
  // The last step's multipliers of the working set's rows, and the flatness rows' curvature
  // they weight (linearise; not in the penalty phase).
  Vec last_lambda;
  AngleSumCurvature angle_curvature;
  std::vector<std::pair<int, double>> triangle_rows;  // (face, multiplier)
  Vec delta;
  bool factorised = true;
  bool qp_solved = true;  // bound pivoting found the QP's solution within its cap
  bool finite() const { return delta.allFinite() && lambda.allFinite(); }
  std::vector<ConstraintKey> joined_rows;  // rows that joined the working set for this step (damped_step)
  RelaxIteration rec;
};

// The merit's parts where the line search starts, and whether a full step may be taken by the
// Maratos exception.
struct MeritStart {
  double f = 0, c = 0, phi = 0;
  bool maratos_allowed = false;
};

// The inequality row outside the working set that a step meets first, and where.
struct RowCrossing {
  double alpha = 1.0;
  std::optional<ConstraintKey> row;
};

// What the line search along a step found.
struct LineSearch {
  bool accept = false;
  double alpha = 1.0;
  Vec trial;
  Constraints ct;
  bool first_trial = false;
  // A step the fraction to the boundary or a blocking row cut short is small because of that,
  // not because the iterate has stopped moving.
  bool step_cut = false;
  // The inequality row outside the working set that the step met first (the ratio test), and
  // whether it met it at once, so that no step is taken.
  std::optional<ConstraintKey> blocking;
  bool blocked_at_start = false;
  int corrections = 0;  // second-order corrections of the accepted point
};

class DefaultSolve {
 public:
  DefaultSolve(const RelaxModel& model, const NonlinearTerms& terms, const RelaxOptions& options,
               const Deadline& deadline, RelaxResult& result, Vec& eps, GaveUp& gave_up)
      : model(model),
        friction(terms.friction),
        rest_metric(terms.rest_metric),
        options(options),
        deadline(deadline),
        result(result),
        eps(eps),
        gave_up(gave_up),
        nb(model.bar_count),
        fixed(nb, 0),
        bound_dual(Vec::Zero(nb)),
        at_bound(nb, 0),
        cholesky(options.backend) {}

  void run(bool cap_start, const Vec& given_start);

 private:
  // Setting up.
  bool set_start(bool cap_start, const Vec& given_start);
  void set_objective();
  void start_from_flat();
  // What the iteration evaluates.
  double objective(const Vec& e) const;
  // |A e - t|^2_W2 plus the nonlinear rows' squares: what the records call the residual. At
  // the eps refresh_nonlinear_rows last evaluated them at, it takes their values from there.
  double residual_norm2(const Vec& e) const;
  // The gradient of the rows' squares (without the ridge); with nonlinear rows, at eps only,
  // whose rows refresh_nonlinear_rows computed.
  Vec rows_gradient() const;
  bool has_nonlinear_rows() const { return friction || rest_metric; }
  void refresh_nonlinear_rows();
  bool rows_evaluated_at(const Vec& e) const { return refreshed_at.size() == e.size() && refreshed_at == e; }
  void set_hdiag();  // hdiag from h and the dense rows
  double barrier_mu() const { return barrier ? barrier_theta * barrier_unit : 0.0; }
  void lower_barrier();
  double merit_objective(const Vec& e) const;
  Constraints constraints_at(const Vec& e, bool with_gradient = true) const;
  bool flat_enough(const Constraints& con) const;
  double damping_floor(bool pen, double objective_now) const;
  bool objective_fell(double before) const;
  bool held(int b) const { return fixed[b] || at_bound[b]; }
  bool project_flat(Vec& e, Constraints& c);
  void enter_interior_point(int it, double lift, double theta);
  void enter_interior_point_as_on_breakdowns(int it);
  // The steps of one iteration, in order.
  Step linearise(int it);
  void assemble(Step& s, double negative_kept);
  Vec solve_free(const Vec& v);
  // H_L v, the dense rows' term u u' v included (s.hl holds the sparse rows' part).
  Vec hl_times(const Step& s, const Vec& v) const;
  bool schur_multipliers(const Step& s, const Vec& rhs, Vec& x, const std::vector<std::uint8_t>& dropped);
  int schur_solve(const Step& s, const Vec& rhs, Vec& x);
  bool solve_with_held(Step& s);
  void solve_step(Step& s);
  Step damped_step(int it);
  WorkingSet working_set() const { return {con, at_bound, sticky, damping, rung}; }
  void restore(const WorkingSet& w);
  RowCrossing first_row_crossed(const Step& s, bool free_only) const;
  void measure_stationarity(Step& s);
  double gradient_scale(const Vec& grad) const;
  double stationarity(const Step& s, const Vec& lambda) const;
  void describe_iterate(Step& s);
  Next enter_interior_point_on_breakdowns(Step& s);
  Next stop_at_zero_objective(Step& s);
  Next recover_unfactorised(Step& s);
  Next recover_non_finite(Step& s);
  void set_merit_penalty(Step& s);
  double merit(const Step& s, double f, const Constraints& k) const;
  double ratio_test(const Step& s, LineSearch& ls) const;
  bool acceptable(const Step& s, const MeritStart& start, double f, const Constraints& k, bool full_step) const;
  bool correct(const Step& s, LineSearch& ls, const MeritStart& start, bool full_step);
  LineSearch line_search(const Step& s);
  void add_to_working_set(const ConstraintKey& key);
  void take_step(Step& s, LineSearch& ls);
  void update_bound_dual(const Step& s, const Vec& trial);
  void forget_choices_of(const Step& s);
  void reject_step(Step& s);
  void record(RelaxIteration& rec, int it);
  // An iteration that takes no step (a switch, a recovery, an end): its record, step 0.
  void record_without_step(RelaxIteration& rec, int it);
  Next converge(const Step& s, const LineSearch& ls);
  Next handle_stall(const Step& s);
  Next give_up_without_progress(const Step& s);
  Next switch_a_cycling_active_set(const Step& s);
  void restore_saved();

  const RelaxModel& model;
  // The balance rows as friction cones (friction_cone.h), where the garment has friction: then
  // they are not in `a`, and `h` is refreshed at every iteration (refresh_nonlinear_rows).
  const FrictionCone* friction;
  // Rows asking neighbouring triangles for the same rest metric (rest_metric_smoothing.h), in h
  // as the friction rows are.
  const RestMetricSmoothing* rest_metric;
  const RelaxOptions& options;
  const Deadline& deadline;
  RelaxResult& result;
  Vec& eps;
  GaveUp& gave_up;
  const int nb;

  // Fixed bars (their values are in eps).
  std::vector<std::uint8_t> fixed;
  // The objective 1/2 |A eps - t|^2_W2 + ridge/2 |eps - start_eps|^2 and its Hessian h.
  SpMat a;
  SpMat a_t;
  Vec t;
  Vec w2;
  SpMat h;
  Vec hdiag;
  Vec dense_diag;  // the dense rows' part of H's diagonal, |u_b|^2 per bar
  // With nonlinear rows: h without them, and those rows at eps (refresh_nonlinear_rows).
  SpMat h_fixed;
  NonlinearRows friction_at_eps;
  NonlinearRows rest_metric_at_eps;
  Vec refreshed_at;  // the eps they were last evaluated at
  // The dense rows' part of the Hessian, h_dense = u u': a pressure region's mean row has a
  // coefficient on every bar of the region, and its outer product in h would be a dense block
  // (on the graduated liner, 74 iterations took 475 s so). h holds the sparse rows only, and
  // solve_free applies the rank-k term by Woodbury's identity.
  Eigen::MatrixXd u;
  LowRankUpdate dense_rows;  // for the last prepare: u with the held rows zeroed
  double scale = 0;
  double ridge = 0;
  Vec start_eps;
  bool has_pressure_rows = false;

  // Interior-point mode (switched on where the bound active set breaks down,
  // enter_interior_point_on_breakdowns, or stalls, handle_stall): the bounds eps >= 0 become the
  // barrier -mu sum log eps over the free bars (mu = barrier_mu()),
  // in primal-dual form (the bounds' multipliers z with z eps -> mu). No bar is then on the
  // bound, so no flatness row is left without a free bar. mu = theta * |gradient| * mean
  // strain, theta from 0.01 (1e-6 after a stall) down to 1e-10 (from 0.1, the 8 mm cylinder with one strain anchor did not become flat in 500
  // iterations; from 0.01 it converged in 70, and the free knee sleeve ends at the same point
  // from either).
  bool barrier = false;
  double barrier_theta = 0, barrier_unit = 0;
  Vec bound_dual;

  // The bars held on the bound by the step's QP (solve_step), kept from one iteration to the
  // next as the start of the next QP's pivoting.
  std::vector<std::uint8_t> at_bound;
  std::map<ConstraintKey, double> multipliers;
  // Inequality rows (boundary angle, triangle) kept in the working set while their multiplier
  // binds, and the row a step was blocked by (add_to_working_set). A triangle row that is not
  // kept enters the step once violated, the step pulls the triangle back, and the next step
  // violates it again: on the free knee sleeve that zig-zag at a free-cuff bar near strain 1.02
  // held the stationarity at 8e-3 and stalled the solve after 123 iterations (docs/solver.md
  // item 10).
  std::set<ConstraintKey> sticky;
  HeldSetCholesky cholesky;

  double nu = 0;          // penalty of the merit function, only increased (reset on entering the interior point)
  double damping = 1e-2;  // Levenberg-Marquardt factor on diag(H) + mean diag(H)
  Constraints con;        // the working set at eps
  // Far from flat, the KKT step's linearisation is poor and may be inconsistent with the bounds;
  // a penalty phase (flatness as heavily weighted least squares, rho_p raised until the defect
  // falls) brings the iterate near, then the KKT phase makes it exact.
  bool penalty_phase = false;
  double rho_p = -1;
  int rejections_in_a_row = 0;
  // Steps refused in a row at the damping's cap with their QP solved (give_up_without_progress).
  int refused_at_cap = 0;
  int breakdowns_in_a_row = 0;  // KKT iterations whose multiplier solve broke down
  std::optional<SavedIterate> saved;
  int next_stall_check = 0;
  int non_finite_steps = 0;
  // The curvature_ladder share the last solve ended with: a re-solve within the iteration goes
  // on from it, the next iteration starts one rung above (damped_step).
  size_t rung = 0;
  double grad_scale = -1;         // |gradient|_inf at the first KKT iteration
  bool steps_not_finite = false;  // the going-on from a saved iterate ended so
};

void DefaultSolve::run(bool cap_start, const Vec& given_start) {
  gave_up = GaveUp::no;
  result.tolerance = options.tolerance.value_or(1e-12);
  if (!set_start(cap_start, given_start)) return;
  set_objective();
  start_from_flat();
  if (has_nonlinear_rows()) refresh_nonlinear_rows();
  if (options.bounds == BoundMethod::interior_point) {
    // The gradient at the start (the scale of the barrier; `scale` where it is zero).
    grad_scale = gradient_scale(rows_gradient());
    enter_interior_point(-1, 0.1, 0.01);
  }
  for (int it = 0; it < options.max_iterations; ++it) {
    if (deadline.passed()) {
      result.time_limited = true;
      break;
    }
    if (saved && it > saved->give_up_at) break;
    Step s = damped_step(it);
    measure_stationarity(s);
    describe_iterate(s);
    Next next = enter_interior_point_on_breakdowns(s);
    if (next == Next::go_on) next = stop_at_zero_objective(s);
    if (next == Next::go_on) next = recover_unfactorised(s);
    if (next == Next::go_on) next = recover_non_finite(s);
    if (next == Next::stop) break;
    if (next == Next::next_iteration) continue;
    set_merit_penalty(s);
    LineSearch ls = line_search(s);
    if (ls.blocked_at_start) {
      forget_choices_of(s);
      add_to_working_set(*ls.blocking);
      refused_at_cap = 0;  // the working set changed: the next step is another
      s.rec.blocked = true;
      record_without_step(s.rec, it);
      continue;
    }
    if (ls.accept)
      take_step(s, ls);
    else
      reject_step(s);
    record(s.rec, s.it);
    next = converge(s, ls);
    if (next == Next::go_on) next = handle_stall(s);
    if (next == Next::go_on) next = switch_a_cycling_active_set(s);
    if (next == Next::go_on) next = give_up_without_progress(s);
    if (next == Next::stop) break;
  }
  restore_saved();
  result.final_residual_norm2 = residual_norm2(eps);
  result.final_delta_norm2 = result.history.empty() ? 0.0 : result.history.back().delta_norm2;
}

// The fixed bars and their values, and the start of the free ones; false (gave_up) where
// `cap_start` would not lower the start.
bool DefaultSolve::set_start(bool cap_start, const Vec& given_start) {
  // Fixed bars and their values.
  fixed = held_bars(model);
  eps = Vec::Zero(nb);
  for (const auto& row : model.linear_rows)
    if (row.kind == RowKind::strain_anchor) eps[row.coeffs[0].first] = std::max(0.0, row.target);
  for (int b = 0; b < nb; ++b)
    if (model.sewn[b]) {
      if (eps[b] != 0)
        result.warnings.push_back("a strain anchor asks strain " + format_number(eps[b]) +
                                  " of a sewn bar; sewn bars stay unstretched (Assumption 5)");
      eps[b] = 0;
    }
  // Start: the uniform strain that meets the pressure anchors and regions on average (0 without).
  double sum = 0;
  int count = 0;
  // Only where a few bars under tension can give the pressure (not at a flat or concave point,
  // where the estimate would be huge).
  const auto add = [&](bool has_row, double value, const std::vector<std::pair<int, double>>& coeffs) {
    const double c = uniform_reach(model, coeffs);
    if (has_row && c > 0 && value > 0 && value / c < 2.0) {
      sum += value / c;
      ++count;
    }
  };
  for (const auto& an : model.anchors)
    if (an.target == AnchorTarget::pressure) add(an.has_row, an.value, an.pressure_coeffs);
  for (const auto& r : model.regions) add(r.has_row, r.value, r.pressure_coeffs);
  double start_strain = count > 0 ? sum / count : 0.0;
  if (cap_start) {
    const double cap = largest_start_keeping_triangles(model, fixed, eps);
    // Nothing to try again where the cap does not lower the start.
    if (!(cap < start_strain)) {
      gave_up = GaveUp::start_not_lowered;
      return false;
    }
    start_strain = cap;
  }
  result.bars_started_from_strains = 0;
  for (int b = 0; b < nb; ++b) {
    if (fixed[b]) continue;
    const bool given = given_start.size() == nb && std::isfinite(given_start[b]);
    eps[b] = given ? std::max(0.0, given_start[b]) : start_strain;
    result.bars_started_from_strains += given;
    // The given start's bars at zero start on the bound, as its solve left them: the bound
    // pivoting of the first step then starts from that solve's set instead of from none.
    if (given && eps[b] == 0) at_bound[b] = 1;
  }
  result.initial_strain = start_strain;
  return true;
}

void DefaultSolve::set_objective() {
  // Objective rows: equilibrium and pressure. A region's mean row (LinearRow::dense) stays in
  // a, for the objective and the gradient, but goes to the Hessian as a column of u.
  std::vector<Eigen::Triplet<double>> at;
  std::vector<double> target, weight;
  std::vector<std::uint8_t> is_dense;
  std::vector<const RelaxModel::LinearRow*> dense;
  for (const auto& row : model.linear_rows) {
    if (row.kind == RowKind::strain_anchor) continue;
    // Under friction the balance rows stay, lightly weighted (RelaxOptions::friction_margin).
    const bool balance = friction && row.kind == RowKind::equilibrium;
    if (balance && options.friction_margin == 0) continue;
    const int r = static_cast<int>(target.size());
    for (const auto& [b, c] : row.coeffs) at.emplace_back(r, b, c);
    target.push_back(row.target);
    weight.push_back(balance ? options.friction_margin * row.weight : row.weight);
    is_dense.push_back(row.dense());
    if (row.dense()) dense.push_back(&row);
  }
  a = SpMat(static_cast<int>(target.size()), nb);
  a.setFromTriplets(at.begin(), at.end());
  t = Eigen::Map<Vec>(target.data(), static_cast<int>(target.size()));
  w2 = Eigen::Map<Vec>(weight.data(), static_cast<int>(weight.size())).cwiseAbs2();
  u = Eigen::MatrixXd::Zero(nb, static_cast<int>(dense.size()));
  if (dense.empty()) {
    h = SpMat(a.transpose()) * w2.asDiagonal() * a;
  } else {
    const SpMat a_sparse = without_rows(a, is_dense);
    h = SpMat(a_sparse.transpose()) * w2.asDiagonal() * a_sparse;
    for (size_t j = 0; j < dense.size(); ++j)
      for (const auto& [b, c] : dense[j]->coeffs) u(b, static_cast<int>(j)) += std::abs(dense[j]->weight) * c;
  }
  dense_diag = u.rowwise().squaredNorm();
  scale = 0;
  for (int b = 0; b < nb; ++b) scale += h.coeff(b, b) + dense_diag[b];
  // With friction, the cones' rows count at their weight as if every node were outside its
  // cone (their Hessian there, E'E): a scale of the objective's own rows that does not depend
  // on the start. With the cones at weight 10 (friction_weight), the frictionless rows' scale took 107
  // iterations where this one takes 33 (the tapered sleeve at mu 0.2), and 101 where it takes
  // 54 (the graduated liner without evenness at mu 0.6).
  if (friction)
    for (const FrictionCone::Node& n : friction->nodes)
      for (const auto& row : n.balance)
        for (const auto& [b, c] : row) scale += n.weight * n.weight * c * c;
  scale = scale > 0 ? scale / nb : 1.0;
  // No bias towards any particular strain: a vanishing ridge only keeps H positive definite;
  // directions that no row determines are held by the Levenberg-Marquardt damping, whose floor
  // is options.regularization, so the iteration stops moving in them (as the paper's damping
  // rows do) instead of drifting.
  ridge = 1e-14 * scale;
  SpMat identity(nb, nb);
  identity.setIdentity();
  // + ridge/2 ||eps - eps_start||^2 with that vanishing ridge, around the start (start_from_flat may
  // move the start to its conformal projection).
  h += ridge * identity;
  start_eps = eps;
  h.makeCompressed();
  set_hdiag();
  a_t = a.transpose();
  // The nonlinear rows' part joins at the start's strains, once start_from_flat has settled
  // them (run).
  if (has_nonlinear_rows()) h_fixed = h;
}

// The nonlinear rows at eps and the Hessian with their Gauss-Newton term (exact where the cones
// are smooth, friction_cone.h) and the rest metric's curvature where that is not cut (below).
void DefaultSolve::refresh_nonlinear_rows() {
  // linearise runs again at the same eps when a row joins the working set or the working set
  // is restored, and once more at the start: the rows, and h, are what they were.
  if (rows_evaluated_at(eps)) return;
  refreshed_at = eps;
  h = h_fixed;
  if (friction) {
    friction_at_eps = friction_rows(*friction, eps, nb, true);
    const SpMat& j = friction_at_eps.jacobian;
    h += SpMat(j.transpose()) * j;
  }
  if (rest_metric) {
    rest_metric_at_eps = rest_metric_rows(*rest_metric, eps, nb, true);
    const SpMat& j = rest_metric_at_eps.jacobian;
    // With the rows' own curvature, the exact Hessian: their residuals do not vanish at the
    // optimum, and Gauss-Newton alone converged only linearly there. Where that curvature is
    // negative it takes at most half of the bar's Gauss-Newton diagonal: on a force-free
    // diagonal (membrane width 0) that is all of the bar's diagonal beside the ridge, and a
    // negative hdiag would turn the Levenberg-Marquardt term damping (hdiag + scale) negative,
    // so that raising the damping made the matrix less positive (a review found -52 on the
    // sleeve's sheared ring). The 16 real-mesh cases with these rows took 251 iterations so,
    // 243 uncut and 267 with the negative curvature cut at 0.
    const SpMat jtj = SpMat(j.transpose()) * j;
    const Vec curvature = rest_metric_at_eps.curvature.cwiseMax(-0.5 * Vec(jtj.diagonal()));
    h += jtj + SpMat(curvature.asDiagonal());
  }
  h.makeCompressed();
  set_hdiag();
}

void DefaultSolve::set_hdiag() {
  hdiag = h.diagonal();
  if (u.cols() > 0) hdiag += dense_diag;
}

// The working set at the start, the start projected onto flat lengths where that is better,
// and whether the solve begins in the penalty phase.
void DefaultSolve::start_from_flat() {
  con = constraints_at(eps);
  // Without pressure anchors (a free or sewn-rim piece that only has to be flattened), start
  // from the conformal projection. With anchors the penalty phase's path was measured to be
  // better (the projection's start put hundreds of bars on the bound on the FEA cylinders).
  for (const auto& row : model.linear_rows)
    has_pressure_rows |= row.kind == RowKind::pressure || row.kind == RowKind::region_pressure;
  if (!has_pressure_rows && con.max_defect > 1e-4 && project_flat(eps, con)) {
    start_eps = eps;
    // A given start's bar on the bound (set_start) that the projection lifted is free again.
    for (int b = 0; b < nb; ++b)
      if (at_bound[b] && eps[b] > 0) at_bound[b] = 0;
  }
  penalty_phase = con.max_defect > 1e-4;
  // A given start that is nearly flat (after the projection, for a piece without pressure
  // anchors) is trusted as Levenberg-Marquardt trusts a good guess: the damping starts low,
  // where from 1e-2 the first eight iterations only divide it by 4 towards its floor
  // (docs/solver.md item 23). A start far from flat takes the penalty phase, as any start.
  // The interior-point method (bounds: interior_point) sets its own damping after this.
  if (result.bars_started_from_strains > 0 && !penalty_phase) damping = 1e-5;
}

double DefaultSolve::objective(const Vec& e) const {
  return 0.5 * residual_norm2(e) + 0.5 * ridge * (e - start_eps).squaredNorm();
}

double DefaultSolve::residual_norm2(const Vec& e) const {
  const Vec r = a * e - t;
  const double linear = r.dot(w2.asDiagonal() * r);
  if (!has_nonlinear_rows()) return linear;
  const bool refreshed = rows_evaluated_at(e);
  double f = 0.0, m = 0.0;
  if (friction) f = refreshed ? friction_at_eps.value : friction_rows(*friction, e, nb, false).value;
  if (rest_metric) m = refreshed ? rest_metric_at_eps.value : rest_metric_rows(*rest_metric, e, nb, false).value;
  return linear + 2.0 * f + 2.0 * m;
}

Vec DefaultSolve::rows_gradient() const {
  // From the residual, not as H eps - A^T W t: the two terms are large and nearly cancel.
  Vec g = a_t * (w2.asDiagonal() * (a * eps - t));
  if (friction) g += friction_at_eps.jacobian.transpose() * friction_at_eps.residual;
  if (rest_metric) g += rest_metric_at_eps.jacobian.transpose() * rest_metric_at_eps.residual;
  return g;
}

void DefaultSolve::lower_barrier() {
  barrier_theta = std::max(barrier_theta_min, std::min(0.2 * barrier_theta, std::pow(barrier_theta, 1.5)));
}

double DefaultSolve::merit_objective(const Vec& e) const {
  double f = objective(e);
  if (!barrier) return f;
  const double m = barrier_mu();
  for (int b = 0; b < nb; ++b)
    if (!fixed[b]) {
      if (!(e[b] > 0)) return std::numeric_limits<double>::infinity();
      f -= m * std::log(e[b]);
    }
  return f;
}

// Without `with_gradient`, `g` is left empty: a later line-search trial needs the values only,
// and the accepted point is evaluated again with its gradient where it has none. Every
// inequality row is evaluated, those that hold too: the working set keeps binding ones
// (`sticky`), and the ratio test needs the others.
Constraints DefaultSolve::constraints_at(const Vec& e, bool with_gradient) const {
  const RowEvaluation ev =
      evaluate_rows(model, e, RelaxVariables::strain, flatness_rows(InequalityRows::all, with_gradient));
  std::vector<int> rows, inactive;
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
      use = violated || sticky.count(key);
      if (!use) inactive.push_back(static_cast<int>(i));
    }
    if (!use) continue;
    rows.push_back(static_cast<int>(i));
    out.keys.push_back(key);
  }
  out.c.resize(static_cast<int>(rows.size()));
  for (size_t r = 0; r < rows.size(); ++r) out.c[static_cast<int>(r)] = ev.residual[rows[r]];
  if (!with_gradient) return out;
  out.has_gradient = true;
  const SpMat jt = ev.jacobian.transpose();  // column i = row i's gradient
  const auto gather = [&](const std::vector<int>& which) {
    std::vector<Eigen::Triplet<double>> entries;
    for (size_t r = 0; r < which.size(); ++r)
      for (SpMat::InnerIterator it(jt, which[r]); it; ++it) entries.emplace_back(static_cast<int>(r), it.row(), it.value());
    SpMat g(static_cast<int>(which.size()), nb);
    g.setFromTriplets(entries.begin(), entries.end());
    return g;
  };
  out.g = gather(rows);
  out.inactive_g = gather(inactive);
  out.inactive_c.resize(static_cast<int>(inactive.size()));
  for (size_t r = 0; r < inactive.size(); ++r) {
    out.inactive_c[static_cast<int>(r)] = ev.residual[inactive[r]];
    out.inactive_keys.push_back(ConstraintKey{ev.kinds[inactive[r]], ev.where[inactive[r]]});
  }
  return out;
}

// Flat: the developability rows hold, and the inequality rows hold where they are violated.
bool DefaultSolve::flat_enough(const Constraints& con) const { return largest_violation(con) <= options.flatness_tolerance; }

// Projection onto flat lengths (discrete conformal equivalence, boundary kept); bars it
// would compress, and held bars, are reset. Returns whether it reduced the defect.
bool DefaultSolve::project_flat(Vec& e, Constraints& c) {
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
}

// From the current lengths: slack bars lifted to `lift` times the mean strain (at least 1e-4),
// the barrier at `theta`.
void DefaultSolve::enter_interior_point(int it, double lift, double theta) {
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
}

// Where the active set breaks down or cycles: slack bars lifted to a tenth of the mean strain,
// the barrier from theta 0.01, and a full window before the stall rule looks again.
void DefaultSolve::enter_interior_point_as_on_breakdowns(int it) {
  enter_interior_point(it, 0.1, 0.01);
  next_stall_check = it + stall_window;
}

// The gradient, the flatness rows' penalty rho G^T G and G^T, the last step's multipliers and
// the flatness rows' curvature at eps: what does not change while damped_step tries dampings
// and curvature shares (assemble).
Step DefaultSolve::linearise(int it) {
  Step s;
  s.it = it;
  s.pen = penalty_phase;
  if (has_nonlinear_rows()) refresh_nonlinear_rows();
  s.grad = rows_gradient() + ridge * (eps - start_eps);
  if (barrier)
    for (int b = 0; b < nb; ++b)
      if (!fixed[b]) s.grad[b] -= barrier_mu() / eps[b];
  s.gt = con.g.transpose();
  s.gtg = s.gt * con.g;
  double gscale = 0;
  for (int b = 0; b < nb; ++b) gscale += s.gtg.coeff(b, b);
  gscale = gscale > 0 ? gscale / nb : 1.0;
  s.gscale = gscale;
  if (rho_p < 0) rho_p = 1e2 * scale / gscale;
  s.rho = s.pen ? rho_p : 1e6 * scale / gscale;
  s.last_lambda = Vec::Zero(con.c.size());
  for (int i = 0; i < con.c.size(); ++i) {
    auto f = multipliers.find(con.keys[i]);
    if (f != multipliers.end()) s.last_lambda[i] = f->second;
  }
  if (!s.pen) {
    // The constraints' curvature (the multipliers times the angle sums' Hessians): without it
    // the steps along the flat manifold converge only linearly.
    std::vector<double> row_multiplier(model.angle_rows.size(), 0.0);
    for (int i = 0; i < con.c.size(); ++i)
      if (con.keys[i].kind != RowKind::triangle) row_multiplier[con.keys[i].where] = s.last_lambda[i];
    s.angle_curvature = angle_sum_curvature(model, eps, row_multiplier);
    // The triangle rows' curvature, likewise: without it the end of a solve with binding
    // triangle rows was linear (docs/solver.md item 16).
    for (int i = 0; i < con.c.size(); ++i)
      if (con.keys[i].kind == RowKind::triangle && s.last_lambda[i] != 0)
        s.triangle_rows.emplace_back(con.keys[i].where, s.last_lambda[i]);
  }
  return s;
}

// The damped Hessian of the Lagrangian, with `negative_kept` of the flatness rows' negative
// curvature, and the matrix M = H_L + rho G^T G, at the current damping; the multipliers start
// from the last step's.
void DefaultSolve::assemble(Step& s, double negative_kept) {
  s.lambda = s.last_lambda;
  s.hl = s.pen ? SpMat(h) : SpMat(h + assemble_curvature(s.angle_curvature, negative_kept));
  SpMat& hl = s.hl;
  Vec diag = Vec::Zero(nb);
  for (int b = 0; b < nb; ++b)
    diag[b] = damping * (hdiag[b] + scale) + (barrier && !fixed[b] ? bound_dual[b] / eps[b] : 0.0);
  if (!s.pen) add_triangle_row_curvature(model, eps, s.triangle_rows, diag, negative_kept);
  for (int b = 0; b < nb; ++b) hl.coeffRef(b, b) += diag[b];
  hl.makeCompressed();
  s.m0 = hl + s.rho * s.gtg;
  s.m0.makeCompressed();
}

// With the current factorisation of M (held bars eliminated): v's held entries are ignored
// and x's are zero (HeldSetCholesky::solve).
// With dense rows, M = M_s + u u' and M_s is what the Cholesky holds (low_rank_update.h).
Vec DefaultSolve::solve_free(const Vec& v) {
  return dense_rows.correct(cholesky.solve(v));
}

Vec DefaultSolve::hl_times(const Step& s, const Vec& v) const {
  Vec out = s.hl * v;
  if (u.cols() > 0) out += u * (u.transpose() * v);
  return out;
}

// (G M^-1 G') x = rhs, from x, over the rows not marked in `dropped` (empty: all rows; the
// dropped rows' entries of x are set to zero): true where x ends finite with the residual below
// the right-hand side. Where the working set's rows depend on the free bars the system is
// inconsistent. Conjugate gradients then stop where they stall (conjugate_gradients.h): on the
// liner scene the solve's CPU halved, its final solve in the same iterations to bit-identical
// lengths; where a stalled solve's multipliers are taken, a nonconvex path can move (the sewn
// saddles, the tights: docs/solver.md item 26). MINRES, where asked, ends there at a
// least-squares solution or at its own stall (minimum_residual.h, docs/solver.md item 27).
bool DefaultSolve::schur_multipliers(const Step& s, const Vec& rhs_all, Vec& x, const std::vector<std::uint8_t>& dropped) {
  const auto drop = [&](Vec& v) {
    if (!dropped.empty())
      for (int i = 0; i < v.size(); ++i)
        if (dropped[i]) v[i] = 0;
  };
  Vec rhs = rhs_all;
  drop(rhs);
  drop(x);
  const auto apply = [&](const Vec& v) {
    Vec out = con.g * solve_free(s.gt * v);
    drop(out);
    return out;
  };
  if (options.multipliers == MultiplierSolve::minres) {
    const MinimumResidualResult r = minimum_residual(apply, rhs, x);
    return x.allFinite() && r.residual_norm2 <= r.rhs_norm2;
  }
  Vec res = rhs - con.g * solve_free(s.gt * x);
  drop(res);
  const ConjugateGradientResult cg = conjugate_gradients(apply, rhs, x, {}, &res);
  return x.allFinite() && cg.residual_norm2 <= cg.rhs_norm2;
}

// The multipliers' solve; returns how many rows it dropped. Where conjugate gradients diverge,
// the working set's rows are dependent on the free bars (the bound holds bars some rows need)
// and inconsistent: on the knee sleeve with one anchor each of its 67 diverged solves had
// dependent rows (1 to 865), none of its 67 that converged had any, and the linearised rows'
// least-squares residual was 2e-4 to 8e5 of their values. (MINRES's residual cannot grow, nor
// its null-space step take it over the right-hand side's: it ends above only from a start that
// was, or by rounding where it hardly moved.) The solve is then made again over the rows a rank-revealing QR keeps (dependent_rows),
// the others' multipliers zero. Those multipliers are taken where their solve ends below the
// right-hand side and
// they balance the gradient (stationarity at most unbalanced_stationarity). Where they do not,
// the diverged ones stay: the breakdown handling reads them (not finite: back to the penalty
// phase; finite and unbalanced: a breakdown counted). Neither replacement held up on the
// 12 mm sewn saddles (docs/solver.md item 21): the kept rows' multipliers taken always left
// 82 of 120 flat, against 95; unbalanced ones made not finite, 11.
int DefaultSolve::schur_solve(const Step& s, const Vec& rhs, Vec& x) {
  const Vec start = x;
  if (schur_multipliers(s, rhs, x, {})) return 0;
  std::vector<std::uint8_t> column_free(nb);
  for (int b = 0; b < nb; ++b) column_free[b] = !held(b);
  const std::vector<std::uint8_t> dropped = dependent_rows(con.g, column_free);
  const int count = static_cast<int>(std::count(dropped.begin(), dropped.end(), 1));
  if (count == 0) return 0;
  Vec kept = start;
  if (!schur_multipliers(s, rhs, kept, dropped) || !(stationarity(s, kept) <= unbalanced_stationarity)) return 0;
  x = kept;
  return count;
}

// The step with the bars of `at_bound` held on the bound (moved to zero) and the others free:
// false where M, so reduced, is not positive definite. Bound pivoting changes a few bars per
// solve: on systems of 10k bars and more, HeldSetCholesky then updates the factorisation of an
// earlier set of the same M instead of factorising again (docs/solver.md item 22).
bool DefaultSolve::solve_with_held(Step& s) {
  s.rec.rows_dropped = 0;
  std::vector<std::uint8_t> held_bars(nb);
  for (int b = 0; b < nb; ++b) held_bars[b] = held(b);
  if (!cholesky.prepare(s.m0, held_bars)) return false;
  result.backend = cholesky.backend_name();
  if (u.cols() > 0) {
    Eigen::MatrixXd u_free = u;
    for (int b = 0; b < nb; ++b)
      if (held_bars[b]) u_free.row(b).setZero();
    if (!dense_rows.prepare(u_free, [&](const Vec& v) { return cholesky.solve(v); })) return false;
  }
  // Held bars move to their bound (or stay); the free ones see that move in grad and c.
  Vec fixed_step = Vec::Zero(nb);
  for (int b = 0; b < nb; ++b)
    if (at_bound[b]) fixed_step[b] = -eps[b];
  const Vec grad_f = s.grad + hl_times(s, fixed_step);
  const Vec c_f = con.c + con.g * fixed_step;
  // delta_f = -M^-1 (grad + rho G' c + G' lambda), lambda from the Schur complement
  // (G M^-1 G') lambda = c - G M^-1 (grad + rho G' c) (schur_multipliers).
  const Vec m_base = solve_free(grad_f + s.rho * (s.gt * c_f));
  if (s.pen) s.lambda.setZero();
  if (c_f.size() > 0 && !s.pen) s.rec.rows_dropped = schur_solve(s, c_f - con.g * m_base, s.lambda);
  s.delta = fixed_step - (m_base + solve_free(s.gt * s.lambda));
  return true;
}

// The step solves the QP  min 1/2 d' H_L d + grad' d  s.t.  G d = -c,  eps + d >= 0.
// Its bounds are found by block principal pivoting (pivot_bounds): bars that would go
// negative are put on the bound and bars on it whose multiplier is negative are freed, all at
// once while that lowers the count of such bars, one at a time otherwise (Murty's rule, which
// cannot cycle on a strictly convex QP). Before (fourth to seventh sessions) the exchanges were all at once, and a bar freed
// three times was locked on the bound for the rest of the solve: without the lock the cut
// socks' active set alternated between two sets whose steps undid each other, and with it 11
// of the 16 real-mesh cases that converged stopped short of first-order optimality, held up
// by locked bars (docs/solver.md item 5). Pivoting starts from the last iteration's set; it
// took 1 to 10 solves per step on the free socks. Where it has not settled after its cap
// (below), the last solve's step is taken, clipped at the bound.
void DefaultSolve::solve_step(Step& s) {
  s.delta = Vec::Zero(nb);
  s.factorised = true;
  if (barrier) {  // no bar is on the bound
    s.factorised = solve_with_held(s);
    s.qp_solved = s.factorised;
    s.rec.qp_solves = 1;
    return;
  }
  const double tol = 1e-12 * (s.grad.lpNorm<Eigen::Infinity>() + scale * 1e-12);
  // A free bar counts as past its bound only beyond rounding: a bar at zero that the flatness
  // rows keep there comes back at about -1e-15, and counted infeasible it was exchanged back
  // and forth by the single-pivot rule until the cap (the 8 mm cylinder with one strain
  // anchor, 14 pivots of one bar), or held on noise alone (268 and 1086 bars of the flat disk
  // and the zero-pressure cylinder, whose flatness rows then lost their free bars).
  const auto past_bound = [&](int b) { return eps[b] + s.delta[b] < -1e-12 * (1.0 + eps[b]); };
  // At most 20 solves (the old loop's cap): on the free and anchored knee sleeve the early
  // QPs, with thousands of bars changing sides, did not settle within 60 either, and those 60
  // solves cost 1.9 to 3.7 times the solve time (16.0 against 4.3 s free, 12.7 against 6.7 s
  // with three anchors; eighth session).
  BoundPivotingOptions pivoting_options;
  pivoting_options.max_solves = 20;
  // The time limit, between solves: a step so stopped counts as not solved
  // (recover_unfactorised ends the iteration, and the loop stops on the limit).
  pivoting_options.stop = [&] { return deadline.passed(); };
  const BoundPivotingResult pivoting =
      pivot_bounds(at_bound, [&](const std::vector<std::uint8_t>&, std::vector<int>& infeasible) {
        if (!solve_with_held(s)) return false;
        // The bounds' multipliers: the QP's stationarity on the held bars.
        const Vec z = s.pen ? Vec(hl_times(s, s.delta) + s.grad + s.rho * (s.gt * (con.c + con.g * s.delta)))
                            : Vec(hl_times(s, s.delta) + s.grad + s.gt * s.lambda);
        for (int b = 0; b < nb; ++b)
          if (!fixed[b] && (at_bound[b] ? z[b] < -tol : past_bound(b))) infeasible.push_back(b);
        return true;
      }, pivoting_options);
  s.factorised = !pivoting.solve_failed && !pivoting.stopped;
  s.qp_solved = pivoting.optimal;
  s.rec.qp_solves = pivoting.solves;
}

// The step of iteration `it`. Where its matrix (the damped Lagrangian's Hessian plus the
// flatness rows' penalty, held bars removed) is not positive definite, and the damping is at
// most curvature_cut_damping, each face's block of the flatness rows' curvature first loses a
// share of its negative curvature (curvature_ladder: 1 %, 10 %, half, all of it); beyond the
// ladder, or above that damping, the damping rises by 10. Each time the step is solved again
// within the iteration (IPOPT's inertia correction), up to the damping's cap of 1e8;
// recover_unfactorised gives up beyond it. The damping alone held back every direction to cure
// the few of negative curvature: on the tights at 16 mm it sat mostly at 1e-3 to 1e-2, just
// above where the matrix is refused (54 of iterations 20 to 110; 125 in all, 55 raises). All the
// negative curvature taken out at once let the damping fall to its floor, but left the steps 40
// times the curvature the whole Hessian has along them (114 iterations); with the ladder, 92
// (docs/solver.md item 18; 89 with item 19's boundary angle margin). Not above damping 1e-2:
// the liner scene enters the KKT phase at damping 160 with the penalty phase's multipliers,
// and there the ladder cut all the curvature from its second KKT iteration on, the line search
// cut the steps to 1/512, and the solve ended at another optimum, 25 % higher, after 377
// iterations. An iteration at damping up to 1e-2 starts one rung above where the last one
// ended (above it, with the whole curvature), and a step solved again within it (a row joined)
// where the last solve ended, so that refusals are not paid again every time; a joined row
// that leaves again (below) takes its rungs with it. A retry's bound pivoting goes
// on from the set the refused attempt reached: started again from the iteration's set, the
// benchmark's 16 real-mesh cases took 442 iterations instead of 453 but 129 s of CPU instead
// of 111, the knee sleeve with one anchor 21.7 s instead of 10.1.
//
// Where the step would cross an inequality row outside the working set, the row it meets first
// joins the working set and the step is solved again (a primal active-set method's add, taken
// within the iteration), up to max_rows_joined rows. Before, the ratio test cut the step
// short at the row, and the row joined only where the line search took that cut step whole:
// on the tights at 16 mm, a step at damping 8.5e-4 met a triangle row at 0.6 to 0.9 of its
// length, the trial there failed the merit (the angle sums' violation rose from 0.003 to 0.1),
// the line search halved it five times, the row stayed out, and the damping rose by 4; the next
// step, at 3.4e-3, missed the row; and so on, for 71 of 208 steps (docs/solver.md item 17).
// Rows join only after bound pivoting solved the QP, and not in the interior-point mode, which
// does no pivoting: on the free knee sleeve, whose early QPs do not settle within the
// pivoting's cap, re-solving them spent the 30 s the benchmark allows on 9 iterations. A row
// joins only where its free bars carry 1 % of its squared gradient: one whose bars are all
// held has none in the step's system. Should a joined row still break the step down (not
// finite, or ten times longer than the step without joined rows), it leaves, and the working
// set, bound set and damping go back to what they were: joining every crossed row at once, the
// tights' steps grew to 1e132 at iteration 18. The merit counts a joined row's room as no
// violation (DefaultSolve::merit).
Step DefaultSolve::damped_step(int it) {
  int qp_solves = 0, raises = 0, cuts = 0;
  rung = rung > 0 && !penalty_phase && damping <= curvature_cut_damping ? rung - 1 : 0;
  const auto solve_damped = [&] {
    size_t k = rung;
    Step s = linearise(it);
    const auto attempt = [&] {
      assemble(s, curvature_ladder[k]);
      solve_step(s);
      qp_solves += s.rec.qp_solves;
    };
    attempt();
    while (!s.factorised && !s.pen && k + 1 < curvature_ladder.size() && damping <= curvature_cut_damping &&
           !deadline.passed()) {
      ++k;
      attempt();
      ++cuts;
    }
    rung = k;
    while (!s.factorised && damping < 1e8 && !deadline.passed()) {
      damping = std::min(std::max(damping * 10.0, 1e-10), 1e8);
      attempt();
      ++raises;
    }
    s.rec.curvature_kept = curvature_ladder[k];
    return s;
  };
  const auto usable = [](const Step& s) { return s.factorised && s.finite(); };
  Step s = solve_damped();
  const double first_length = s.delta.norm();
  std::vector<ConstraintKey> joined_rows;
  while (joined_rows.size() < max_rows_joined && !s.pen && !barrier && usable(s) && s.qp_solved && !deadline.passed()) {
    const std::optional<ConstraintKey> row = first_row_crossed(s, true).row;
    if (!row) break;
    const WorkingSet before = working_set();
    sticky.insert(*row);
    con = constraints_at(eps);
    Step with_row = solve_damped();
    if (deadline.passed()) {
      s = std::move(with_row);  // the loop stops on the deadline: no time to solve again
      joined_rows.push_back(*row);
      break;
    }
    if (!usable(with_row) || with_row.delta.norm() > 10.0 * first_length) {
      restore(before);
      s = solve_damped();
      break;
    }
    s = std::move(with_row);
    joined_rows.push_back(*row);
  }
  s.rec.rows_joined = static_cast<int>(joined_rows.size());
  s.joined_rows = std::move(joined_rows);
  s.rec.qp_solves = qp_solves;
  s.rec.damping_raises = raises;
  s.rec.curvature_cuts = cuts;
  return s;
}

void DefaultSolve::restore(const WorkingSet& w) {
  con = w.con;
  at_bound = w.at_bound;
  sticky = w.sticky;
  damping = w.damping;
  rung = w.rung;
}

// First-order optimality of the current iterate, relative to the gradient at the first KKT
// iteration: the multipliers balance the gradient on the free bars, and no bar on the bound
// would rather move off it. Small steps alone do not show it: heavy damping makes them small
// too.
void DefaultSolve::measure_stationarity(Step& s) {
  const Vec& grad = s.grad;
  // Where the first KKT gradient is exactly zero (a free, nearly developable piece starts at
  // eps = 0 with a zero objective), the normal matrix's mean diagonal stands in for it, as for
  // the interior-point start: measured against 1e-300, a free cut cylinder with 1e-4 of its
  // edge as noise read stationarity 1e303, switched to the interior-point method on those
  // "breakdowns" at iteration 8 and ran to 500 iterations.
  if (grad_scale < 0 && !s.pen) grad_scale = gradient_scale(grad);
  if (!s.pen && s.factorised && s.finite()) s.rec.stationarity = stationarity(s, s.lambda);
}

// What stationarity is measured against: |gradient|_inf at the first KKT iteration once it is
// known (grad_scale), `grad`'s before; `scale` where that is zero.
double DefaultSolve::gradient_scale(const Vec& grad) const {
  if (grad_scale >= 0) return grad_scale;
  const double g0 = grad.lpNorm<Eigen::Infinity>();
  return g0 > 0 ? g0 : scale;
}

// First-order optimality with multipliers `lambda` (measure_stationarity; schur_solve, before
// the first KKT iteration's gradient is known, against the current one).
double DefaultSolve::stationarity(const Step& s, const Vec& lambda) const {
  const Vec stat = s.grad + s.gt * lambda;
  double worst = 0;
  for (int b = 0; b < nb; ++b)
    if (!fixed[b]) worst = std::max(worst, at_bound[b] ? std::max(0.0, -stat[b]) : std::abs(stat[b]));
  return worst / gradient_scale(s.grad);
}

void DefaultSolve::describe_iterate(Step& s) {
  s.rec.residual_norm2 = residual_norm2(eps);
  s.rec.max_angle_defect = con.max_defect;
  s.rec.step = damping;
  s.rec.barrier = barrier_theta;
  s.rec.working_rows = static_cast<int>(con.c.size());
}

// The bound active set breaks down where the optimum has most bars slack (the free knee
// sleeve: 3,118 of 7,275 bars at zero): its step drives bars negative, the bound takes
// them, the flatness rows are left with no free bar or one of tiny gradient, and the
// multipliers' Schur complement loses rank (multipliers 1e43 to 1e61). A single such
// iteration recovers (the anchored knee sleeve shows one or two); three in a row never did,
// so the solve goes on as an interior-point method from the current lengths, the slack bars
// lifted to a tenth of the mean strain. (Penalty iterations end a row.)
Next DefaultSolve::enter_interior_point_on_breakdowns(Step& s) {
  const int it = s.it;
  RelaxIteration& rec = s.rec;
  if (s.pen) {
    breakdowns_in_a_row = 0;
  } else if (s.factorised) {
    const bool breakdown = !s.finite() || rec.stationarity > unbalanced_stationarity;
    breakdowns_in_a_row = breakdown ? breakdowns_in_a_row + 1 : 0;
  }
  if (!barrier && breakdowns_in_a_row >= 3) {
    enter_interior_point_as_on_breakdowns(it);
    record_without_step(rec, it);
    return Next::next_iteration;
  }
  return Next::go_on;
}

// The objective is a sum of squares: a feasible point where it is zero is optimal, whatever
// the factorisation says (at eps = 0 the system can be only semi-definite, and whether
// CHOLMOD accepts it then depended on the BLAS thread count).
Next DefaultSolve::stop_at_zero_objective(Step& s) {
  RelaxIteration& rec = s.rec;
  if (!s.pen && rec.residual_norm2 <= 1e-30 && flat_enough(con)) {
    record_without_step(rec, s.it);
    result.converged = true;
    return Next::stop;
  }
  return Next::go_on;
}

Next DefaultSolve::recover_unfactorised(Step& s) {
  const int it = s.it;
  RelaxIteration& rec = s.rec;
  if (!s.factorised) {
    // damped_step stopped raising the damping: the time limit (the loop stops on it next), or
    // the cap.
    if (deadline.passed()) {
      record_without_step(rec, it);
      return Next::next_iteration;
    }
    result.warnings.push_back("default mode: the system could not be factorised even with the largest damping; "
                              "stopped at iteration " + std::to_string(it + 1));
    gave_up = GaveUp::unfactorisable;
    return Next::stop;
  }
  return Next::go_on;
}

Next DefaultSolve::recover_non_finite(Step& s) {
  const int it = s.it;
  RelaxIteration& rec = s.rec;
  if (!s.finite()) {
    // A breakdown of the multiplier solve (an inconsistent linearisation): damp harder and
    // fall back to the penalty phase rather than take the step.
    if (++non_finite_steps > 20 && saved) {
      steps_not_finite = true;
      return Next::stop;  // back to the saved iterate, restore_saved
    }
    if (non_finite_steps > 20) {
      // Not an error: a valid garment can break the multiplier solve down this often (a sewn
      // saddle pair, 50 mm, 6 mm edges, no anchor, where flatness under the seams would need
      // compression: it threw at iteration 136). The last finite iterate is the answer, made
      // flat and tensile after the solve where it is not.
      result.warnings.push_back("default mode: 21 steps were not finite (the multiplier solve broke down); stopped at "
                                "iteration " + std::to_string(it + 1) + " with the last finite iterate");
      return Next::stop;
    }
    for (int b = 0; b < nb; ++b)
      if (at_bound[b] && eps[b] > 0) at_bound[b] = 0;
    multipliers.clear();
    sticky.clear();
    penalty_phase = true;
    damping = std::min(std::max(damping * 10.0, 1e-4), 1e8);
    record_without_step(rec, it);
    return Next::next_iteration;
  }
  return Next::go_on;
}

void DefaultSolve::set_merit_penalty(Step& s) {
  Vec& lambda = s.lambda;
  if (s.pen) lambda = s.rho * (con.c + con.g * s.delta);
  nu = std::max(nu, 1.1 * (lambda.size() ? lambda.lpNorm<Eigen::Infinity>() : 0.0));
}

// The KKT phase's merit counts how far each row is from holding (flatness_row_violation), not
// its value: an inequality row in the working set with room to spare (one that joined it before
// the step reached it, damped_step) is not violated. The penalty phase's merit keeps the values,
// as its step's model does.
double DefaultSolve::merit(const Step& s, double f, const Constraints& k) const {
  return s.pen ? f + 0.5 * s.rho * k.c.squaredNorm() : f + nu * violations(k).lpNorm<1>();
}

// The ratio test of a primal active-set method (Nocedal and Wright, 16.5): the largest step
// length in (0, 1] at which no inequality row outside the working set is violated to first
// order, and the row that limits it (ls.blocking). Without it the line search only met such a
// row through the merit: on the liner with one anchor the steps ran into one triangle's row,
// its violation grew linearly with the step, and the damping climbed until nothing moved
// (stalled at stationarity 0.62 for 30 iterations).
double DefaultSolve::ratio_test(const Step& s, LineSearch& ls) const {
  if (s.pen) return 1.0;
  const RowCrossing first = first_row_crossed(s, false);
  ls.blocking = first.row;
  return first.alpha;
}

// The inequality row outside the working set that the step meets first, to first order, and
// the step length at which it does (1 where none is met); with `free_only`, among the rows
// with free bars to move.
RowCrossing DefaultSolve::first_row_crossed(const Step& s, bool free_only) const {
  RowCrossing first;
  if (con.inactive_c.size() == 0) return first;
  const Vec rate = con.inactive_g * s.delta;
  // Each row's squared gradient, whole and on the free bars.
  Vec whole, on_free_bars;
  if (free_only) {
    const SpMat squared = con.inactive_g.cwiseAbs2();
    Vec free_bar = Vec::Zero(nb);
    for (int b = 0; b < nb; ++b) free_bar[b] = held(b) ? 0.0 : 1.0;
    whole = squared * Vec::Ones(nb);
    on_free_bars = squared * free_bar;
  }
  for (int i = 0; i < rate.size(); ++i) {
    // Boundary angle rows hold at c <= 0, triangle rows at r >= 0.
    const bool triangle = con.inactive_keys[i].kind == RowKind::triangle;
    const double room = triangle ? con.inactive_c[i] : -con.inactive_c[i];
    const double towards = triangle ? -rate[i] : rate[i];
    if (!(towards > 0 && room >= 0 && room < first.alpha * towards)) continue;
    if (free_only && !(on_free_bars[i] > 0 && on_free_bars[i] >= 0.01 * whole[i])) continue;
    first.alpha = room / towards;
    first.row = con.inactive_keys[i];
  }
  return first;
}

// A trial point of objective `f` and constraint values `c` is taken on a decrease of the merit
// (the absolute slack lets a step that changes nothing be taken at a merit of 0) or, for a
// full step, by the Maratos exception: the objective does not rise and the violation stays
// within 10 times the current one (or 1e-7).
bool DefaultSolve::acceptable(const Step& s, const MeritStart& start, double f, const Constraints& k, bool full_step) const {
  if (merit(s, f, k) <= start.phi + 1e-12 * std::abs(start.phi) + 1e-24 * scale) return true;
  return full_step && start.maratos_allowed && f <= start.f + 1e-12 * std::abs(start.f) &&
         largest_violation(k) <= std::max(10.0 * start.c, 1e-7);
}

// Second-order corrections of a rejected first trial (Nocedal and Wright, 18.3), whole or cut
// short by the ratio test or the fraction to the boundary, for which only a lower merit will
// do (`full_step` false: no Maratos exception): the step left
// the curved flat manifold by O(|delta|^2); pull it back with the least-change step that
// cancels the constraint values at the trial point, judge the corrected point, and correct
// again from there while each correction lowers the violation by 1 %. One correction was
// all there was until the eighth session: on the free socks it left 0.0042 rad of a full
// step's 0.021, the step was cut to 1/32, and the active set crept on for 150 iterations.
bool DefaultSolve::correct(const Step& s, LineSearch& ls, const MeritStart& start, bool full_step) {
  Vec point = ls.trial;
  Constraints at_point = ls.ct;
  double c_last = at_point.c.size() ? at_point.c.lpNorm<Eigen::Infinity>() : 0.0;
  for (int k = 0; k < max_corrections; ++k) {
    std::map<ConstraintKey, double> at_trial;
    for (int i = 0; i < at_point.c.size(); ++i) at_trial[at_point.keys[i]] = at_point.c[i];
    Vec c_soc = Vec::Zero(con.c.size());
    for (int i = 0; i < con.c.size(); ++i) {
      auto f = at_trial.find(con.keys[i]);
      if (f != at_trial.end()) c_soc[i] = f->second;
    }
    Vec mu_soc = Vec::Zero(con.c.size());
    // Not schur_solve: its test of the multipliers' balance means nothing for a correction.
    schur_multipliers(s, c_soc, mu_soc, {});
    Vec corrected = point - solve_free(s.gt * mu_soc);
    bool inside = corrected.allFinite();
    if (barrier)
      for (int b = 0; b < nb && inside; ++b) inside = fixed[b] || corrected[b] > 0;
    if (!inside) return false;
    // As the trial itself: held bars reach the bound only with the full step.
    for (int b = 0; b < nb; ++b)
      if (corrected[b] < 0 || (full_step && at_bound[b])) corrected[b] = 0;
    Constraints cc = constraints_at(corrected, false);
    const double f2 = merit_objective(corrected);
    const double c2 = cc.c.size() ? cc.c.lpNorm<Eigen::Infinity>() : 0.0;
    if (acceptable(s, start, f2, cc, full_step)) {
      ls.trial = corrected;
      ls.ct = cc;
      ls.corrections = k + 1;
      return true;
    }
    if (!(c2 < 0.99 * c_last)) return false;
    c_last = c2;
    point = corrected;
    at_point = cc;
  }
  return false;
}

// Backtracking line search along delta on the merit (f + nu |c|_1 in the KKT phase, f + rho/2
// |c|^2 in the penalty phase), from the ratio test's step length. A step is accepted on a
// decrease of the merit or, against the Maratos effect (which rejects good full steps near
// the solution because the violation grows by O(|delta|^2)), when the objective decreases
// and the violation stays small.
LineSearch DefaultSolve::line_search(const Step& s) {
  const bool pen = s.pen;
  const Vec& delta = s.delta;
  LineSearch out;
  bool& accept = out.accept;
  Vec& trial = out.trial;
  Constraints& ct = out.ct;
  MeritStart start;
  start.f = merit_objective(eps);
  start.c = largest_violation(con);
  start.phi = merit(s, start.f, con);
  // The exception is for a step of ordinary size; a step larger than the state itself (a
  // multiplier solve gone wild) must earn its way through the merit function.
  start.maratos_allowed = !pen && delta.norm() <= 1.0 + eps.norm();
  accept = false;
  // Interior-point mode: no further than 0.995 of the way to the bound.
  double alpha_first = 1.0;
  if (barrier)
    for (int b = 0; b < nb; ++b)
      if (!fixed[b] && delta[b] < 0) alpha_first = std::min(alpha_first, -0.995 * eps[b] / delta[b]);
  const double alpha_block = ratio_test(s, out);
  if (out.blocking && alpha_block <= 1e-8) {
    out.blocked_at_start = true;  // the row joins the working set first
    return out;
  }
  if (alpha_block < alpha_first) {
    alpha_first = alpha_block;
  } else {
    out.blocking.reset();  // the fraction to the boundary, not the row, cuts the step
  }
  double alpha = alpha_first;
  for (int ls = 0; ls < 16 && !accept; ++ls, alpha *= 0.5) {
    trial = eps + alpha * delta;
    for (int b = 0; b < nb; ++b)
      if (!barrier && (trial[b] < 0 || (alpha == 1.0 && at_bound[b]))) trial[b] = 0;  // exactly on the bound
    // The first trial, usually the one taken, with its gradient; the others values only.
    ct = constraints_at(trial, ls == 0);
    accept = acceptable(s, start, merit_objective(trial), ct, alpha == 1.0);
    // Cut steps too: with whole steps alone corrected, 104 of the liner scene's 258 steps were
    // taken shorter than whole; with these, 42 of 136 (docs/solver.md item 5).
    if (!accept && !pen && ls == 0 && con.c.size() > 0) accept = correct(s, out, start, alpha == 1.0);
  }
  alpha *= 2.0;
  out.alpha = alpha;
  out.first_trial = alpha == alpha_first;
  // Only a step taken as far as its blocking row brings the row to its bound.
  if (!(accept && out.first_trial)) out.blocking.reset();
  out.step_cut = alpha_first < 1.0;
  return out;
}

// A row a step was blocked by joins the working set, and stays while its multiplier binds.
void DefaultSolve::add_to_working_set(const ConstraintKey& key) {
  sticky.insert(key);
  con = constraints_at(eps);
}

// An accepted step: the new working set and multipliers, the penalty phase's progress, the
// damping, and the barrier lowered where its own problem is nearly solved.
void DefaultSolve::take_step(Step& s, LineSearch& ls) {
  const bool pen = s.pen;
  const Vec& lambda = s.lambda;
  RelaxIteration& rec = s.rec;
  Vec& trial = ls.trial;
  Constraints& ct = ls.ct;
  if (ls.alpha < 1.0)
    for (int b = 0; b < nb; ++b)
      if (at_bound[b] && trial[b] > 0) at_bound[b] = 0;
  if (!ct.has_gradient) ct = constraints_at(trial);  // before the working set below changes
  multipliers.clear();
  sticky.clear();
  // Multipliers that do not balance the gradient are not kept: they would weight the next
  // iteration's flatness curvature and start its multiplier solve. Kept (stationarities of
  // 1e9 and more), the next iterations of the 12 mm sewn saddles were refused at every damping
  // up to 1e8 and the solves stopped; without them 87 of 120 converge instead of 52
  // (docs/solver.md item 20).
  const bool balanced = pen || rec.stationarity <= unbalanced_stationarity;
  for (int i = 0; i < con.c.size(); ++i) {
    if (balanced) multipliers[con.keys[i]] = lambda[i];
    // Boundary angle rows are g <= 0, binding with lambda >= 0; triangle rows are r >= 0,
    // binding with lambda <= 0.
    const double sign = con.keys[i].kind == RowKind::boundary_angle ? 1.0 : -1.0;
    if (con.keys[i].kind != RowKind::developability && sign * lambda[i] > 0) sticky.insert(con.keys[i]);
  }
  // Without pressure anchors, a KKT step that left the flat manifold noticeably is
  // projected back (with anchors this was measured to slow the FEA cylinders down).
  if (!pen && !barrier && !has_pressure_rows && ct.max_defect > 1e-5) project_flat(trial, ct);
  rec.delta_norm2 = (trial - eps).squaredNorm();
  rec.step_length = ls.alpha;
  rec.corrections = ls.corrections;
  if (barrier) update_bound_dual(s, trial);
  eps = trial;
  if (pen) {
    if (ct.max_defect > 0.9 * con.max_defect) rho_p = std::min(rho_p * 10.0, 1e6 * scale / s.gscale);
    if (ct.max_defect < 3e-2) {
      penalty_phase = false;
      damping = std::max(damping, 1e-4);
    }
  }
  con = ct;
  rejections_in_a_row = 0;
  refused_at_cap = 0;
  damping = ls.first_trial ? std::max(damping / 4.0, damping_floor(pen, rec.residual_norm2)) : std::min(damping * 4.0, 1e8);
  if (damping < options.regularization && !objective_fell(rec.residual_norm2)) damping = options.regularization;
  // The barrier is lowered once its own problem is nearly solved (first-order optimal to
  // ten times the barrier parameter, and nearly flat), or once the steps have died out.
  if (barrier && !pen && barrier_theta > barrier_theta_min &&
      ((rec.stationarity >= 0 && rec.stationarity <= 10.0 * barrier_theta && con.max_defect <= 1e-6) ||
       (rec.delta_norm2 <= result.tolerance && damping < 1.0 && !ls.step_cut))) {
    lower_barrier();
    damping = std::max(damping, 1e-4);
  }
  if (ls.blocking) {
    add_to_working_set(*ls.blocking);
    rec.blocked = true;
  }
}

// The bounds' multipliers follow their Newton step, no further than 0.995 of the way to
// zero, and within a factor 1e10 of mu / eps (as IPOPT keeps them). Before eps moves to `trial`.
void DefaultSolve::update_bound_dual(const Step& s, const Vec& trial) {
  const Vec& delta = s.delta;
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

// The Levenberg-Marquardt damping falls by 4 with every full step and rises with every cut
// or rejected one, down to options.regularization, which holds the directions the rows
// determine only weakly where the iteration put them. Where the optimum meets every row (the
// objective below 1e-6 of the first iteration's, as on the FEA cylinders) that floor only
// slowed the end, the finer the mesh the more: R 64.75 mm, 150 Pa, at 2 mm kept 0.77 of its
// residual per iteration (147 iterations); allowed down to a thousandth of the floor, 48.
// Elsewhere the floor stays: lowered on the liner scene, it moved the weakly determined
// directions until the front's flat lengths no longer laid out inside its outline (E_L 0.038),
// for the same objective to 15 digits. The penalty and interior-point phases keep it too.
double DefaultSolve::damping_floor(bool pen, double objective_now) const {
  const double start = result.history.empty() ? objective_now : result.history.front().residual_norm2;
  const bool meets_every_row = objective_now <= 1e-6 * start;
  return pen || barrier || !meets_every_row ? options.regularization : 1e-3 * options.regularization;
}

// Whether the step just taken lowered the least-squares objective by more than its rounding
// (1e-12 of it, or 1e-20 of where the iteration began, for problems whose minimum is zero).
// Where it did not, the damping goes back up to options.regularization before the step test
// reads the next step: below it, the vanishing ridge's pull on the directions no row
// determines (ridge / damping, 1e-4 of their distance from the start at 1e-10) made steps the
// test never saw below its tolerance (the 4 mm cylinder stepped 8e-12 for 480 iterations at
// its objective's floor, 4e-14).
bool DefaultSolve::objective_fell(double before) const {
  const double after = residual_norm2(eps);
  const double start = result.history.empty() ? before : result.history.front().residual_norm2;
  return before - after > 1e-12 * before + 1e-20 * start;
}

// The bound set and the rows that joined the working set were chosen for a step that is not
// taken: only bars at zero stay on the bound, and the joined rows leave.
void DefaultSolve::forget_choices_of(const Step& s) {
  for (int b = 0; b < nb; ++b)
    if (at_bound[b] && eps[b] > 0) at_bound[b] = 0;
  if (s.joined_rows.empty()) return;
  for (const auto& key : s.joined_rows) sticky.erase(key);
  con = constraints_at(eps);
}

void DefaultSolve::reject_step(Step& s) {
  s.rec.delta_norm2 = 0;
  forget_choices_of(s);
  refused_at_cap = damping >= 1e8 && s.qp_solved ? refused_at_cap + 1 : 0;
  damping = std::min(damping * 30.0, 1e8);
  if (!s.pen && ++rejections_in_a_row >= 4 && con.max_defect > 1e-9) {
    // The KKT phase is stuck away from flatness: back to the penalty phase, stiffer.
    penalty_phase = true;
    rho_p = std::min(rho_p * 10.0, 1e6 * scale / s.gscale);
    damping = 1e-2;
    rejections_in_a_row = 0;
  }
}

void DefaultSolve::record_without_step(RelaxIteration& rec, int it) {
  rec.delta_norm2 = 0;
  record(rec, it);
}

void DefaultSolve::record(RelaxIteration& rec, int it) {
  rec.bars_at_zero = static_cast<int>(std::count(at_bound.begin(), at_bound.end(), 1));
  if (barrier)
    for (int b = 0; b < nb; ++b) rec.bars_at_zero += !fixed[b] && eps[b] < slack_strain;
  result.history.push_back(rec);
  result.iterations = it + 1;
}

// Converged: a small step that is not small only because of heavy damping, and flat. In
// the interior-point mode, at the last barrier parameter, also when first-order optimal to
// ten times that parameter: a slack garment's steps keep creeping along directions that
// no row determines (seen at 5e-12 for 400 iterations on the 8 mm cylinder with one strain
// anchor, stationarity 1e-10) while nothing that matters moves.
Next DefaultSolve::converge(const Step& s, const LineSearch& ls) {
  const RelaxIteration& rec = s.rec;
  // A small step says the iterate is optimal only where it solves the QP (pivoting may stop
  // at its cap), or where the iterate is first-order optimal anyway.
  const bool step_means_optimal = s.qp_solved || (rec.stationarity >= 0 && rec.stationarity <= 1e-6);
  if (ls.accept && !s.pen && damping < 1.0 && flat_enough(con) && (!barrier || barrier_theta <= barrier_theta_min) &&
      ((rec.delta_norm2 <= result.tolerance && !ls.step_cut && step_means_optimal) ||
       (barrier && rec.stationarity >= 0 && rec.stationarity <= 10.0 * barrier_theta_min))) {
    result.converged = true;
    return Next::stop;
  }
  return Next::go_on;
}

// Stalled: flat, in the KKT phase, and the objective has not moved by more than 1e-7 of
// itself over the last `stall_window` iterations while every step was below the tolerance.
// Measured on the cut tights and the socks: the iterate then stays where it is for the rest
// of max_iterations (stationarity stuck, steps 0 or 1e-15), so running on only costs time.
Next DefaultSolve::handle_stall(const Step& s) {
  const int it = s.it;
  if (!s.pen && flat_enough(con) && it + 1 >= stall_window && it >= next_stall_check) {
    const auto begin = result.history.end() - stall_window;
    double lo = begin->residual_norm2, hi = lo, biggest_step = 0;
    bool all_kkt = true;
    for (auto entry = begin; entry != result.history.end(); ++entry) {
      lo = std::min(lo, entry->residual_norm2);
      hi = std::max(hi, entry->residual_norm2);
      biggest_step = std::max(biggest_step, entry->delta_norm2);
      all_kkt &= entry->stationarity >= 0;
    }
    if (all_kkt && hi - lo <= 1e-7 * std::abs(hi) && biggest_step <= result.tolerance) {
      // A stalled active set (flat, but short of first-order optimality; the liner and the
      // anchored knee sleeve) goes on as the interior-point method, entered gently (slack
      // bars lifted to 1e-3 of the mean strain or 1e-4, whichever is larger; theta 1e-6) so
      // as not to undo the progress. Should that phase fail, the stalled iterate is the
      // answer, as before.
      if (!barrier) {
        saved = SavedIterate{eps, result.history.back(), 0};
        // It gets as many iterations as the solve had, and at least 60 (it needed 27 to 37
        // on the liner and the knee sleeve).
        saved->give_up_at = it + std::max(60, it + 1);
        enter_interior_point(it, 1e-3, 1e-6);
        next_stall_check = it + stall_window;
        return Next::next_iteration;
      }
      if (barrier_theta <= barrier_theta_min) {
        result.stalled = true;
        return Next::stop;
      }
      // Stuck at this barrier parameter: lower it, and give the next one a full window.
      lower_barrier();
      damping = std::max(std::min(damping, 1e-2), 1e-4);
      next_stall_check = it + stall_window;
    }
  }
  return Next::go_on;
}

// An active set that is not flat can cycle: with MINRES's multipliers a 10 mm sewn saddle
// went back and forth between two iterates (largest angle defect 6.352e-3 and 8.929e-3 rad,
// full steps accepted both ways) from iteration 29 or before to the 500-iteration cap, and
// another stood still, not flat (8.89e-4 rad), its accepted steps of 1e-24. No breakdown was
// counted (MINRES's least-squares multipliers balance; conjugate gradients' diverged ones had
// not, and three such breakdowns switched those garments), and the stall rule waits for flat
// lengths. So where the lengths are not flat and, over stall_window accepted KKT steps, the
// objective and the largest angle defect have each come back to their values of two
// iterations before (to 1e-9 of themselves: a cycle of one or two iterates, or a standstill),
// the solve goes on by the interior-point method, as on breakdowns. (A cycle through a blocked
// step has a longer period in the history and is not seen.)
Next DefaultSolve::switch_a_cycling_active_set(const Step& s) {
  const int n = static_cast<int>(result.history.size());
  if (barrier || s.pen || flat_enough(con) || n < stall_window + 2) return Next::go_on;
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(a); };
  for (int i = n - stall_window; i < n; ++i) {
    const RelaxIteration& now = result.history[i];
    const RelaxIteration& before = result.history[i - 2];
    if (now.stationarity < 0 || !(now.step_length > 0)) return Next::go_on;
    if (!same(now.residual_norm2, before.residual_norm2) || !same(now.max_angle_defect, before.max_angle_defect))
      return Next::go_on;
  }
  enter_interior_point_as_on_breakdowns(s.it);
  return Next::next_iteration;
}

// In the interior-point mode no bar is on the bound, so no exchange is left to try: where the
// last stall_window iterations were all KKT steps (stationarity measured) whose line search
// cut them to under 1e-6 of their length (rejected ones count as cut), and the lengths are
// still not flat, the solve has stopped short of flatness (a penalty iteration in the window,
// stationarity unmeasured, keeps it going). It gives up, as where no damping
// factorises: relax_lengths then solves again from the capped start where that start is lower
// (only with pressure anchors: without them the start is zero), and makes the answer flat
// where it can. Measured on the sewn saddles with 12 mm edges (docs/solver.md item 20): with
// the multipliers of unbalanced steps no longer kept, 25 of 120 ran to the 500-iteration cap
// this way, at stationarities of 1e18 to 1e20 and step lengths of 1e-12 to 1e-10; giving up
// saved 11,000 of their iterations, but from where it stops, Gauss-Newton on flatness alone
// got two of them flat fewer (95 flat instead of 97).
Next DefaultSolve::give_up_without_progress(const Step& s) {
  const int n = static_cast<int>(result.history.size());
  // Every step refused at the damping's cap, its QP solved: the iterate, the gradient and the
  // damping no longer change, so neither will the next step (in the penalty phase nothing else
  // moves; the KKT phase goes back to it after four refusals while not flat). The graduated
  // tights' second pass with evenness 0.2 spent 475 of its 500 iterations so, then was
  // projected flat. Anything that lowers the damping (a barrier lowered, a phase switched)
  // ends the count's hold, and an accepted step resets it.
  {
    const bool refused = refused_at_cap >= stall_window && damping >= 1e8;
    if (refused) {
      result.warnings.push_back("default mode: every step was refused at the damping's cap (1e8) for " +
                                std::to_string(stall_window) + " iterations in a row (largest flatness violation " +
                                format_number(largest_violation(con)) + " rad); stopped at iteration " +
                                std::to_string(s.it + 1));
      gave_up = GaveUp::refused_at_cap;
      return Next::stop;
    }
  }
  if (!barrier || flat_enough(con) || n < stall_window || result.interior_point_from > n - stall_window)
    return Next::go_on;
  for (auto entry = result.history.end() - stall_window; entry != result.history.end(); ++entry)
    if (entry->stationarity < 0 || entry->step_length >= 1e-6) return Next::go_on;
  result.warnings.push_back("default mode: the interior-point method's steps were cut to under 1e-6 of their length for " +
                            std::to_string(stall_window) + " iterations in a row with the lengths not flat (largest " +
                            "violation " + format_number(largest_violation(con)) + " rad); stopped at iteration " +
                            std::to_string(s.it + 1));
  gave_up = GaveUp::no_progress;
  return Next::stop;
}

// Where going on from the stalled iterate failed, that iterate is the answer, unless the
// interior-point phase stalled itself lower.
void DefaultSolve::restore_saved() {
  if (saved && !result.converged && (!result.stalled || objective(saved->eps) <= objective(eps))) {
    const std::string why = steps_not_finite      ? "its steps were not finite"
                            : result.stalled      ? "it stalled"
                            : result.time_limited ? "time limit"
                            : gave_up != GaveUp::no ? "gave up"
                            : result.iterations >= options.max_iterations ? "out of iterations"
                                                                          : "out of its iteration budget";
    result.warnings.push_back("default mode: the interior-point phase after the stall at iteration " +
                              std::to_string(result.interior_point_from) + " did not converge (" + why +
                              "); the result is the stalled flat iterate it started from");
    result.stalled = true;
    eps = saved->eps;
    result.history.push_back(saved->record);
    gave_up = GaveUp::no;
  }
}

}  // namespace

void solve_default(const RelaxModel& model, const NonlinearTerms& terms, const RelaxOptions& options,
                   const Deadline& deadline, RelaxResult& result, Vec& eps, bool cap_start, const Vec& given_start,
                   GaveUp& gave_up) {
  DefaultSolve(model, terms, options, deadline, result, eps, gave_up).run(cap_start, given_start);
}

}  // namespace pattern::relax_detail
