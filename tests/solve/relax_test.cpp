// The relaxed-length solver on problems with known answers: the paper's FEA table (Table 2),
// analytic cases, flatness, tension, infeasibility, determinism.
#include "pattern/solve/relax.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <numbers>

#include "pattern/error.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/calibrate.h"
#include "solve/solve_fixtures.h"

namespace pattern {
namespace {

using pattern::testing::add_anchor;
using pattern::testing::half_shell_cylinder;
using pattern::testing::make_garment;

constexpr double pi = std::numbers::pi;

// The pattern's circumference at the anchor's height: the relaxed lengths of the hoop bars of
// that ring, over both half-shells.
double anchor_ring_circumference(const Garment& g, const RelaxResult& r) {
  const Piece& ap = g.pieces[0];
  const double z = ap.mesh.positions[ap.anchors[0].vertex].z();
  double c = 0;
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      const Vec3& a = piece.mesh.positions[piece.topology.edges[e][0]];
      const Vec3& b = piece.mesh.positions[piece.topology.edges[e][1]];
      if (std::abs(a.z() - z) < 1e-9 && std::abs(b.z() - z) < 1e-9) c += r.pieces[p].rest_lengths[e];
    }
  }
  return c;
}

bool warns(const RelaxResult& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

void expect_all_finite(const RelaxResult& r) {
  for (const auto& p : r.pieces) {
    for (double v : p.strains) ASSERT_TRUE(std::isfinite(v));
    for (double v : p.rest_lengths) ASSERT_TRUE(std::isfinite(v) && v > 0);
    ASSERT_TRUE(std::isfinite(p.metrics.E_F) && std::isfinite(p.metrics.E_theta_max));
  }
}

void check_fea_table(const std::vector<double>& edges,
                     Garment (*cylinder)(double, double, double) = pattern::testing::half_shell_cylinder) {
  // Calibrate from one row (R = 64.75, 50 Pa), then predict all six.
  const CalibrationRow row = paper_fea_table()[2];
  const double k = calibrate_membrane_stiffness({row}).value;
  EXPECT_NEAR(k, 10.04, 0.01);
  for (double edge : edges)
    for (const CalibrationRow& fea : paper_fea_table()) {
      Garment g = cylinder(fea.radius, edge, fea.pressure);
      ASSERT_FALSE(g.seams.empty()) << "the cylinder must be sewn";
      g.material.stiffness = k;
      const RelaxResult r = relax_lengths(g, {});
      ASSERT_TRUE(r.converged) << "R " << fea.radius << ", " << fea.pressure << " Pa, " << edge << " mm";
      const double c0 = anchor_ring_circumference(g, r);
      const double strain = 2 * pi * fea.radius / c0 - 1;
      std::cout << "R " << fea.radius << " p " << fea.pressure << " edge " << edge << ": " << r.iterations
                << " iterations, " << r.seconds << " s, strain " << strain << " (FEA " << fea.strain << ")" << std::endl;
      EXPECT_NEAR(strain / fea.strain, 1.0, 0.005)
          << "R " << fea.radius << ", " << fea.pressure << " Pa, " << edge << " mm: strain " << strain;
    }
}

TEST(relax_fea, pattern_circumference_strain_matches_all_six_fea_rows_at_8_mm) { check_fea_table({8.0}); }

TEST(relax_fea, one_tube_cut_along_one_seam_matches_all_six_fea_rows_at_8_mm) {
  check_fea_table({8.0}, pattern::testing::cut_tube_cylinder);
}

TEST(relax_fea, pattern_circumference_strain_matches_all_six_fea_rows_at_4_and_2_mm) {
  // Measured (ninth session): passes in 8.5 minutes; worst row 0.18 % at 4 mm (17 to 53
  // iterations) and 0.071 % at 2 mm (21 to 48 iterations; 101 to 147 before the lower damping
  // floor of docs/solver.md item 14).
  if (!std::getenv("PATTERN_SLOW_TESTS"))
    GTEST_SKIP() << "slow (about 9 minutes on 2 cores); set PATTERN_SLOW_TESTS=1 to run it";
  check_fea_table({4.0, 2.0});
}

TEST(relax_default, half_shell_cylinder_is_exactly_flat_tensile_and_converges_in_tens_of_iterations) {
  const Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  const RelaxResult r = relax_lengths(g, {});
  expect_all_finite(r);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 60);
  EXPECT_LE(r.final_delta_norm2, 1e-12);
  for (const auto& p : r.pieces) {
    EXPECT_LE(p.metrics.E_theta_max, 1e-9) << p.name;
    EXPECT_GE(p.metrics.strain_min, 0.0) << p.name;
  }
  ASSERT_TRUE(r.pieces[0].metrics.E_P.has_value());
  EXPECT_LT(*r.pieces[0].metrics.E_P_relative, 1e-6);
  // The sewn bars stay unstretched (Assumption 5).
  for (size_t p = 0; p < g.pieces.size(); ++p)
    for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e)
      if (g.pieces[p].edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(r.pieces[p].strains[e], 0.0);
}

// The FEA cylinder's optimum meets every row exactly (its objective goes to zero), so near it
// Gauss-Newton converges faster than linearly, unless the Levenberg-Marquardt damping holds it
// back: with the damping kept at 1e-7, the 5 mm cylinder kept 0.04 of its residual
// per iteration to the end (and the 2 mm one 0.77, 147 iterations). Its last steps must cut the
// residual by at least 1000 at once, and the answer must be what it was.
TEST(relax_default, zero_residual_cylinder_converges_faster_than_linearly_near_its_optimum) {
  Garment g = half_shell_cylinder(64.75, 5.0, 50.0);
  g.material.stiffness = calibrate_membrane_stiffness({paper_fea_table()[2]}).value;
  const RelaxResult r = relax_lengths(g, {});
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.final_delta_norm2, 1e-12);
  const double start = r.history.front().residual_norm2;
  double best_ratio = 1;
  for (size_t i = 1; i < r.history.size(); ++i) {
    const double before = r.history[i - 1].residual_norm2, after = r.history[i].residual_norm2;
    if (before < 1e-9 * start && before > 0 && r.history[i - 1].delta_norm2 > 0)
      best_ratio = std::min(best_ratio, after / before);
  }
  EXPECT_LT(best_ratio, 1e-3) << "linear convergence near the optimum";
  EXPECT_LT(r.history.back().residual_norm2, 1e-20 * start);
  const double strain = 2 * pi * 64.75 / anchor_ring_circumference(g, r) - 1;
  EXPECT_NEAR(strain / paper_fea_table()[2].strain, 1.0, 0.005);
}

// A free piece whose mesh is nearly developable (a cut-open cylinder, its vertices moved by
// 1e-4 of the edge) starts at eps = 0 with a zero objective and gradient. Measured against a
// zero gradient, its stationarity read 1e303, three such "breakdowns" switched it to the
// interior-point method, and it ran to 500 iterations; it must converge flat in tens.
TEST(relax_default, free_nearly_developable_piece_converges_without_switching_on_a_zero_start_gradient) {
  CylinderSpec spec;
  TriangleMesh m = make_cylinder_cut_open(spec);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const double k = static_cast<double>(v);
    m.positions[v] += 8e-4 * Vec3(std::sin(1.3 * k), std::cos(2.1 * k), std::sin(0.7 * k + 1));
  }
  const RelaxResult r = relax_lengths(make_garment({m}), {});
  expect_all_finite(r);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.interior_point_from, -1);
  EXPECT_LE(r.iterations, 60);
  EXPECT_FALSE(r.projected_flat);
  EXPECT_LE(r.pieces[0].metrics.E_theta_max, 1e-9);
  EXPECT_GE(r.pieces[0].metrics.strain_min, 0.0);
}

// A valid garment whose multiplier solve breaks down again and again: a sewn saddle pair
// (50 mm, 6 mm edges) with no anchor, which flatness under its seams would need compression
// for. Its 21st step that was not finite threw "step is not finite" (at iteration 136, found
// by a helper's search); the last finite iterate must be the answer instead, with a warning.
// How it ends depends on the BLAS kernel under CHOLMOD: on the machine it was found on its
// steps stopped being finite and Gauss-Newton on flatness alone made the last finite iterate
// flat; on the AMD EPYC of the fourteenth session the damping rises to its cap in iteration 16
// and neither the conformal flattening nor Gauss-Newton gets it flat (1.3e-3 rad; 9.8e-4 from
// the 3D surface too). Since the eighteenth session, which keeps no multipliers from steps that
// do not balance the gradient, it switches to the interior-point method at iteration 13 and
// gives up at 41, its steps cut to nothing, again 1.3e-3 rad from flat. Either way: no
// exception, finite, tensile, the seams unstretched, and an answer that is flat or a warning
// that says it is not.
TEST(relax_default, sewn_saddle_whose_steps_keep_breaking_down_gets_a_finite_tensile_answer_not_an_error) {
  SaddleSpec spec;
  spec.size = 50;
  spec.edge_length = 6;
  spec.curvature = 0.005;
  const Garment g = pattern::testing::sewn_saddle_pair(spec);
  RelaxResult r;
  ASSERT_NO_THROW(r = relax_lengths(g, {}));
  expect_all_finite(r);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(warns(r, "steps were not finite") || warns(r, "could not be factorised") ||
              warns(r, "steps were cut to under 1e-6 of their length"))
      << "the breakdown must be reported";
  // Its steps die out far from flat: the solve must end, not run to the iteration cap.
  EXPECT_LT(r.iterations, RelaxOptions{}.max_iterations);
  const bool said_not_flat = warns(r, "the pattern will not lie flat exactly");
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    if (!said_not_flat) EXPECT_LE(r.pieces[p].metrics.E_theta_max, 1e-9) << g.pieces[p].name;
    EXPECT_GE(r.pieces[p].metrics.strain_min, 0.0) << g.pieces[p].name;
    for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e)
      if (g.pieces[p].edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(r.pieces[p].strains[e], 0.0) << "sewn bar " << e;
  }
}

TEST(relax_default, anchor_ring_hoop_strain_follows_laplace) {
  Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  const RelaxResult r = relax_lengths(g, {});
  const Piece& piece = g.pieces[0];
  const int v = piece.anchors[0].vertex;
  const double expected = 50.0 * 54.75 / 1000.0 / g.material.stiffness;
  int hoop = 0;
  for (const int* it = piece.topology.vertex_edges.begin(v); it != piece.topology.vertex_edges.end(v); ++it) {
    const Vec3 d = piece.mesh.positions[piece.topology.other_vertex(*it, v)] - piece.mesh.positions[v];
    if (std::abs(d.z()) < 1e-9) {
      EXPECT_NEAR(r.pieces[0].strains[*it], expected, 1e-9);
      ++hoop;
    }
  }
  EXPECT_EQ(hoop, 2);
}

// One anchor on a tube leaves a family of balanced, flat answers (any hoop strain linear along
// the axis); the smoothing rows pick the even pressure, so every ring carries Laplace's strain,
// not just the anchor's. Without them the rings away from the anchor drift.
TEST(relax_default, every_ring_of_a_one_anchor_cylinder_carries_laplaces_hoop_strain) {
  Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  const RelaxResult r = relax_lengths(g, {});
  ASSERT_TRUE(r.converged);
  const double expected = 50.0 * 54.75 / 1000.0 / g.material.stiffness;
  int hoop = 0;
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      const auto [a, b] = piece.topology.edges[e];
      if (std::abs(piece.mesh.positions[a].z() - piece.mesh.positions[b].z()) > 1e-9) continue;
      EXPECT_NEAR(r.pieces[p].strains[e], expected, 1e-6 * expected) << "piece " << p << " bar " << e;
      ++hoop;
    }
  }
  EXPECT_GT(hoop, 400);
}

TEST(relax_default, zero_pressure_gives_zero_strain) {
  const Garment g = half_shell_cylinder(54.75, 8.0, 0.0);
  const RelaxResult r = relax_lengths(g, {});
  EXPECT_TRUE(r.converged);
  for (const auto& p : r.pieces) EXPECT_LE(p.metrics.strain_max, 1e-12) << p.name;
}

TEST(relax_default, flat_disk_without_anchors_gets_zero_strain) {
  CapSpec spec;
  spec.radius = 40;
  spec.edge_length = 6;
  const Garment g = make_garment({make_flat_disk(spec)}, false);
  const RelaxResult r = relax_lengths(g, {});
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.pieces[0].metrics.strain_max, 1e-12);
  EXPECT_EQ(r.pieces[0].metrics.strain_min, 0.0);
}

TEST(relax_paper, flat_disk_without_anchors_strain_decays_towards_zero_only_slowly) {
  // Near x = 0 the Jacobian 2 x of every row vanishes and the damping rows dominate, so the
  // paper's iteration drains the start strain only slowly: measured, 0.05 -> 0.0075 in 500
  // iterations. Default mode gets exactly zero (relax_default test above).
  CapSpec spec;
  spec.radius = 40;
  spec.edge_length = 6;
  const Garment g = make_garment({make_flat_disk(spec)}, false);
  RelaxOptions o;
  o.mode = RelaxMode::paper;
  o.tolerance = 1e-14;
  o.max_iterations = 200;
  const RelaxResult r = relax_lengths(g, o);
  expect_all_finite(r);
  EXPECT_LT(r.pieces[0].metrics.strain_max, 0.5 * r.initial_strain);
  EXPECT_GE(r.pieces[0].metrics.strain_min, 0.0);
  EXPECT_LT(r.history.back().residual_norm2, r.history.front().residual_norm2);
}

// A cap (the hemisphere, squashed by `flatten` along z) with its rim sewn.
Garment sewn_cap(double flatten) {
  CapSpec spec;
  spec.radius = 40;
  spec.edge_length = 8;
  TriangleMesh cap = make_hemisphere_cap(spec);
  for (auto& p : cap.positions) p.z() *= flatten;
  Garment g = make_garment({cap}, false);
  Piece& piece = g.pieces[0];
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.topology.is_boundary_edge(e)) piece.edge_kind[e] = EdgeKind::sewn;
  return g;
}

double mean_interior_strain(const Garment& g, const RelaxResult& r) {
  const Piece& piece = g.pieces[0];
  double interior = 0;
  int n = 0;
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (!piece.topology.is_boundary_edge(e)) {
      interior += r.pieces[0].strains[e];
      ++n;
    }
  return interior / n;
}

TEST(relax_paper, hemisphere_cap_with_sewn_rim_gets_positive_interior_strain) {
  const Garment g = sewn_cap(1.0);
  RelaxOptions o;
  o.mode = RelaxMode::paper;
  const RelaxResult r = relax_lengths(g, o);
  expect_all_finite(r);
  // A hemisphere flattened with its rim held must shrink inside.
  EXPECT_GT(mean_interior_strain(g, r), 0.05);
  EXPECT_GE(r.pieces[0].metrics.strain_min, 0.0);
}

TEST(relax_default, shallow_cap_with_sewn_rim_gets_positive_interior_strain_exactly_flat) {
  // The full hemisphere does not converge in default mode yet (docs/solver.md); a cap of
  // 0.3 times its height does.
  const Garment g = sewn_cap(0.3);
  const RelaxResult r = relax_lengths(g, {});
  expect_all_finite(r);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.pieces[0].metrics.E_theta_max, 1e-9);
  EXPECT_GE(r.pieces[0].metrics.strain_min, 0.0);
  EXPECT_GT(mean_interior_strain(g, r), 0.01);
}

// A hemisphere with a sewn rim and a pressure anchor at its pole, stopped after two iterations
// (in the penalty phase, not flat yet): its last iterate is replaced by the conformally nearest
// flat tensile lengths, with the sewn rim kept unstretched.
Garment sewn_cap_pressed_at_the_pole() {
  Garment g = sewn_cap(1.0);
  add_anchor(g, 0, Vec3(0, 0, 40), 50.0);
  return g;
}

// Stopped after `iterations`, unconverged: the answer must still be finite, exactly flat and
// tensile on every piece, with every sewn bar unstretched.
RelaxResult stopped_yet_flat_and_tensile(const Garment& g, int iterations) {
  RelaxOptions o;
  o.max_iterations = iterations;
  const RelaxResult r = relax_lengths(g, o);
  expect_all_finite(r);
  EXPECT_FALSE(r.converged);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    EXPECT_LE(r.pieces[p].metrics.E_theta_max, 1e-11) << g.pieces[p].name;
    EXPECT_GE(r.pieces[p].metrics.strain_min, 0.0) << g.pieces[p].name;
    for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e)
      if (g.pieces[p].edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(r.pieces[p].strains[e], 0.0) << "sewn bar " << e;
  }
  return r;
}

TEST(relax_default, unconverged_hemisphere_with_sewn_rim_still_ends_exactly_flat_and_tensile) {
  const Garment g = sewn_cap_pressed_at_the_pole();
  const RelaxResult r = stopped_yet_flat_and_tensile(g, 2);
  EXPECT_TRUE(r.projected_flat);
  EXPECT_GT(mean_interior_strain(g, r), 0.05);
  EXPECT_TRUE(warns(r, "conformally nearest flat tensile")) << "the replacement must be reported";
}

// The sewn saddle (sewn_saddle_with_strain_anchor) stopped after 3 iterations 6.8e-3 rad from
// flat. The conformal flattening of a saddle under sewn bars would lengthen bars by 6.9 %, so
// it cannot keep the lengths in tension; Gauss-Newton steps on flatness alone must make them
// flat instead, keeping eps >= 0, the sewn bars unstretched and the strain anchor at its
// value, and say so. (restore_flatness_test.cpp stops it earlier.)
TEST(relax_default, unconverged_sewn_saddle_is_made_flat_by_gauss_newton_on_flatness_alone) {
  const Garment g = pattern::testing::sewn_saddle_with_strain_anchor();
  ASSERT_FALSE(g.seams.empty());
  const RelaxResult r = stopped_yet_flat_and_tensile(g, 3);
  EXPECT_FALSE(r.projected_flat);
  EXPECT_TRUE(r.restored_flat);
  EXPECT_TRUE(warns(r, "Gauss-Newton steps on flatness alone")) << "the restoration must be reported";
  ASSERT_EQ(r.pieces[0].anchors.size(), 1u);
  ASSERT_TRUE(r.pieces[0].anchors[0].achieved.has_value());
  EXPECT_NEAR(*r.pieces[0].anchors[0].achieved, 0.1, 1e-12);
}

TEST(relax_default, time_limit_stops_the_iteration_and_says_so) {
  const Garment g = sewn_cap_pressed_at_the_pole();
  RelaxOptions o;
  o.max_seconds = 1e-9;
  const RelaxResult r = relax_lengths(g, o);
  expect_all_finite(r);
  EXPECT_TRUE(r.time_limited);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_FALSE(r.converged);
  // Even with no iteration the pattern is flat and tensile (from the 3D surface).
  EXPECT_TRUE(r.projected_flat);
  EXPECT_LE(r.pieces[0].metrics.E_theta_max, 1e-11);
  EXPECT_GE(r.pieces[0].metrics.strain_min, 0.0);
  o.max_seconds = 0.0;
  EXPECT_THROW(relax_lengths(g, o), Error);
}

// Eq. 22 over the garment counts a sewn node once; per piece it counts it in both pieces. The
// relative form is sqrt(E_F / nodes) / the mean strain of the non-sewn bars.
TEST(relax_paper, garment_E_F_counts_sewn_nodes_once_and_E_F_relative_is_rms_per_node_over_strain) {
  const Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  RelaxOptions o;
  o.mode = RelaxMode::paper;
  o.max_iterations = 5;
  const RelaxResult r = relax_lengths(g, o);
  double pieces_sum = 0, pieces_max = 0;
  for (const auto& p : r.pieces) pieces_sum += p.metrics.E_F, pieces_max = std::max(pieces_max, p.metrics.E_F);
  EXPECT_GT(r.E_F, 0.0);
  EXPECT_LT(r.E_F, pieces_sum);  // the seam nodes carry residual and are counted once
  EXPECT_GE(r.E_F, pieces_max);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    double free_sum = 0;
    int free_bars = 0;
    for (int e = 0; e < piece.topology.edge_count(); ++e)
      if (piece.edge_kind[e] != EdgeKind::sewn) free_sum += r.pieces[p].strains[e], ++free_bars;
    const RelaxMetrics& m = r.pieces[p].metrics;
    const double expected = std::sqrt(m.E_F / piece.mesh.vertex_count()) / (free_sum / free_bars);
    EXPECT_NEAR(m.E_F_relative, expected, 1e-12 * expected) << piece.name;
    EXPECT_EQ(m.equilibrium_nodes, piece.mesh.vertex_count()) << piece.name;
  }
  // The garment's nodes: every vertex, each group of sewn vertices once.
  int sewn_members = 0;
  for (const auto& node : g.sewn_nodes) sewn_members += static_cast<int>(node.size());
  EXPECT_EQ(r.equilibrium_nodes, g.pieces[0].mesh.vertex_count() + g.pieces[1].mesh.vertex_count() - sewn_members +
                                     static_cast<int>(g.sewn_nodes.size()));
}

Garment scaled_cylinder(double k, double pressure) {
  CylinderSpec spec;
  spec.radius = 54.75 * k;
  spec.height = 100.0 * k;
  spec.edge_length = 8.0 * k;
  spec.segments = 44;
  const auto shells = make_cylinder_half_shells(spec);
  Garment g = make_garment({shells[0], shells[1]});
  add_anchor(g, 0, Vec3(0, spec.radius, spec.height / 2), pressure);
  return g;
}

TEST(relax_default, scaling_mesh_by_k_and_pressure_by_one_over_k_keeps_the_strain) {
  const double k = 2.0;
  Garment a = scaled_cylinder(1.0, 50.0);
  Garment b = scaled_cylinder(k, 50.0 / k);
  const RelaxResult ra = relax_lengths(a, {});
  const RelaxResult rb = relax_lengths(b, {});
  ASSERT_EQ(ra.pieces[0].strains.size(), rb.pieces[0].strains.size());
  const double ca = anchor_ring_circumference(a, ra), cb = anchor_ring_circumference(b, rb);
  EXPECT_NEAR(cb / (k * ca), 1.0, 1e-9);
}

// RelaxStart::piece_strains starts each bar from its piece's strain. Started from its own
// optimum, a solve stays there: it converges at once to the strains it started from (a start
// that lost them, say to the uniform start or to a flattening projection, would take the 12
// of a fresh solve; measured: 1). Started from the optimum for 50 Pa with 55 Pa asked, it
// converges to the answer a fresh solve gives, in fewer iterations (measured: 7 against 12).
TEST(relax_default, a_solve_started_from_piece_strains_starts_there) {
  Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  const RelaxResult fresh = relax_lengths(g, {});
  ASSERT_TRUE(fresh.converged);
  EXPECT_EQ(fresh.bars_started_from_strains, 0);
  int free_bars = 0;
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    g.pieces[p].strains = fresh.pieces[p].strains;
    for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e) free_bars += g.pieces[p].edge_kind[e] != EdgeKind::sewn;
  }
  RelaxOptions warm;
  warm.start = RelaxStart::piece_strains;
  const RelaxResult again = relax_lengths(g, warm);
  ASSERT_TRUE(again.converged);
  EXPECT_EQ(again.bars_started_from_strains, free_bars);
  EXPECT_LE(again.iterations, 3);
  for (size_t p = 0; p < g.pieces.size(); ++p)
    for (size_t e = 0; e < fresh.pieces[p].strains.size(); ++e)
      EXPECT_NEAR(again.pieces[p].strains[e], fresh.pieces[p].strains[e], 1e-9) << p << " " << e;

  for (auto& piece : g.pieces)
    for (auto& anchor : piece.anchors) anchor.value = 55.0;
  const RelaxResult fresh_55 = relax_lengths(g, {});
  const RelaxResult warm_55 = relax_lengths(g, warm);
  ASSERT_TRUE(fresh_55.converged);
  ASSERT_TRUE(warm_55.converged);
  EXPECT_LT(warm_55.iterations, fresh_55.iterations);
  EXPECT_NEAR(anchor_ring_circumference(g, warm_55), anchor_ring_circumference(g, fresh_55), 1e-6);
  for (const auto& p : warm_55.pieces) {
    EXPECT_LE(p.metrics.E_theta_max, 1e-9) << p.name;
    EXPECT_GE(p.metrics.strain_min, 0.0) << p.name;
  }

  // A piece whose strains do not match its edges starts uniform, and so does a bar whose
  // strain is not finite; a negative strain starts at 0. The solve still ends at the optimum.
  int second_free = 0, first_negative = 0;
  for (int e = 0; e < g.pieces[1].topology.edge_count(); ++e) second_free += g.pieces[1].edge_kind[e] != EdgeKind::sewn;
  g.pieces[1].strains.pop_back();
  int nan_bar = -1;
  for (int e = 0; e < g.pieces[0].topology.edge_count(); ++e) {
    if (g.pieces[0].edge_kind[e] == EdgeKind::sewn) continue;
    if (nan_bar < 0) {
      nan_bar = e;
      g.pieces[0].strains[e] = std::numeric_limits<double>::quiet_NaN();
    } else if (first_negative++ < 5) {
      g.pieces[0].strains[e] = -0.5;
    }
  }
  const RelaxResult partly = relax_lengths(g, warm);
  EXPECT_EQ(partly.bars_started_from_strains, free_bars - second_free - 1);
  ASSERT_TRUE(partly.converged);
  EXPECT_NEAR(anchor_ring_circumference(g, partly), anchor_ring_circumference(g, fresh_55), 1e-6);
  for (const auto& p : partly.pieces) {
    EXPECT_LE(p.metrics.E_theta_max, 1e-9) << p.name;
    EXPECT_GE(p.metrics.strain_min, 0.0) << p.name;
  }
}

// A given start from which the solve gives up (strains alternating 0 and 3 leave triangles
// that break the triangle inequality; measured: no damping factorised its system after 42
// iterations) is dropped for the uniform start, with a warning, and the solve then is a fresh
// one, to the bit.
TEST(relax_default, a_given_start_that_gives_up_is_solved_again_from_the_uniform_start) {
  Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  const RelaxResult fresh = relax_lengths(g, {});
  for (auto& piece : g.pieces) {
    piece.strains.assign(piece.topology.edge_count(), 0.0);
    for (int e = 0; e < piece.topology.edge_count(); ++e) piece.strains[e] = e % 2 ? 3.0 : 0.0;
  }
  RelaxOptions warm;
  warm.start = RelaxStart::piece_strains;
  const RelaxResult r = relax_lengths(g, warm);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.warnings.front().rfind("default mode: from the pieces' strains (1734 bars) the solve gave up after ", 0), 0u)
      << r.warnings.front();
  EXPECT_NE(r.warnings.front().find("; solved again from the uniform start"), std::string::npos) << r.warnings.front();
  EXPECT_EQ(r.bars_started_from_strains, 0);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, fresh.iterations);
  for (size_t p = 0; p < g.pieces.size(); ++p) EXPECT_EQ(r.pieces[p].strains, fresh.pieces[p].strains) << p;
}

TEST(relax_default, results_are_bit_identical_run_to_run) {
  const Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  const RelaxResult r1 = relax_lengths(g, {});
  const RelaxResult r2 = relax_lengths(g, {});
  for (size_t p = 0; p < r1.pieces.size(); ++p) EXPECT_EQ(r1.pieces[p].strains, r2.pieces[p].strains);
}

TEST(relax_default, cholmod_and_eigen_backends_agree) {
  const Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  RelaxOptions o;
  o.backend = CholeskyBackend::cholmod;
  const RelaxResult rc = relax_lengths(g, o);
  o.backend = CholeskyBackend::eigen;
  const RelaxResult re = relax_lengths(g, o);
  EXPECT_EQ(rc.backend, "CHOLMOD supernodal (AMD)");
  EXPECT_EQ(re.backend, "Eigen SimplicialLDLT");
  EXPECT_NEAR(anchor_ring_circumference(g, rc), anchor_ring_circumference(g, re), 1e-8);
}

TEST(relax_default, pressure_asked_on_a_saddle_is_diagnosed_not_nan) {
  SaddleSpec spec;
  spec.size = 80;
  spec.curvature = 0.02;
  spec.edge_length = 8;
  Garment g = make_garment({make_saddle(spec)}, false);
  add_anchor(g, 0, Vec3(0, 0, 0), 50.0);
  const RelaxResult r = relax_lengths(g, {});
  expect_all_finite(r);
  ASSERT_FALSE(r.diagnoses.empty());
  bool names_anchor = false;
  for (const auto& d : r.diagnoses) names_anchor |= d.anchor == 0 && d.vertex == g.pieces[0].anchors[0].vertex;
  EXPECT_TRUE(names_anchor);
  EXPECT_GE(r.pieces[0].metrics.strain_min, 0.0);
  // Measured 4.6e-7 rad: with an unreachable anchor the iteration does not reach the 1e-9 of
  // a feasible problem within max_iterations (docs/solver.md, known limits).
  EXPECT_LE(r.pieces[0].metrics.E_theta_max, 1e-6);
}

TEST(relax_paper, converges_to_the_paper_tolerance_and_records_both_norms) {
  const Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  RelaxOptions o;
  o.mode = RelaxMode::paper;
  const RelaxResult r = relax_lengths(g, o);
  expect_all_finite(r);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.iterations);
  EXPECT_LT(r.history.back().delta_norm2, 1e-5);
  EXPECT_LT(r.history.back().residual_norm2, r.history.front().residual_norm2);
  EXPECT_EQ(r.pressure_model, PressureModel::paper);
  // The anchor gets its pressure by eq. 5 (weighted N_v / N_Gamma).
  ASSERT_TRUE(r.pieces[0].metrics.E_P.has_value());
  EXPECT_LT(*r.pieces[0].metrics.E_P, 1.6e-4 * 50);
}

TEST(relax_paper, anchor_at_zero_mean_curvature_is_reported_not_divided_by) {
  CapSpec spec;
  spec.radius = 40;
  spec.edge_length = 8;
  Garment g = make_garment({make_flat_disk(spec)}, false);
  add_anchor(g, 0, Vec3(0, 0, 0), 50.0);
  RelaxOptions o;
  o.mode = RelaxMode::paper;
  o.max_iterations = 50;
  const RelaxResult r = relax_lengths(g, o);
  expect_all_finite(r);
  ASSERT_EQ(r.diagnoses.size(), 1u);
  EXPECT_EQ(r.diagnoses[0].kind, "undefined_pressure");
  EXPECT_FALSE(r.warnings.empty());
}

// A cylinder held only by one strain anchor is mostly slack: most of its bars end on the bound.
// The answer must be first-order optimal, flat and tensile, with the anchor kept and the sewn
// bars at zero, whichever way the bounds are kept.
void expect_slack_cylinder_answer(const Garment& g, const RelaxResult& r, double stationarity) {
  expect_all_finite(r);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.projected_flat);
  ASSERT_FALSE(r.history.empty());
  EXPECT_GE(r.history.back().stationarity, 0.0);
  EXPECT_LE(r.history.back().stationarity, stationarity);
  for (const auto& p : r.pieces) {
    EXPECT_LE(p.metrics.E_theta_max, 1e-9) << p.name;
    EXPECT_GE(p.metrics.strain_min, 0.0) << p.name;
  }
  ASSERT_EQ(r.pieces[0].anchors.size(), 1u);
  ASSERT_TRUE(r.pieces[0].anchors[0].achieved.has_value());
  EXPECT_NEAR(*r.pieces[0].anchors[0].achieved, 0.2, 1e-12);
  for (size_t p = 0; p < g.pieces.size(); ++p)
    for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e)
      if (g.pieces[p].edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(r.pieces[p].strains[e], 0.0);
}

Garment slack_cylinder() {
  Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  g.pieces[0].anchors[0].target = AnchorTarget::strain;
  g.pieces[0].anchors[0].value = 0.2;
  return g;
}

// Until the eighth session the active set's multiplier solve broke down here (stationarity
// 1e61 and 1e67 in its first two KKT iterations) and the solve had to go on by the barrier;
// with the bounds found by pivoting it does not.
TEST(relax_default, slack_cylinder_with_one_strain_anchor_converges_flat_and_tensile_by_the_active_set) {
  const Garment g = slack_cylinder();
  const RelaxResult r = relax_lengths(g, {});
  EXPECT_EQ(r.interior_point_from, -1);
  expect_slack_cylinder_answer(g, r, 1e-6);
}

// The same by the interior-point method from the start (`bounds: interior_point`): the
// barrier falls monotonically to its last value.
TEST(relax_default, slack_cylinder_with_one_strain_anchor_converges_flat_and_tensile_by_the_interior_point_method) {
  const Garment g = slack_cylinder();
  RelaxOptions o;
  o.bounds = BoundMethod::interior_point;
  const RelaxResult r = relax_lengths(g, o);
  EXPECT_EQ(r.interior_point_from, 0);
  // 9.3e-9 since the fourteenth session's corrections of ratio-test-limited steps.
  expect_slack_cylinder_answer(g, r, 1e-8);
  // Both ways reach the same minimum.
  const RelaxResult active_set = relax_lengths(g, {});
  EXPECT_NEAR(r.final_residual_norm2 / active_set.final_residual_norm2, 1.0, 1e-6)
      << r.final_residual_norm2 << " against " << active_set.final_residual_norm2;
  EXPECT_EQ(r.history.back().barrier, 1e-10);
  EXPECT_GT(r.history.front().barrier, 0.0);
  for (size_t i = 1; i < r.history.size(); ++i) {
    EXPECT_GT(r.history[i].barrier, 0.0) << "iteration " << i;
    EXPECT_LE(r.history[i].barrier, r.history[i - 1].barrier) << "iteration " << i;
  }
}

// solver.multipliers minres (docs/solver.md item 27) on a sewn saddle pair with 8 mm edges held
// by one strain anchor: it converges exactly flat and tensile, the seams unstretched and the
// anchor kept, at the optimum conjugate gradients reach (on the machine this was measured on,
// in 16 iterations against their 38; iteration counts on these garments move with the BLAS
// kernel, so they are not asserted).
TEST(relax_default, minres_multipliers_reach_the_conjugate_gradients_optimum_flat_and_tensile) {
  SaddleSpec spec;
  spec.curvature = 0.001;
  spec.edge_length = 8;
  Garment g = pattern::testing::sewn_saddle_pair(spec);
  ASSERT_FALSE(g.seams.empty());
  add_anchor(g, 0, Vec3(0, 0, 0), 0.05, AnchorTarget::strain);
  RelaxOptions by_minres;
  by_minres.multipliers = MultiplierSolve::minres;
  const RelaxResult cg = relax_lengths(g, {});
  const RelaxResult mr = relax_lengths(g, by_minres);
  ASSERT_TRUE(cg.converged);
  expect_all_finite(mr);
  EXPECT_TRUE(mr.converged);
  EXPECT_FALSE(mr.stalled);
  EXPECT_LT(mr.interior_point_from, 0);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    EXPECT_LE(mr.pieces[p].metrics.E_theta_max, 1e-9) << g.pieces[p].name;
    EXPECT_GE(mr.pieces[p].metrics.strain_min, 0.0) << g.pieces[p].name;
    for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e)
      if (g.pieces[p].edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(mr.pieces[p].strains[e], 0.0) << "sewn bar " << e;
  }
  ASSERT_TRUE(mr.pieces[0].anchors.at(0).achieved.has_value());
  EXPECT_NEAR(*mr.pieces[0].anchors[0].achieved, 0.05, 1e-12);
  EXPECT_NEAR(mr.final_residual_norm2 / cg.final_residual_norm2, 1.0, 1e-6)
      << mr.final_residual_norm2 << " against " << cg.final_residual_norm2;
  // By another path: were the option ignored, the two solves would be the same bit for bit.
  bool other_path = mr.history.size() != cg.history.size();
  for (size_t i = 0; !other_path && i < mr.history.size(); ++i)
    other_path = mr.history[i].residual_norm2 != cg.history[i].residual_norm2 ||
                 mr.history[i].delta_norm2 != cg.history[i].delta_norm2;
  EXPECT_TRUE(other_path) << "MINRES's solve took conjugate gradients' path exactly: was the option used?";
}

// An active set that cycles without being flat goes on by the interior-point method
// (switch_a_cycling_active_set, docs/solver.md item 27). With MINRES for the multipliers, two
// of these four 10 mm sewn saddle pairs cycled between two iterates to the 500-iteration cap
// on the machine this was measured on, and the other two once the least-squares ends went to
// the dependent rows' QR (and one stood still, not flat); which ones do moves with rounding,
// so all four are held to converging exactly flat and tensile, and at least one must switch.
TEST(relax_default, minres_saddles_that_cycled_converge_flat_and_tensile) {
  struct Case {
    double curvature, strain, x;
  };
  int switched = 0;
  for (const Case c : {Case{0.002, 0.02, 30}, Case{0.0025, 0.12, 0}, Case{0.003, 0.02, 20}, Case{0.004, 0.08, 30}}) {
    SCOPED_TRACE("curvature " + std::to_string(c.curvature) + ", strain " + std::to_string(c.strain) + " at (" +
                 std::to_string(c.x) + ", 0)");
    SaddleSpec spec;
    spec.curvature = c.curvature;
    spec.edge_length = 10;
    Garment g = pattern::testing::sewn_saddle_pair(spec);
    add_anchor(g, 0, Vec3(c.x, 0, 0.5 * c.curvature * c.x * c.x), c.strain, AnchorTarget::strain);
    RelaxOptions o;
    o.multipliers = MultiplierSolve::minres;
    const RelaxResult r = relax_lengths(g, o);
    expect_all_finite(r);
    EXPECT_TRUE(r.converged) << r.iterations << " iterations";
    EXPECT_LT(r.iterations, 200);
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      EXPECT_LE(r.pieces[p].metrics.E_theta_max, 1e-9) << g.pieces[p].name;
      EXPECT_GE(r.pieces[p].metrics.strain_min, 0.0) << g.pieces[p].name;
    }
    if (r.interior_point_from >= 0) ++switched;
  }
  EXPECT_GE(switched, 1) << "none of the four switched to the interior-point method: the test no longer covers the rule";
}

// The switch on breakdowns (docs/solver.md item 12) on small generated garments: sewn saddle
// pairs with 10 mm edges (640 bars), held by one strain anchor. Which of them breaks down three
// KKT iterations in a row (stationarity above 1e6, bound pivoting at its cap) is not smooth in
// the curvature, the strain or the anchor vertex, and it changes with the BLAS kernel that
// CHOLMOD's supernodal factorisation runs on: the one garment this test used to take (curvature
// 0.0025, strain 0.05 at (-20, 0)) switched at iteration 14 on the machine it was found on and
// converges by the active set alone on the AMD EPYC of the fourteenth session. So the test sweeps
// 27 of them: on that machine two switch (curvature 0.0015, strain 0.03 at (-20, 0), at
// iteration 4; curvature 0.002, strain 0.08 at (0, 0), at 14; since the multipliers' CG stops
// where it stalls, twenty-seventh session, curvature 0.0025, strain 0.03 at (0, 0) and
// curvature 0.0015, strain 0.08 at (-20, 0) switch after a step that was not finite). At least
// one must, every one that
// does must show the switch as it is meant to happen, and every one, switched or not, must end
// converged, exactly flat and tensile, the seams unstretched and the anchor's strain kept.
TEST(relax_default, three_breakdowns_in_a_row_switch_to_the_interior_point_method_and_end_flat_and_tensile) {
  int switched = 0;
  for (const double curvature : {0.0015, 0.002, 0.0025})
    for (const double anchor_strain : {0.03, 0.05, 0.08})
      for (const double x : {-20.0, 0.0, 20.0}) {
        SCOPED_TRACE("curvature " + std::to_string(curvature) + ", strain " + std::to_string(anchor_strain) +
                     " at (" + std::to_string(x) + ", 0)");
        SaddleSpec spec;
        spec.curvature = curvature;
        spec.edge_length = 10;
        Garment g = pattern::testing::sewn_saddle_pair(spec);
        ASSERT_FALSE(g.seams.empty());
        add_anchor(g, 0, Vec3(x, 0, 0.5 * curvature * x * x), anchor_strain, AnchorTarget::strain);
        const RelaxResult r = relax_lengths(g, {});
        expect_all_finite(r);
        EXPECT_TRUE(r.converged);
        EXPECT_FALSE(r.stalled);
        EXPECT_FALSE(warns(r, "after the stall"));
        for (size_t p = 0; p < g.pieces.size(); ++p) {
          EXPECT_LE(r.pieces[p].metrics.E_theta_max, 1e-9) << g.pieces[p].name;
          EXPECT_GE(r.pieces[p].metrics.strain_min, 0.0) << g.pieces[p].name;
          for (int e = 0; e < g.pieces[p].topology.edge_count(); ++e)
            if (g.pieces[p].edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(r.pieces[p].strains[e], 0.0) << "sewn bar " << e;
        }
        ASSERT_EQ(r.pieces[0].anchors.size(), 1u);
        ASSERT_TRUE(r.pieces[0].anchors[0].achieved.has_value());
        EXPECT_NEAR(*r.pieces[0].anchors[0].achieved, anchor_strain, 1e-12);
        // A switch on breakdowns starts the barrier at theta = 0.01; the continuation after a
        // stall, at 1e-6 (counted out here).
        const int from = r.interior_point_from;
        if (from < 0 || r.history.at(from).barrier != 0.01) continue;
        ++switched;
        ASSERT_GE(from, 3);
        ASSERT_LT(from, static_cast<int>(r.history.size()));
        // The three iterations up to the switch broke down in the active set (multipliers that
        // do not balance the gradient, stationarity over 1e6, or that are not finite, where it
        // is not measured: -1), and the last of them took no step. A penalty iteration would
        // have ended the row, so -1 here is a step that was not finite (or one whose system was
        // not factorised, which neither counts nor ends the row).
        for (int i = from - 3; i < from; ++i) {
          const double stationarity = r.history[i].stationarity;
          EXPECT_TRUE(stationarity > 1e6 || stationarity == -1.0) << "iteration " << i << ": " << stationarity;
          EXPECT_EQ(r.history[i].barrier, 0.0) << "iteration " << i;
        }
        EXPECT_EQ(r.history[from - 1].delta_norm2, 0.0);
        // The barrier only falls.
        for (size_t i = from + 1; i < r.history.size(); ++i) {
          EXPECT_GT(r.history[i].barrier, 0.0) << "iteration " << i;
          EXPECT_LE(r.history[i].barrier, r.history[i - 1].barrier) << "iteration " << i;
        }
      }
  EXPECT_GE(switched, 1) << "no garment of the sweep broke down three times in a row: the sweep no longer covers the switch";
}

// Where the bound holds bars that some flatness rows of the working set need, those rows are
// dependent on the free bars and conjugate gradients on the multipliers' Schur complement
// diverge; the solve drops the rows a rank-revealing QR finds dependent and takes the other
// rows' multipliers where they balance the gradient (docs/solver.md item 21). On sewn saddle
// pairs with 10 mm edges and one strain anchor, 48 of 120 take such a step on the AMD EPYC of
// the nineteenth session (3 of these 4); which ones depends on rounding, so four are swept, and
// at least one must. Every step that dropped rows must have balanced multipliers (the recorded
// stationarity at most 1e6) and have dropped no more rows than its working set has, and every
// garment must end converged, exactly flat and tensile.
TEST(relax_default, steps_that_drop_dependent_rows_have_multipliers_that_balance_the_gradient) {
  int runs_with_drops = 0;
  const double anchor_strain = 0.02;
  for (const double x : {0.0, 10.0, 20.0, 30.0}) {
    SCOPED_TRACE("anchor at (" + std::to_string(x) + ", 0)");
    SaddleSpec spec;
    spec.curvature = 0.001;
    spec.edge_length = 10;
    Garment g = pattern::testing::sewn_saddle_pair(spec);
    add_anchor(g, 0, Vec3(x, 0, 0.5 * spec.curvature * x * x), anchor_strain, AnchorTarget::strain);
    const RelaxResult r = relax_lengths(g, {});
    expect_all_finite(r);
    EXPECT_TRUE(r.converged);
    bool dropped = false;
    for (size_t i = 0; i < r.history.size(); ++i) {
      const RelaxIteration& h = r.history[i];
      EXPECT_GE(h.rows_dropped, 0);
      if (h.rows_dropped == 0) continue;
      dropped = true;
      EXPECT_LE(h.rows_dropped, h.working_rows) << "iteration " << i;
      EXPECT_GE(h.stationarity, 0.0) << "iteration " << i;
      EXPECT_LE(h.stationarity, 1e6) << "iteration " << i;
    }
    runs_with_drops += dropped;
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      EXPECT_LE(r.pieces[p].metrics.E_theta_max, 1e-9) << g.pieces[p].name;
      EXPECT_GE(r.pieces[p].metrics.strain_min, 0.0) << g.pieces[p].name;
    }
  }
  EXPECT_GE(runs_with_drops, 1) << "no garment of the sweep dropped dependent rows: the sweep no longer covers them";
}

TEST(relax_paper, strain_anchor_fixes_the_strain_of_its_bars) {
  Garment g = half_shell_cylinder(54.75, 8.0, 50.0);
  g.pieces[0].anchors[0].target = AnchorTarget::strain;
  g.pieces[0].anchors[0].value = 0.2;
  for (RelaxMode mode : {RelaxMode::paper, RelaxMode::standard}) {
    RelaxOptions o;
    o.mode = mode;
    o.max_iterations = 100;
    const RelaxResult r = relax_lengths(g, o);
    ASSERT_EQ(r.pieces[0].anchors.size(), 1u);
    ASSERT_TRUE(r.pieces[0].anchors[0].achieved.has_value());
    EXPECT_NEAR(*r.pieces[0].anchors[0].achieved, 0.2, mode == RelaxMode::paper ? 1e-3 : 1e-12) << to_string(mode);
  }
}

}  // namespace
}  // namespace pattern
