// The Jacobian of every row type of the relaxed-length problem against central finite
// differences, in both the paper's x variables and in strain variables.
#include "pattern/solve/relax_model.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "solve/solve_fixtures.h"

namespace pattern {
namespace {

// Two half-shells of a small cylinder, sewn on two seams: every row type occurs (a pressure
// anchor, a strain anchor, sewn nodes, sewn bars).
Garment small_garment(PressureModel model) {
  CylinderSpec spec;
  spec.radius = 20;
  spec.height = 24;
  spec.edge_length = 6;
  const auto shells = make_cylinder_half_shells(spec);
  Garment g = pattern::testing::make_garment({shells[0], shells[1]});
  g.material.pressure_model = model;
  pattern::testing::add_anchor(g, 0, Vec3(0, 20, 12), 50.0);
  pattern::testing::add_anchor(g, 1, Vec3(0, -20, 12), 0.2, AnchorTarget::strain);
  return g;
}

// Every inequality row, holding or not, so that a row can be followed across perturbations.
RowSelection every_row() {
  RowSelection s;
  s.boundary_angle_rows = InequalityRows::all;
  s.triangle_rows = InequalityRows::all;
  return s;
}

RelaxModel model_in_mode(const Garment& g, RelaxMode mode) {
  RelaxModelOptions o;
  o.mode = mode;
  return build_relax_model(g, o);
}

Eigen::VectorXd random_values(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.2, 0.6);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// Max |J - J_fd| over the rows of `kind`, relative to max |J|; and how many rows were checked.
std::pair<double, int> jacobian_error(const RelaxModel& model, const Eigen::VectorXd& x, RelaxVariables vars, RowKind kind) {
  const RowEvaluation base = evaluate_rows(model, x, vars, every_row());
  const Eigen::MatrixXd j = Eigen::MatrixXd(base.jacobian);
  double worst = 0, scale = 0;
  int rows = 0;
  for (int c = 0; c < model.bar_count; ++c) {
    const double h = 1e-6;
    Eigen::VectorXd xp = x, xm = x;
    xp[c] += h;
    xm[c] -= h;
    const RowEvaluation ep = evaluate_rows(model, xp, vars, every_row());
    const RowEvaluation em = evaluate_rows(model, xm, vars, every_row());
    // Rows are matched by (kind, where): the active set must not change under the perturbation.
    std::map<std::pair<int, int>, int> index_p, index_m;
    for (size_t i = 0; i < ep.kinds.size(); ++i) index_p[{static_cast<int>(ep.kinds[i]), ep.where[i]}] = static_cast<int>(i);
    for (size_t i = 0; i < em.kinds.size(); ++i) index_m[{static_cast<int>(em.kinds[i]), em.where[i]}] = static_cast<int>(i);
    for (size_t i = 0; i < base.kinds.size(); ++i) {
      if (base.kinds[i] != kind) continue;
      const auto key = std::make_pair(static_cast<int>(kind), base.where[i]);
      if (!index_p.count(key) || !index_m.count(key)) continue;
      const double fd = (ep.residual[index_p[key]] - em.residual[index_m[key]]) / (2 * h);
      worst = std::max(worst, std::abs(fd - j(static_cast<int>(i), c)));
      scale = std::max(scale, std::abs(j(static_cast<int>(i), c)));
      if (c == 0) ++rows;
    }
  }
  return {scale > 0 ? worst / scale : worst, rows};
}

// The solver's line search reads residuals only; they must be those of the full evaluation, bit
// for bit, or its accepted step would differ from the one the Jacobian is built for.
TEST(relax_model, residual_only_evaluation_gives_the_same_rows_and_residuals_without_a_jacobian) {
  const Garment g = small_garment(PressureModel::membrane);
  for (const RelaxMode mode : {RelaxMode::paper, RelaxMode::standard}) {
    const RelaxModel model = model_in_mode(g, mode);
    Eigen::VectorXd x = random_values(model.bar_count, 5);
    const auto& fb = model.face_bars[3];  // one violated triangle, as in the Jacobian test
    x[fb[0]] = 0.01;
    x[fb[1]] = x[fb[2]] = 4.0;
    for (const RelaxVariables vars : {RelaxVariables::root, RelaxVariables::strain})
      for (const InequalityRows which : {InequalityRows::violated, InequalityRows::all}) {
        RowSelection full;
        full.boundary_angle_rows = full.triangle_rows = which;
        RowSelection values_only = full;
        values_only.jacobian = false;
        const RowEvaluation a = evaluate_rows(model, x, vars, full);
        const RowEvaluation b = evaluate_rows(model, x, vars, values_only);
        ASSERT_GT(a.jacobian.nonZeros(), 0);
        EXPECT_EQ(b.jacobian.nonZeros(), 0);
        ASSERT_EQ(a.kinds, b.kinds);
        ASSERT_EQ(a.where, b.where);
        ASSERT_EQ(a.residual.size(), b.residual.size());
        for (int i = 0; i < a.residual.size(); ++i) EXPECT_EQ(a.residual[i], b.residual[i]) << "row " << i;
        EXPECT_EQ(a.weight, b.weight);
        int triangles = 0;
        for (RowKind k : a.kinds) triangles += k == RowKind::triangle;
        if (which == InequalityRows::all)
          EXPECT_EQ(triangles, static_cast<int>(model.face_bars.size()));
        else
          EXPECT_GE(triangles, 1);
        RowSelection no_linear = full;
        no_linear.linear_rows = false;
        const RowEvaluation c = evaluate_rows(model, x, vars, no_linear);
        EXPECT_EQ(c.kinds.size() + model.linear_rows.size(), a.kinds.size());
      }
  }
}

// Eq. 8's strict "< 2 pi": default mode's boundary angle rows hold at 1e-3 rad below it, so that
// no boundary vertex of the pattern can close to 2 pi, where its two boundary edges lie on each
// other (docs/solver.md item 19); paper mode's at 2 pi, as written.
TEST(relax_model, default_mode_keeps_boundary_angle_sums_a_milliradian_below_two_pi) {
  const Garment g = small_garment(PressureModel::membrane);
  const RelaxModel paper = model_in_mode(g, RelaxMode::paper);
  const RelaxModel standard = model_in_mode(g, RelaxMode::standard);
  EXPECT_EQ(paper.boundary_angle_margin, 0.0);
  EXPECT_EQ(standard.boundary_angle_margin, 1e-3);
  const Eigen::VectorXd eps = random_values(standard.bar_count, 23);
  const auto angle_rows = [&](const RelaxModel& model, RowKind kind) {
    const RowEvaluation ev = evaluate_rows(model, eps, RelaxVariables::strain, every_row());
    std::map<int, double> rows;
    for (size_t i = 0; i < ev.kinds.size(); ++i)
      if (ev.kinds[i] == kind) rows[ev.where[i]] = ev.residual[static_cast<int>(i)];
    return rows;
  };
  const std::map<int, double> in_paper = angle_rows(paper, RowKind::boundary_angle);
  const std::map<int, double> in_default = angle_rows(standard, RowKind::boundary_angle);
  ASSERT_FALSE(in_default.empty());
  ASSERT_EQ(in_paper.size(), in_default.size());
  for (const auto& [where, r] : in_default) EXPECT_NEAR(r - in_paper.at(where), 1e-3, 1e-12) << "row " << where;
  // The interior vertices' rows keep 2 pi in both modes.
  const std::map<int, double> interior_paper = angle_rows(paper, RowKind::developability);
  const std::map<int, double> interior_default = angle_rows(standard, RowKind::developability);
  ASSERT_FALSE(interior_default.empty());
  for (const auto& [where, r] : interior_default) EXPECT_EQ(r, interior_paper.at(where)) << "row " << where;
}

// Eq. 9's margin: a face whose relaxed lengths keep 0.5 % of slack (l_i + l_j = 1.005 l_k) gets
// its triangle row in paper mode, whose margin is 1 %, and not in default mode (0.1 %).
TEST(relax_model, paper_mode_keeps_one_percent_of_slack_in_the_triangle_inequality) {
  const Garment g = small_garment(PressureModel::membrane);
  for (const RelaxMode mode : {RelaxMode::paper, RelaxMode::standard}) {
    const RelaxModel model = model_in_mode(g, mode);
    EXPECT_EQ(model.triangle_margin, mode == RelaxMode::paper ? 1e-2 : 1e-3);
    const int f = 3;
    const auto& fb = model.face_bars[f];
    int k = 0;
    for (int c = 1; c < 3; ++c)
      if (model.lengths[fb[c]] > model.lengths[fb[k]]) k = c;
    const int i = fb[(k + 1) % 3], j = fb[(k + 2) % 3];
    // Unstrained longest side; the two others shortened by t (x^2 = 1/t - 1), so that the slack is 0.5 %.
    const double t = 1.005 * model.lengths[fb[k]] / (model.lengths[i] + model.lengths[j]);
    ASSERT_LT(t, 1.0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.bar_count);
    x[i] = x[j] = std::sqrt(1.0 / t - 1.0);
    RowSelection violated;
    const RowEvaluation rows = evaluate_rows(model, x, RelaxVariables::root, violated);
    bool found = false;
    for (size_t r = 0; r < rows.kinds.size(); ++r) found |= rows.kinds[r] == RowKind::triangle && rows.where[r] == f;
    EXPECT_EQ(found, mode == RelaxMode::paper) << to_string(mode);
  }
}

class RowJacobian : public ::testing::TestWithParam<std::tuple<RowKind, RelaxMode, RelaxVariables>> {};

TEST_P(RowJacobian, jacobian_matches_central_differences) {
  const auto [kind, mode, vars] = GetParam();
  Garment g = small_garment(PressureModel::membrane);
  testing::add_band(g, "band", 6.0, 18.0, 40.0);
  g.pressure_regions.back().evenness = 0.5;  // the per-node rows too
  RelaxModelOptions o;
  o.mode = mode;
  o.smoothing_weight = 0.1;  // default mode only: paper mode has no smoothing rows
  const RelaxModel model = build_relax_model(g, o);
  Eigen::VectorXd x = random_values(model.bar_count, 7);
  if (kind == RowKind::triangle) {
    // Make face 3 violate the triangle inequality: one bar unstretched, two stretched 4x.
    const auto& fb = model.face_bars[3];
    const double big = vars == RelaxVariables::root ? 2.0 : 4.0;
    x[fb[0]] = vars == RelaxVariables::root ? 0.1 : 0.01;
    x[fb[1]] = big;
    x[fb[2]] = big;
  }
  const RowEvaluation ev = evaluate_rows(model, x, vars, every_row());
  int present = 0;
  for (RowKind k : ev.kinds) present += k == kind;
  ASSERT_GT(present, 0) << "no row of kind " << to_string(kind) << " at this point";
  if (kind == RowKind::damping) {
    // Eq. 18 is a row on the update itself, delta_b = 0: residual 0 and Jacobian the identity.
    const Eigen::MatrixXd j = Eigen::MatrixXd(ev.jacobian);
    for (size_t i = 0; i < ev.kinds.size(); ++i)
      if (ev.kinds[i] == RowKind::damping) {
        EXPECT_EQ(ev.residual[static_cast<int>(i)], 0.0);
        EXPECT_EQ(j.row(static_cast<int>(i)).sum(), 1.0);
        EXPECT_EQ(j(static_cast<int>(i), ev.where[i]), 1.0);
      }
    return;
  }
  const auto [error, rows] = jacobian_error(model, x, vars, kind);
  EXPECT_LT(error, 1e-6) << to_string(kind) << " in " << to_string(mode) << " mode";
}

INSTANTIATE_TEST_SUITE_P(
    every_row_type, RowJacobian,
    ::testing::Values(std::make_tuple(RowKind::equilibrium, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::pressure, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::strain_anchor, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::region_pressure, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::developability, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::boundary_angle, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::triangle, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::sewn, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::damping, RelaxMode::paper, RelaxVariables::root),
                      std::make_tuple(RowKind::equilibrium, RelaxMode::standard, RelaxVariables::strain),
                      std::make_tuple(RowKind::pressure, RelaxMode::standard, RelaxVariables::strain),
                      std::make_tuple(RowKind::region_pressure, RelaxMode::standard, RelaxVariables::strain),
                      std::make_tuple(RowKind::developability, RelaxMode::standard, RelaxVariables::strain),
                      std::make_tuple(RowKind::triangle, RelaxMode::standard, RelaxVariables::strain),
                      std::make_tuple(RowKind::smoothing, RelaxMode::standard, RelaxVariables::strain)),
    [](const auto& info) {
      return std::string(to_string(std::get<0>(info.param))) + "_" + std::string(to_string(std::get<1>(info.param)));
    });

// How far `hessian` is from central differences of the gradient of sum_i w_i * row_i over the
// rows that `weight` gives a weight (kind, where -> w; 0 for the others), relative to its
// largest entry: the constraint-curvature terms of the Lagrangian's Hessian against the rows'
// own Jacobian.
double hessian_error_against_jacobian(const RelaxModel& model, const Eigen::VectorXd& eps, const Eigen::MatrixXd& hessian,
                                      const std::function<double(RowKind, int)>& weight) {
  auto gradient = [&](const Eigen::VectorXd& e) {
    const RowEvaluation ev = evaluate_rows(model, e, RelaxVariables::strain, every_row());
    Eigen::VectorXd w = Eigen::VectorXd::Zero(ev.residual.size());
    for (size_t i = 0; i < ev.kinds.size(); ++i) w[static_cast<int>(i)] = weight(ev.kinds[i], ev.where[i]);
    return Eigen::VectorXd(ev.jacobian.transpose() * w);
  };
  double worst = 0, scale = 0;
  for (int c = 0; c < model.bar_count; ++c) {
    Eigen::VectorXd p = eps, m = eps;
    p[c] += 1e-6;
    m[c] -= 1e-6;
    const Eigen::VectorXd fd = (gradient(p) - gradient(m)) / 2e-6;
    worst = std::max(worst, (fd - hessian.col(c)).cwiseAbs().maxCoeff());
    scale = std::max(scale, hessian.col(c).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 0.0);
  return worst / scale;
}

// n multipliers drawn uniformly from [-1, 1], the same for a seed.
std::vector<double> random_multipliers(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> m(n);
  for (auto& v : m) v = u(rng);
  return m;
}

// Every face's triangle row with a multiplier from random_multipliers.
std::vector<std::pair<int, double>> random_triangle_rows(const RelaxModel& model, unsigned seed) {
  const std::vector<double> mult = random_multipliers(model.face_bars.size(), seed);
  std::vector<std::pair<int, double>> rows;
  for (size_t f = 0; f < mult.size(); ++f) rows.emplace_back(static_cast<int>(f), mult[f]);
  return rows;
}

TEST(relax_model, angle_sum_hessian_matches_differences_of_the_jacobian) {
  const Garment g = small_garment(PressureModel::membrane);
  const RelaxModel model = build_relax_model(g, {});
  const Eigen::VectorXd eps = random_values(model.bar_count, 11);
  const std::vector<double> mult = random_multipliers(model.angle_rows.size(), 3);
  const Eigen::MatrixXd h = Eigen::MatrixXd(angle_sum_hessian(model, eps, mult));
  // The developability and boundary rows, weighted by their multipliers.
  EXPECT_LT(hessian_error_against_jacobian(model, eps, h,
                                           [&](RowKind kind, int where) {
                                             return kind == RowKind::developability || kind == RowKind::boundary_angle
                                                        ? mult[static_cast<size_t>(where)]
                                                        : 0.0;
                                           }),
            1e-5);
}

TEST(relax_model, sewn_nodes_merge_the_seam_vertices_of_both_pieces) {
  const Garment g = small_garment(PressureModel::membrane);
  const RelaxModel model = build_relax_model(g, {});
  int total = 0;
  for (const auto& p : g.pieces) total += p.mesh.vertex_count();
  int merged = 0;
  for (const auto& n : model.nodes) merged += static_cast<int>(n.size()) - 1;
  EXPECT_GT(g.sewn_nodes.size(), 0u);
  EXPECT_EQ(static_cast<int>(model.nodes.size()), total - merged);
  EXPECT_EQ(merged, static_cast<int>(g.sewn_nodes.size()));
}

// The triangle rows' curvature (add_triangle_row_curvature), diagonal, against central
// differences of their Jacobian, every face's row weighted by a random multiplier.
TEST(relax_model, triangle_row_curvature_matches_differences_of_the_jacobian) {
  const Garment g = small_garment(PressureModel::membrane);
  const RelaxModel model = build_relax_model(g, {});
  const Eigen::VectorXd eps = random_values(model.bar_count, 13);
  const std::vector<std::pair<int, double>> rows = random_triangle_rows(model, 5);
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(model.bar_count);
  add_triangle_row_curvature(model, eps, rows, diagonal);
  const Eigen::MatrixXd h = diagonal.asDiagonal();
  EXPECT_LT(hessian_error_against_jacobian(
                model, eps, h,
                [&](RowKind kind, int where) { return kind == RowKind::triangle ? rows[static_cast<size_t>(where)].second : 0.0; }),
            1e-5);
}

// With negative_kept below 1, each face's block loses that share of its negative curvature
// (the damped step's inertia correction, docs/solver.md item 18): at 0 the term is positive
// semidefinite, in between it is the affine mix of the two ends, and it only ever adds
// curvature. The multipliers are random, so the whole term is indefinite and the test can fail.
TEST(relax_model, angle_sum_hessian_loses_the_asked_share_of_its_negative_curvature) {
  const Garment g = small_garment(PressureModel::membrane);
  const RelaxModel model = build_relax_model(g, {});
  const Eigen::VectorXd eps = random_values(model.bar_count, 17);
  const std::vector<double> mult = random_multipliers(model.angle_rows.size(), 7);
  const Eigen::MatrixXd whole = Eigen::MatrixXd(angle_sum_hessian(model, eps, mult, 1.0));
  const Eigen::MatrixXd none = Eigen::MatrixXd(angle_sum_hessian(model, eps, mult, 0.0));
  const Eigen::MatrixXd quarter = Eigen::MatrixXd(angle_sum_hessian(model, eps, mult, 0.25));
  const double scale = whole.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0);
  const auto lowest = [](const Eigen::MatrixXd& m) { return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(); };
  EXPECT_LT(lowest(whole), -1e-3 * scale);
  EXPECT_GT(lowest(none), -1e-12 * scale);
  EXPECT_GT(lowest(none - whole), -1e-12 * scale);
  EXPECT_LT((quarter - (0.75 * none + 0.25 * whole)).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_EQ((Eigen::MatrixXd(angle_sum_hessian(model, eps, mult)) - whole).cwiseAbs().maxCoeff(), 0.0);
}

// The same for the triangle rows' diagonal term: at 0 no entry is negative, and in between the
// negative terms count by the share kept.
TEST(relax_model, triangle_row_curvature_loses_the_asked_share_of_its_negative_terms) {
  const Garment g = small_garment(PressureModel::membrane);
  const RelaxModel model = build_relax_model(g, {});
  const Eigen::VectorXd eps = random_values(model.bar_count, 19);
  const std::vector<std::pair<int, double>> rows = random_triangle_rows(model, 9);
  const auto diagonal = [&](double kept) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(model.bar_count);
    add_triangle_row_curvature(model, eps, rows, d, kept);
    return d;
  };
  const Eigen::VectorXd whole = diagonal(1.0), none = diagonal(0.0), quarter = diagonal(0.25);
  const double scale = whole.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(whole.minCoeff(), 0.0);
  EXPECT_GE(none.minCoeff(), 0.0);
  EXPECT_GE((none - whole).minCoeff(), 0.0);  // only the negative terms lose anything
  EXPECT_LT((quarter - (0.75 * none + 0.25 * whole)).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

}  // namespace
}  // namespace pattern
