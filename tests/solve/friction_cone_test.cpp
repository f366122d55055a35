// The friction cones: a vertex's tangential traction within mu times its pressure is held by
// the skin. The rows must be the exact derivatives of their squares, reduce to the frictionless
// balance at mu = 0, and let a tapered sleeve press evenly where friction holds its taper.
#include "pattern/solve/friction_cone.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/wear.h"
#include "pattern/mesh/generate.h"
#include "pattern/solve/relax.h"
#include "pattern/solve/relax_model.h"
#include "support/garment_fixtures.h"
#include "support/random_vector.h"

namespace pattern {
namespace {

using Vec = Eigen::VectorXd;

using testing::tapered_sleeve;

RelaxModel model_with_pressures(const Garment& g) {
  RelaxModelOptions o;
  o.node_pressures = true;
  o.smoothing_weight = 0.1;
  return build_relax_model(g, o);
}

Vec random_strains(int n, unsigned seed, double lo = 0.0, double hi = 0.2) { return testing::random_vector(n, seed, lo, hi); }

TEST(friction_cone, without_friction_the_rows_are_the_balance_rows_squares_and_hessian) {
  const Garment g = tapered_sleeve();
  const RelaxModel model = model_with_pressures(g);
  const FrictionCone cone = build_friction_cone(model, 0.0);
  const Vec eps = random_strains(model.bar_count, 7);
  const NonlinearRows rows = friction_rows(cone, eps, model.bar_count, true);
  // The balance rows as a matrix E.
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k < cone.nodes.size(); ++k)
    for (int c = 0; c < 2; ++c)
      for (const auto& [b, v] : cone.nodes[k].balance[c]) t.emplace_back(static_cast<int>(2 * k + c), b, v);
  Eigen::SparseMatrix<double> e(static_cast<int>(2 * cone.nodes.size()), model.bar_count);
  e.setFromTriplets(t.begin(), t.end());
  const Vec tau = e * eps;
  ASSERT_GT(tau.norm(), 0.0);
  EXPECT_NEAR(rows.value, 0.5 * tau.squaredNorm(), 1e-12 * tau.squaredNorm());
  const Eigen::MatrixXd h_rows = Eigen::MatrixXd(Eigen::SparseMatrix<double>(rows.jacobian.transpose() * rows.jacobian));
  const Eigen::MatrixXd h_balance = Eigen::MatrixXd(Eigen::SparseMatrix<double>(e.transpose() * e));
  EXPECT_LE((h_rows - h_balance).cwiseAbs().maxCoeff(), 1e-12 * h_balance.cwiseAbs().maxCoeff());
}

TEST(friction_cone, the_rows_give_the_exact_gradient_and_hessian_of_their_squares) {
  const Garment g = tapered_sleeve();
  const RelaxModel model = model_with_pressures(g);
  const FrictionCone cone = build_friction_cone(model, 0.3, 2.0);
  // Strains whose tractions leave some nodes inside their cone, some outside, and some not
  // pressing (the frictionless branch: on a convex surface that takes some negative strains,
  // which the rows take as any others).
  const Vec eps = random_strains(model.bar_count, 11, -0.1, 0.3);
  const NonlinearRows rows = friction_rows(cone, eps, model.bar_count, true);
  const auto value = [&](const Vec& x) { return friction_rows(cone, x, model.bar_count, false).value; };
  int inside = 0, outside = 0, not_pressing = 0;
  for (size_t k = 0; k < cone.nodes.size(); ++k) {
    const double p = linear_value(cone.nodes[k].pressure, eps);
    if (p <= 0)
      ++not_pressing;
    else
      (rows.residual[2 * k] == 0 ? inside : outside) += 1;
  }
  ASSERT_GT(inside, 0);
  ASSERT_GT(outside, 0);
  ASSERT_GT(not_pressing, 0);
  const Vec gradient = rows.jacobian.transpose() * rows.residual;
  const Eigen::SparseMatrix<double> hessian = rows.jacobian.transpose() * rows.jacobian;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Vec d(model.bar_count);
    for (int b = 0; b < model.bar_count; ++b) d[b] = u(rng);
    const double h = 1e-6;
    const double slope = (value(eps + h * d) - value(eps - h * d)) / (2 * h);
    EXPECT_NEAR(slope, gradient.dot(d), 1e-6 * std::abs(gradient.dot(d)) + 1e-9) << "trial " << trial;
    // The slope of the gradient along d: the Hessian times d, where no node crosses its cone's
    // edge between the two points (a small step).
    const double hh = 1e-7;
    const auto gradient_at = [&](const Vec& x) {
      const NonlinearRows r = friction_rows(cone, x, model.bar_count, true);
      return Vec(r.jacobian.transpose() * r.residual);
    };
    const Vec curvature = (gradient_at(eps + hh * d) - gradient_at(eps - hh * d)) / (2 * hh);
    const Vec expected = hessian * d;
    EXPECT_LE((curvature - expected).norm(), 1e-5 * expected.norm()) << "trial " << trial;
  }
}

// As mu goes to 0 the rows outside the cone (radial and tangential) tend to the balance rows:
// the Hessian is continuous at mu = 0.
TEST(friction_cone, a_vanishing_friction_gives_the_frictionless_hessian) {
  const Garment g = tapered_sleeve();
  const RelaxModel model = model_with_pressures(g);
  const Vec eps = random_strains(model.bar_count, 5, 0.05, 0.15);
  const auto hessian = [&](double mu) {
    const NonlinearRows rows = friction_rows(build_friction_cone(model, mu), eps, model.bar_count, true);
    return Eigen::MatrixXd(Eigen::SparseMatrix<double>(rows.jacobian.transpose() * rows.jacobian));
  };
  const Eigen::MatrixXd frictionless = hessian(0.0), nearly = hessian(1e-9);
  EXPECT_LE((nearly - frictionless).cwiseAbs().maxCoeff(), 1e-6 * frictionless.cwiseAbs().maxCoeff());
  // And they differ where friction is real.
  EXPECT_GT((hessian(0.1) - frictionless).cwiseAbs().maxCoeff(), 1e-3 * frictionless.cwiseAbs().maxCoeff());
}

TEST(friction_cone, a_negative_friction_coefficient_is_refused) {
  const Garment g = tapered_sleeve();
  const RelaxModel model = model_with_pressures(g);
  EXPECT_THROW(build_friction_cone(model, -0.1), Error);
  EXPECT_THROW(build_friction_cone(model, 0.3, 0.0), Error);
}

}  // namespace
}  // namespace pattern

namespace pattern {
namespace {

// A tapered sleeve asked 50 Pa over all of it, solved with the fabric's friction `mu`: the
// friction needed at the vertices off its openings, and the pressure there.
struct SleeveRun {
  RelaxResult result;
  Garment garment;
  std::vector<double> needed;  // tau / p
  std::vector<double> pressure;
};

SleeveRun run_sleeve(double mu, RelaxOptions o = {}) {
  SleeveRun run;
  Garment& g = run.garment;
  g = tapered_sleeve();
  g.material.friction = mu;
  testing::add_band(g, "all", -1.0, 101.0, 50.0);
  run.result = relax_lengths(g, o);
  const RelaxModel model = model_with_pressures(g);
  const FrictionCone cone = build_friction_cone(model, 0.0);
  Vec eps(model.bar_count);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    g.pieces[p].rest_lengths = run.result.pieces[p].rest_lengths;
    g.pieces[p].strains = run.result.pieces[p].strains;
    for (size_t e = 0; e < run.result.pieces[p].strains.size(); ++e)
      eps[model.bar_offset[p] + static_cast<int>(e)] = run.result.pieces[p].strains[e];
  }
  const Piece& piece = g.pieces[0];
  std::vector<std::uint8_t> opening(piece.mesh.vertex_count(), 0);
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.edge_kind[e] == EdgeKind::free) opening[piece.topology.edges[e][0]] = opening[piece.topology.edges[e][1]] = 1;
  for (const FrictionCone::Node& n : cone.nodes) {
    bool on_opening = false;
    for (const VertexRef& r : model.nodes[n.node]) on_opening |= opening[r.vertex] != 0;
    if (on_opening || n.pressure.empty()) continue;
    const double t0 = linear_value(n.balance[0], eps), t1 = linear_value(n.balance[1], eps);
    const double p = linear_value(n.pressure, eps);
    EXPECT_GT(p, 0.0) << "node " << n.node;
    run.pressure.push_back(p);
    run.needed.push_back(std::hypot(t0, t1) / p);
  }
  return run;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

// The summary of the friction needed under the patterns as cut (io.export's figure).
FrictionSummary friction_of_patterns(const SleeveRun& run) {
  const Piece& piece = run.garment.pieces[0];
  const FlattenResult flat = flatten_from_lengths(piece.mesh, piece.topology, piece.rest_lengths);
  EXPECT_LE(flat.length_error, 1e-9);
  const auto wear = garment_wear_figures(run.garment, {&flat.positions});
  return summarize_garment_friction(run.garment, wear);
}

bool diagnosed_beyond_friction(const RelaxResult& r) {
  return std::any_of(r.diagnoses.begin(), r.diagnoses.end(), [](const RelaxDiagnosis& d) {
    return d.kind == "needs_compression" && d.message.find("beyond what friction") != std::string::npos;
  });
}

// Membrane theory of a cone with free ends: the hoop tension's pull along the generators
// cannot be balanced without an axial force, which both free ends lack, so the frictionless
// balance is out of reach; held by friction, the hoop tension needs tau / p = tan(alpha).
TEST(friction_cone, a_sleeve_whose_taper_friction_holds_needs_the_tapers_friction_and_presses_evenly) {
  const double tan_alpha = (60.0 - 45.0) / 100.0;
  const SleeveRun frictionless = run_sleeve(0.0);
  const SleeveRun held = run_sleeve(2 * tan_alpha);
  ASSERT_TRUE(frictionless.result.converged);
  ASSERT_TRUE(held.result.converged);
  EXPECT_EQ(held.result.friction, 2 * tan_alpha);
  EXPECT_LE(held.result.pieces[0].metrics.E_theta_max, 1e-9);
  EXPECT_GE(held.result.pieces[0].metrics.strain_min, 0.0);
  ASSERT_GT(held.needed.size(), 100u);
  // Held: no vertex needs more friction than there is, and the typical one needs the taper's.
  EXPECT_LE(quantile(held.needed, 1.0), 2 * tan_alpha);
  EXPECT_NEAR(quantile(held.needed, 0.5), tan_alpha, 0.01);
  EXPECT_FALSE(diagnosed_beyond_friction(held.result));
  // The balance no longer fights the pressure: its 5 % to 95 % spread is under half the
  // frictionless solve's (measured: 7.8 Pa against 25.2).
  const double spread_held = quantile(held.pressure, 0.95) - quantile(held.pressure, 0.05);
  const double spread_frictionless = quantile(frictionless.pressure, 0.95) - quantile(frictionless.pressure, 0.05);
  EXPECT_LT(spread_held, 0.5 * spread_frictionless);
  // The patterns as cut say the same.
  const FrictionSummary summary = friction_of_patterns(held);
  EXPECT_EQ(summary.friction, 2 * tan_alpha);
  ASSERT_TRUE(summary.beyond_friction && summary.mean_excess);
  EXPECT_EQ(*summary.beyond_friction, 0.0);
  EXPECT_EQ(*summary.mean_excess, 0.0);
}

TEST(friction_cone, friction_short_of_the_taper_is_diagnosed_and_measured) {
  const double tan_alpha = (60.0 - 45.0) / 100.0;
  const SleeveRun short_of = run_sleeve(0.1);
  ASSERT_TRUE(short_of.result.converged);
  EXPECT_LE(short_of.result.pieces[0].metrics.E_theta_max, 1e-9);
  // The taper still needs its friction, more than the fabric has.
  EXPECT_GT(quantile(short_of.needed, 0.5), 0.1);
  EXPECT_NEAR(quantile(short_of.needed, 0.5), tan_alpha, 0.01);
  EXPECT_TRUE(diagnosed_beyond_friction(short_of.result));
  const FrictionSummary summary = friction_of_patterns(short_of);
  ASSERT_TRUE(summary.beyond_friction && summary.mean_excess);
  EXPECT_GT(*summary.beyond_friction, 0.5);
  // About (tan alpha - mu) p = 2.5 Pa beyond the cone, on average.
  EXPECT_GT(*summary.mean_excess, 1.0);
  EXPECT_LT(*summary.mean_excess, 5.0);
}

// Without the margin's balance rows the cones alone still give flat lengths in tension.
TEST(friction_cone, the_cones_alone_give_flat_tensile_lengths) {
  RelaxOptions o;
  o.friction_margin = 0.0;
  const SleeveRun run = run_sleeve(0.1, o);
  EXPECT_LE(run.result.pieces[0].metrics.E_theta_max, 1e-9);
  EXPECT_GE(run.result.pieces[0].metrics.strain_min, 0.0);
  EXPECT_TRUE(std::isfinite(run.result.final_residual_norm2));
  EXPECT_TRUE(diagnosed_beyond_friction(run.result));
}

TEST(friction_cone, friction_under_eq_5_or_not_a_number_is_refused) {
  Garment g = tapered_sleeve();
  testing::add_band(g, "all", -1.0, 101.0, 50.0);
  g.material.friction = 0.3;
  g.material.pressure_model = PressureModel::paper;
  EXPECT_THROW(relax_lengths(g, {}), Error);
  g.material.pressure_model = PressureModel::membrane;
  g.material.friction = std::nan("");
  EXPECT_THROW(relax_lengths(g, {}), Error);
  g.material.friction = 0.3;
  RelaxOptions o;
  o.friction_margin = -1.0;
  EXPECT_THROW(relax_lengths(g, o), Error);
}

TEST(friction_cone, paper_mode_keeps_the_papers_frictionless_balance) {
  RelaxOptions paper;
  paper.mode = RelaxMode::paper;
  paper.max_iterations = 20;
  const SleeveRun with = run_sleeve(0.3, paper);
  const SleeveRun without = run_sleeve(0.0, paper);
  EXPECT_EQ(with.result.friction, 0.0);
  EXPECT_TRUE(std::any_of(with.result.warnings.begin(), with.result.warnings.end(),
                          [](const std::string& w) { return w.find("material.friction") != std::string::npos; }));
  EXPECT_EQ(with.result.pieces[0].strains, without.result.pieces[0].strains);
}

}  // namespace
}  // namespace pattern
