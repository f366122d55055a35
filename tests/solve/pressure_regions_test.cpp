// Pressure regions: a mean pressure asked over a band or a ball rather than at a vertex. The row
// the solve meets must be the mean the pressure map measures on the patterns as cut.
#include "pattern/solve/pressure_regions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/wear.h"
#include "pattern/mesh/generate.h"
#include "pattern/solve/pressure.h"
#include "pattern/solve/relax.h"
#include "pattern/solve/relax_model.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

constexpr double radius = 54.75;

CylinderSpec tube(double edge = 8.0) {
  CylinderSpec s;
  s.radius = radius;
  s.height = 100.0;
  s.edge_length = edge;
  return s;
}

// Each piece flattened from its solved rest lengths, then worn: the map of the patterns as cut.
std::vector<std::optional<WearFigures>> worn_patterns(Garment& g) {
  std::vector<std::vector<Vec2>> layouts;
  for (Piece& piece : g.pieces) {
    const FlattenResult flat = flatten_from_lengths(piece.mesh, piece.topology, piece.rest_lengths);
    EXPECT_LE(flat.length_error, 1e-9) << piece.name;
    layouts.push_back(flat.positions);
  }
  std::vector<const std::vector<Vec2>*> pointers;
  for (const auto& l : layouts) pointers.push_back(&l);
  return garment_wear_figures(g, pointers);
}

RelaxResult solve(Garment& g, RelaxMode mode = RelaxMode::standard) {
  RelaxOptions o;
  o.mode = mode;
  const RelaxResult r = relax_lengths(g, o);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    g.pieces[p].rest_lengths = r.pieces[p].rest_lengths;
    g.pieces[p].strains = r.pieces[p].strains;
  }
  return r;
}

TEST(pressure_regions, a_band_holds_the_vertices_between_its_heights_off_the_openings) {
  Garment g = testing::sewn_half_shells(tube());
  testing::add_band(g, "all", -1.0, 101.0, 50.0);
  testing::add_band(g, "middle", 30.0, 70.0, 50.0);
  int held_all = 0, held_middle = 0, seam_vertices = 0;
  const auto all = region_vertices(g, g.pressure_regions[0]);
  const auto middle = region_vertices(g, g.pressure_regions[1]);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    std::vector<std::uint8_t> on_free(piece.mesh.vertex_count(), 0), on_sewn(piece.mesh.vertex_count(), 0);
    for (int e = 0; e < piece.topology.edge_count(); ++e)
      for (int v : piece.topology.edges[e]) {
        if (piece.edge_kind[e] == EdgeKind::free) on_free[v] = 1;
        if (piece.edge_kind[e] == EdgeKind::sewn) on_sewn[v] = 1;
      }
    for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
      const double z = piece.mesh.positions[v].z();
      EXPECT_EQ(all[p][v], !on_free[v]) << piece.name << " vertex " << v;
      EXPECT_EQ(middle[p][v], !on_free[v] && z >= 30.0 && z < 70.0) << piece.name << " vertex " << v;
      held_all += all[p][v];
      held_middle += middle[p][v];
      seam_vertices += all[p][v] && on_sewn[v];
    }
  }
  EXPECT_GT(held_middle, 0);
  EXPECT_LT(held_middle, held_all);
  EXPECT_GT(seam_vertices, 0);  // the seams are inside the garment: they count
}

TEST(pressure_regions, a_ball_holds_the_vertices_within_its_radius) {
  Garment g = testing::sewn_half_shells(tube());
  PressureRegion ball;
  ball.name = "scar";
  ball.shape = RegionShape::ball;
  ball.center = Vec3(0, radius, 50);
  ball.radius = 20;
  const auto held = region_vertices(g, ball);
  int count = 0;
  for (size_t p = 0; p < g.pieces.size(); ++p)
    for (int v = 0; v < g.pieces[p].mesh.vertex_count(); ++v) {
      const bool inside = (g.pieces[p].mesh.positions[v] - ball.center).norm() <= 20.0;
      EXPECT_EQ(held[p][v], inside) << g.pieces[p].name << " vertex " << v;
      count += held[p][v];
    }
  EXPECT_GT(count, 3);
}

// The row's value at any strains is the area-weighted mean of the nodes' pressures over the
// vertices the band holds, a sewn node's pressure taken at each of its members with the
// member's own area: under both pressure models.
TEST(pressure_regions, the_region_row_is_the_area_weighted_mean_of_the_pressures_it_holds) {
  for (const RelaxMode mode : {RelaxMode::standard, RelaxMode::paper}) {
    Garment g = testing::sewn_half_shells(tube());
    testing::add_band(g, "band", 20.0, 60.0, 50.0);
    RelaxModelOptions o;
    o.mode = mode;
    o.node_pressures = true;
    const RelaxModel model = build_relax_model(g, o);
    ASSERT_EQ(model.regions.size(), 1u);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 0.3);
    Eigen::VectorXd eps(model.bar_count);
    for (int b = 0; b < model.bar_count; ++b) eps[b] = u(rng);
    const auto held = region_vertices(g, g.pressure_regions[0]);
    double weighted = 0, area = 0;
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      const PressureGeometry geometry = pressure_geometry(g.pieces[p].mesh, g.pieces[p].topology);
      for (int v = 0; v < g.pieces[p].mesh.vertex_count(); ++v) {
        if (!held[p][v]) continue;
        const auto& coeffs = model.node_pressure_coeffs[model.node_of[p][v]];
        ASSERT_TRUE(coeffs);
        double pressure = 0;
        for (const auto& [b, c] : *coeffs) pressure += c * eps[b];
        weighted += geometry.vertex_areas[v] * pressure;
        area += geometry.vertex_areas[v];
      }
    }
    const RowEvaluation rows = evaluate_rows(model, eps, RelaxVariables::strain);
    int found = 0;
    for (size_t r = 0; r < rows.kinds.size(); ++r)
      if (rows.kinds[r] == RowKind::region_pressure) {
        ++found;
        EXPECT_NEAR(rows.residual[static_cast<int>(r)] + 50.0, weighted / area, 1e-9 * std::abs(weighted / area))
            << to_string(mode);
      }
    EXPECT_EQ(found, 1) << to_string(mode);
    EXPECT_NEAR(model.regions[0].area, area, 1e-9 * area);
  }
}

// Asked over the whole tube, a mean pressure is met as one anchor's is: by Laplace's law, T / R
// at every vertex off the openings, measured on the patterns as cut.
TEST(pressure_regions, one_band_over_a_whole_tube_presses_alike_everywhere) {
  Garment g = testing::sewn_half_shells(tube());
  testing::add_band(g, "sleeve", -1.0, 101.0, 50.0);
  const RelaxResult r = solve(g);
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.regions.size(), 1u);
  ASSERT_TRUE(r.regions[0].achieved);
  EXPECT_NEAR(*r.regions[0].achieved, 50.0, 1e-6);
  const auto worn = worn_patterns(g);
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    ASSERT_TRUE(worn[p]);
    EXPECT_NEAR(worn[p]->pressure_map.min, 50.0, 1e-5) << g.pieces[p].name;
    EXPECT_NEAR(worn[p]->pressure_map.max, 50.0, 1e-5) << g.pieces[p].name;
  }
}

// Graduated compression on a tube: the lower half asked 60 Pa, the upper 30 Pa. The cut
// patterns give each band its mean (the map's, not only the solve's), flat to 1e-9 rad and in
// tension, and press harder below than above.
TEST(pressure_regions, two_bands_on_a_tube_get_their_means_from_the_cut_patterns) {
  Garment g = testing::sewn_half_shells(tube());
  testing::add_band(g, "lower", 0.0, 50.0, 60.0);
  testing::add_band(g, "upper", 50.0, 100.0, 30.0);
  const RelaxResult r = solve(g);
  ASSERT_TRUE(r.converged);
  for (const auto& piece : r.pieces) {
    EXPECT_LE(piece.metrics.E_theta_max, 1e-9) << piece.name;
    EXPECT_GE(piece.metrics.strain_min, 0.0) << piece.name;
  }
  EXPECT_TRUE(r.diagnoses.empty());
  const auto worn = worn_patterns(g);
  const PressureMapSummary lower = summarize_region_pressure_map(g, worn, g.pressure_regions[0]);
  const PressureMapSummary upper = summarize_region_pressure_map(g, worn, g.pressure_regions[1]);
  // Least squares beside the smoothing rows, which would have the two bands alike: measured
  // 6.3e-5 Pa off each.
  EXPECT_NEAR(lower.mean, 60.0, 1e-5 * 60.0);
  EXPECT_NEAR(upper.mean, 30.0, 1e-5 * 30.0);
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_NEAR(*r.regions[0].achieved, lower.mean, 1e-6);
  EXPECT_NEAR(*r.regions[1].achieved, upper.mean, 1e-6);
  EXPECT_GT(lower.median, upper.median);
  EXPECT_GT(lower.vertices, 0);
  EXPECT_EQ(lower.undefined, 0);
}

// Evenness asks every vertex of a band for its pressure, not only their mean: on the graduated
// tube the spread inside each band (5 % to 95 % of its area) all but vanishes, the axial strains
// letting the hoop strain step between the bands, and the means stay within 0.1 %.
TEST(pressure_regions, evenness_narrows_the_spread_inside_each_band) {
  double spread[2][2] = {}, friction[2] = {};
  for (int even = 0; even < 2; ++even) {
    Garment g = testing::sewn_half_shells(tube(10.0));
    // Apart by a ring of vertices, which two bands sharing it would ask 60 and 30 Pa at once.
    testing::add_band(g, "lower", 0.0, 45.0, 60.0);
    testing::add_band(g, "upper", 55.0, 100.0, 30.0);
    for (auto& r : g.pressure_regions) r.evenness = even ? 1.0 : 0.0;
    const RelaxResult r = solve(g);
    ASSERT_TRUE(r.converged) << "evenness " << even;
    const auto worn = worn_patterns(g);
    const FrictionSummary f = summarize_garment_friction(g, worn);
    EXPECT_GT(f.vertices, 0);
    friction[even] = f.p95;
    for (int k = 0; k < 2; ++k) {
      const PressureMapSummary map = summarize_region_pressure_map(g, worn, g.pressure_regions[k]);
      spread[even][k] = map.p95 - map.p05;
      EXPECT_NEAR(map.mean, g.pressure_regions[k].value, 1e-3 * g.pressure_regions[k].value) << "evenness " << even;
    }
  }
  // Measured: 12.0 Pa in both bands without, 0.024 and 0.074 Pa with.
  for (int k = 0; k < 2; ++k) EXPECT_LT(spread[1][k], 0.02 * spread[0][k]) << "band " << k;
  // What it costs: the balance. Without evenness the tube balances (the friction the skin
  // must supply, tangential traction over pressure, is rounding); with it, the step between
  // the bands needs friction.
  EXPECT_LT(friction[0], 1e-9);
  EXPECT_GT(friction[1], 1e-3);
}

// The traction the friction figure divides is the membrane's own: at a vertex off the seams
// and openings, the tangential part of sum_e 1000 k w_e eps_e t_e over the vertex's area (w_e
// the cotan width, t_e the unit direction away from the vertex, the worn strains), computed
// here from the geometry alone, on the unbalanced graduated tube.
TEST(pressure_regions, the_traction_is_the_tangential_part_of_the_membranes_net_force) {
  Garment g = testing::sewn_half_shells(tube(10.0));
  testing::add_band(g, "lower", 0.0, 45.0, 60.0);
  testing::add_band(g, "upper", 55.0, 100.0, 30.0);
  for (auto& r : g.pressure_regions) r.evenness = 1.0;
  ASSERT_TRUE(solve(g).converged);
  const auto worn = worn_patterns(g);
  int checked = 0;
  double largest = 0;
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    const Topology& topo = piece.topology;
    const PressureGeometry geometry = pressure_geometry(piece.mesh, topo);
    std::vector<std::uint8_t> on_boundary(piece.mesh.vertex_count(), 0);
    for (int e = 0; e < topo.edge_count(); ++e)
      if (topo.is_boundary_edge(e)) on_boundary[topo.edges[e][0]] = on_boundary[topo.edges[e][1]] = 1;
    ASSERT_TRUE(worn[p]);
    ASSERT_EQ(worn[p]->vertex_tractions.size(), static_cast<size_t>(piece.mesh.vertex_count()));
    for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
      if (on_boundary[v]) continue;
      Vec3 force = Vec3::Zero();
      for (const int* e = topo.vertex_edges.begin(v); e != topo.vertex_edges.end(v); ++e) {
        const Vec3 d = piece.mesh.positions[topo.other_vertex(*e, v)] - piece.mesh.positions[v];
        force += 1000.0 * g.material.stiffness * geometry.widths[*e] * worn[p]->strains[*e] * d.normalized();
      }
      const Vec3& n = geometry.normals[v];
      const double tau = (force - force.dot(n) * n).norm() / geometry.vertex_areas[v];
      ASSERT_TRUE(worn[p]->vertex_tractions[v]) << piece.name << " vertex " << v;
      EXPECT_NEAR(*worn[p]->vertex_tractions[v], tau, 1e-9 * std::max(1.0, tau)) << piece.name << " vertex " << v;
      largest = std::max(largest, tau);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(largest, 1.0);  // unbalanced, so the check is of something: Pa
}

// The paper's mode solves a region under eq. 5 as it solves an anchor, approximately (its stop
// is ||delta||^2 < 1e-5): within 1 % here.
TEST(pressure_regions, paper_mode_meets_a_band_under_eq_5) {
  Garment g = testing::sewn_half_shells(tube(12.0));
  testing::add_band(g, "sleeve", 20.0, 80.0, 50.0);
  const RelaxResult r = solve(g, RelaxMode::paper);
  ASSERT_EQ(r.regions.size(), 1u);
  ASSERT_TRUE(r.regions[0].achieved);
  EXPECT_NEAR(*r.regions[0].achieved, 50.0, 0.5);
  EXPECT_EQ(r.regions[0].undefined_nodes, 0);
}

// A mean asked where no vertex is under tension to give it: zero pressure is all a concave
// patch can take, and the solve says so instead of failing or inventing a pressure.
TEST(pressure_regions, a_mean_that_cannot_be_met_is_diagnosed_by_name) {
  Garment g = testing::sewn_half_shells(tube(12.0));
  // Turned inside out, the tube's body lies outside it: stretching can only pull away.
  for (Piece& piece : g.pieces) {
    TriangleMesh mesh = piece.mesh;
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    piece.set_mesh(mesh);
  }
  sew_coincident_boundaries(g, SewOptions{});
  testing::add_band(g, "inside", 20.0, 80.0, 50.0);
  const RelaxResult r = solve(g);
  ASSERT_EQ(r.regions.size(), 1u);
  ASSERT_TRUE(r.regions[0].achieved);
  EXPECT_LE(*r.regions[0].achieved, 1e-6);
  bool named = false;
  for (const auto& d : r.diagnoses) named |= d.kind == "region_not_reached" && d.region == 0;
  EXPECT_TRUE(named);
  for (const auto& piece : r.pieces) EXPECT_GE(piece.metrics.strain_min, 0.0);
}

}  // namespace
}  // namespace pattern
