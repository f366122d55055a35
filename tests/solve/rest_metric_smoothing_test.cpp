// The rows asking neighbouring triangles for the same rest metric: zero under any uniform rest
// metric (so that a garment stretched evenly, the FEA cylinders' Laplace solution, does not
// move), exact derivatives, and, in the solve, no ring of force-free diagonals stretched to
// absorb what the balance cannot meet.
#include "pattern/solve/rest_metric_smoothing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "pattern/error.h"
#include "pattern/mesh/generate.h"
#include "pattern/solve/relax.h"
#include "pattern/solve/relax_model.h"
#include "support/garment_fixtures.h"
#include "support/random_vector.h"

namespace pattern {
namespace {

using Vec = Eigen::VectorXd;

// Each bar's strain where the rest length is `rest(d)` for its 3D vector d.
template <typename Rest>
Vec strains_from_rest(const Garment& g, const RelaxModel& model, Rest rest) {
  Vec eps(model.bar_count);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      const Vec3 d = piece.mesh.positions[piece.topology.edges[e][1]] - piece.mesh.positions[piece.topology.edges[e][0]];
      eps[model.bar_offset[p] + e] = d.norm() / rest(d) - 1.0;
    }
  }
  return eps;
}

TEST(rest_metric_smoothing, rows_vanish_under_any_uniform_rest_metric_of_a_flat_piece) {
  CapSpec spec;
  spec.radius = 40.0;
  const Garment g = testing::make_garment({make_flat_disk(spec)}, false);
  const RelaxModel model = build_relax_model(g, {});
  const RestMetricSmoothing s = build_rest_metric_smoothing(model, 1.0);
  ASSERT_GT(s.pairs.size(), 100u);
  // A sheared and unevenly shrunk rest shape: every triangle's rest metric the same.
  Eigen::Matrix2d a;
  a << 0.8, 0.15, 0.0, 0.9;
  const Vec eps = strains_from_rest(g, model, [&](const Vec3& d) { return (a * Eigen::Vector2d(d.x(), d.y())).norm(); });
  EXPECT_GT(eps.maxCoeff(), 0.1);
  const NonlinearRows rows = rest_metric_rows(s, eps, model.bar_count, false);
  EXPECT_LT(rows.residual.lpNorm<Eigen::Infinity>(), 1e-9);
}

// Two triangles folded about their shared bar at a dihedral angle, under a rest shape that is
// an affine image of the pair unfolded: the rows vanish whatever the fold, and not under a
// rest shape that is not.
TEST(rest_metric_smoothing, rows_vanish_for_a_folded_pair_whose_unfolded_rest_shape_is_affine) {
  const double len = 10.0, a2 = 3.0, h2 = 7.0, a3 = 6.5, h3 = 5.0;
  Eigen::Matrix2d affine;
  affine << 0.85, 0.2, -0.1, 0.95;
  for (const double fold : {0.0, 0.4, 1.3, 2.6}) {
    TriangleMesh m;
    // v3 unfolds to (a3, -h3); folded, it turns about the x axis by `fold`.
    m.positions = {Vec3(0, 0, 0), Vec3(len, 0, 0), Vec3(a2, h2, 0), Vec3(a3, -h3 * std::cos(fold), h3 * std::sin(fold))};
    m.triangles = {{0, 1, 2}, {1, 0, 3}};
    const std::vector<Eigen::Vector2d> unfolded = {{0, 0}, {len, 0}, {a2, h2}, {a3, -h3}};
    const Garment g = testing::make_garment({m}, false);
    const RelaxModel model = build_relax_model(g, {});
    const RestMetricSmoothing s = build_rest_metric_smoothing(model, 1.0);
    ASSERT_EQ(s.pairs.size(), 1u);
    const Piece& piece = g.pieces[0];
    // Each bar's strain where the rest shape is `affine` applied to the pair laid out at `at`.
    const auto strains_from_layout = [&](const std::vector<Eigen::Vector2d>& at) {
      Vec out(model.bar_count);
      for (int e = 0; e < piece.topology.edge_count(); ++e) {
        const auto& ends = piece.topology.edges[e];
        const double rest = (affine * (at[ends[1]] - at[ends[0]])).norm();
        out[model.bar_offset[0] + e] = (m.positions[ends[1]] - m.positions[ends[0]]).norm() / rest - 1.0;
      }
      return out;
    };
    const NonlinearRows rows = rest_metric_rows(s, strains_from_layout(unfolded), model.bar_count, false);
    EXPECT_LT(rows.residual.lpNorm<Eigen::Infinity>(), 1e-9) << "fold " << fold;
    // The affine image of the pair with its second triangle mirrored across the bar (v3 at
    // (a3, +h3)), which is not an affine image of the pair unfolded.
    const Vec mirrored = strains_from_layout({{0, 0}, {len, 0}, {a2, h2}, {a3, h3}});
    EXPECT_GT(rest_metric_rows(s, mirrored, model.bar_count, false).residual.norm(), 1.0) << "fold " << fold;
  }
}

// The FEA cylinders' solution: hoop strain everywhere the same, none along the axis. The cut
// tube's rectangles (hoop chord by ring spacing) unfold into a strip, so its rest metric is
// uniform and the rows vanish, diagonals included.
TEST(rest_metric_smoothing, rows_vanish_on_a_cylinder_stretched_evenly_around) {
  CylinderSpec spec;
  spec.radius = 54.75;
  spec.edge_length = 8.0;
  const Garment g = testing::make_garment({make_cylinder_cut_open(spec)});
  const RelaxModel model = build_relax_model(g, {});
  const RestMetricSmoothing s = build_rest_metric_smoothing(model, 1.0);
  ASSERT_GT(s.pairs.size(), 100u);
  const double hoop = 0.1;
  const Vec eps = strains_from_rest(g, model, [&](const Vec3& d) {
    const double chord = std::hypot(d.x(), d.y());
    return std::hypot(chord / (1.0 + hoop), d.z());
  });
  EXPECT_NEAR(eps.maxCoeff(), hoop, 1e-12);
  const NonlinearRows rows = rest_metric_rows(s, eps, model.bar_count, false);
  EXPECT_LT(rows.residual.lpNorm<Eigen::Infinity>(), 1e-9);
  // Sheared in one quad (one diagonal stretched more), they do not.
  Vec sheared = eps;
  int diagonal = -1;
  for (int b = 0; b < model.bar_count && diagonal < 0; ++b)
    if (model.lengths[b] > 1.3 * spec.edge_length && !model.sewn[b]) diagonal = b;
  ASSERT_GE(diagonal, 0);
  sheared[diagonal] += 0.3;
  EXPECT_GT(rest_metric_rows(s, sheared, model.bar_count, false).residual.norm(), 100.0);
}

// Against central differences of f at x, every `stride`-th column of `derivative`: the largest
// error and the largest difference.
template <typename F>
std::pair<double, double> worst_difference_error(F f, const Vec& x, const Eigen::MatrixXd& derivative, int stride) {
  double worst = 0, largest = 0;
  for (int b = 0; b < x.size(); b += stride) {
    const double h = 1e-6;
    Vec plus = x, minus = x;
    plus[b] += h;
    minus[b] -= h;
    const Vec fd = (f(plus) - f(minus)) / (2 * h);
    worst = std::max(worst, (fd - derivative.col(b)).lpNorm<Eigen::Infinity>());
    largest = std::max(largest, fd.lpNorm<Eigen::Infinity>());
  }
  return {worst, largest};
}

TEST(rest_metric_smoothing, the_rows_jacobian_matches_finite_differences) {
  const Garment g = testing::tapered_sleeve();
  const RelaxModel model = build_relax_model(g, {});
  const RestMetricSmoothing s = build_rest_metric_smoothing(model, 0.5);
  const Vec eps = testing::random_vector(model.bar_count, 3, 0.0, 0.4);
  const NonlinearRows rows = rest_metric_rows(s, eps, model.bar_count, true);
  ASSERT_EQ(rows.jacobian.rows(), rows.residual.size());
  const Eigen::MatrixXd jac(rows.jacobian);
  const auto values = [&](const Vec& x) { return rest_metric_rows(s, x, model.bar_count, false).residual; };
  const auto [worst, largest] = worst_difference_error(values, eps, jac, 7);
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(worst, 1e-6 * largest);
  EXPECT_DOUBLE_EQ(rows.value, 0.5 * rows.residual.squaredNorm());
  // J'J plus the rows' own (diagonal) curvature is the exact Hessian of their value: the
  // gradient J'r's finite differences.
  ASSERT_EQ(rows.curvature.size(), model.bar_count);
  const Eigen::MatrixXd hessian = jac.transpose() * jac + Eigen::MatrixXd(rows.curvature.asDiagonal());
  const auto gradient = [&](const Vec& x) {
    const NonlinearRows r = rest_metric_rows(s, x, model.bar_count, true);
    return Vec(r.jacobian.transpose() * r.residual);
  };
  const auto [worst_h, largest_h] = worst_difference_error(gradient, eps, hessian, 11);
  EXPECT_GT(largest_h, 1.0);
  EXPECT_LT(worst_h, 1e-5 * largest_h);
  EXPECT_GT(rows.curvature.cwiseAbs().maxCoeff(), 1e-3 * largest_h);  // not negligible here
}

TEST(rest_metric_smoothing, weight_zero_gives_no_rows_and_a_negative_weight_is_refused) {
  const Garment g = testing::tapered_sleeve();
  const RelaxModel model = build_relax_model(g, {});
  EXPECT_TRUE(build_rest_metric_smoothing(model, 0.0).pairs.empty());
  EXPECT_THROW(build_rest_metric_smoothing(model, -1.0), Error);
  EXPECT_THROW(build_rest_metric_smoothing(model, std::nan("")), Error);
  RelaxOptions o;
  o.rest_metric_smoothing = -0.1;
  EXPECT_THROW(relax_lengths(g, o), Error);
  // Paper mode has none, and says so.
  o.mode = RelaxMode::paper;
  o.rest_metric_smoothing = 0.005;
  o.max_iterations = 2;
  const RelaxResult paper = relax_lengths(g, o);
  EXPECT_EQ(paper.rest_metric_smoothing, 0.0);
  EXPECT_TRUE(std::any_of(paper.warnings.begin(), paper.warnings.end(),
                          [](const std::string& w) { return w.find("rest_metric_smoothing") != std::string::npos; }));
}

bool diagnosed(const RelaxResult& r, const std::string& kind) {
  return std::any_of(r.diagnoses.begin(), r.diagnoses.end(), [&](const RelaxDiagnosis& d) { return d.kind == kind; });
}

// A tube that balances (Laplace's law, one anchor) keeps its force-free diagonals at the
// strains flatness gives them, near the hoop strain: nothing sheared, nothing diagnosed.
TEST(rest_metric_smoothing, a_balanced_tube_is_not_diagnosed_as_sheared) {
  Garment g = testing::sewn_half_shells();
  testing::add_anchor(g, 0, {0, 50, 50}, 50.0);
  const RelaxResult r = relax_lengths(g, {});
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.rest_metric_smoothing, 0.0);
  EXPECT_FALSE(diagnosed(r, "force_free_shear"));
}

// The tapered sleeve asked 50 Pa over all of it: no tension balances its taper with both ends
// free, and the frictionless compromise without these rows stretched a ring of force-free
// diagonals (membrane width 0) to strains over 3.
RelaxResult solve_sleeve(double mu, std::optional<double> metric_weight) {
  Garment g = testing::tapered_sleeve();
  g.material.friction = mu;
  testing::add_band(g, "all", -1.0, 101.0, 50.0);
  RelaxOptions o;
  o.rest_metric_smoothing = metric_weight;
  return relax_lengths(g, o);
}

TEST(rest_metric_smoothing, the_frictionless_taper_no_longer_stretches_a_ring_of_diagonals) {
  const RelaxResult without = solve_sleeve(0.0, std::nullopt);  // off by default, frictionless
  const RelaxResult with = solve_sleeve(0.0, 0.005);
  ASSERT_TRUE(without.converged);
  ASSERT_TRUE(with.converged);
  EXPECT_EQ(without.rest_metric_smoothing, 0.0);
  EXPECT_EQ(with.rest_metric_smoothing, 0.005);
  EXPECT_GT(without.pieces[0].metrics.strain_max, 3.0);
  EXPECT_LT(with.pieces[0].metrics.strain_max, 0.5);
  // Without the rows the solve says where it sheared: the ring's most stretched diagonal, at
  // vertex 187 (z = 30.8 mm), one of the sleeve's 55 force-free bars.
  const auto shear = std::find_if(without.diagnoses.begin(), without.diagnoses.end(),
                                  [](const RelaxDiagnosis& d) { return d.kind == "force_free_shear"; });
  ASSERT_NE(shear, without.diagnoses.end());
  EXPECT_EQ(shear->piece, 0);
  EXPECT_EQ(shear->vertex, 187);
  EXPECT_NE(shear->message.find("55 bars carry no force"), std::string::npos) << shear->message;
  EXPECT_NE(shear->message.find("rest_metric_smoothing"), std::string::npos);
  EXPECT_LE(with.iterations, 30);
  EXPECT_LE(with.pieces[0].metrics.E_theta_max, 1e-9);
  EXPECT_GE(with.pieces[0].metrics.strain_min, 0.0);
}

// With friction the cones hold the taper and leave the shear nearly free: without these rows
// the solve crept for over 400 iterations (measured: 428) towards a ring of diagonals at
// strains up to 1.7; with them (the default where there is friction) it converges in tens.
TEST(rest_metric_smoothing, with_friction_the_default_solve_converges_in_tens_of_iterations) {
  const RelaxResult by_default = solve_sleeve(0.2, std::nullopt);
  const RelaxResult without = solve_sleeve(0.2, 0.0);
  ASSERT_TRUE(by_default.converged);
  EXPECT_EQ(by_default.rest_metric_smoothing, 0.005);
  EXPECT_LE(by_default.iterations, 40);
  EXPECT_LT(by_default.pieces[0].metrics.strain_max, 0.5);
  EXPECT_LE(by_default.pieces[0].metrics.E_theta_max, 1e-9);
  EXPECT_GE(by_default.pieces[0].metrics.strain_min, 0.0);
  EXPECT_GT(without.pieces[0].metrics.strain_max, 1.0);
  EXPECT_TRUE(diagnosed(without, "force_free_shear"));  // 1.68 against the others' 0.35
}

}  // namespace
}  // namespace pattern
