// What a layout gives when worn: the pressure at an anchor on a seam counts every sewn vertex.
#include "pattern/flatten/wear.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>

#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/relax_model.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

constexpr double radius = 54.75;
constexpr double strain = 0.1;

// Every piece laid out exactly at a uniform strain: rest lengths l / (1 + strain), which a
// prism's faces (planar quads) lay flat exactly.
std::vector<std::vector<Vec2>> uniform_strain_layouts(const Garment& g) {
  std::vector<std::vector<Vec2>> layouts;
  for (const Piece& piece : g.pieces) {
    std::vector<double> rest = edge_lengths(piece.mesh, piece.topology);
    for (double& l : rest) l /= 1.0 + strain;
    const FlattenResult flat = flatten_from_lengths(piece.mesh, piece.topology, rest);
    EXPECT_LE(flat.length_error, 1e-12) << piece.name;
    layouts.push_back(flat.positions);
  }
  return layouts;
}

std::vector<const std::vector<Vec2>*> pointers(const std::vector<std::vector<Vec2>>& layouts) {
  std::vector<const std::vector<Vec2>*> out;
  for (const auto& l : layouts) out.push_back(&l);
  return out;
}

CylinderSpec spec() {
  CylinderSpec s;
  s.radius = radius;
  s.height = 100.0;
  s.edge_length = 8.0;
  return s;
}

// A uniformly stretched tube presses alike everywhere, T / R by Laplace's law, seam or not. Worn
// alone, the front half has at a seam vertex only its own side's bars, which lie in one plane
// with the vertex's one-sided normal (a column of the prism's planar quads): 0 Pa.
TEST(wear, a_seam_anchor_presses_as_an_anchor_off_the_seam_when_every_sewn_piece_is_worn) {
  Garment g = testing::sewn_half_shells(spec());
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);  // on a seam (angle 0)
  testing::add_anchor(g, 0, {0, radius, 50}, 50.0);  // mid-front, off the seams
  const auto layouts = uniform_strain_layouts(g);
  const auto worn = garment_wear_figures(g, pointers(layouts));
  ASSERT_EQ(worn.size(), 2u);
  ASSERT_TRUE(worn[0] && worn[1]);
  const auto& anchors = worn[0]->anchors;
  ASSERT_EQ(anchors.size(), 2u);
  EXPECT_EQ(anchors[0].anchor, 0);
  EXPECT_EQ(anchors[0].sewn_vertices, 2);
  EXPECT_EQ(anchors[1].sewn_vertices, 1);
  ASSERT_TRUE(anchors[0].pressure && anchors[1].pressure);
  const double off_seam = *anchors[1].pressure;
  // T / R with T = k * strain: 10.04 N/m * 0.1 / 54.75 mm = 18.3 Pa.
  EXPECT_NEAR(off_seam, 1000.0 * g.material.stiffness * strain / radius, 1e-12 * off_seam);
  EXPECT_NEAR(*anchors[0].pressure, off_seam, 1e-9 * off_seam);
  EXPECT_NEAR(*worn[0]->pressure_error, (std::abs(*anchors[0].pressure - 50) + std::abs(off_seam - 50)) / 2, 1e-12);

  const WearFigures alone = wear_figures(g.pieces[0], g.material, layouts[0]);
  ASSERT_TRUE(alone.anchors[0].pressure);
  EXPECT_LT(std::abs(*alone.anchors[0].pressure), 1e-9 * off_seam);
  EXPECT_EQ(*alone.anchors[1].pressure, off_seam);  // off the seam both agree, bit for bit
}

// One model of the garment serves every layout (io.export wears ours and each baseline's with
// it): two layouts at different strains through the one model give each the figures of a
// model built for it alone, bit for bit; without a model the seam vertices are unknown, not
// one-sided; a model of another garment is refused.
TEST(wear, one_model_serves_every_layout_of_the_garment) {
  Garment g = testing::sewn_half_shells(spec());
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);  // on a seam
  const auto layouts = uniform_strain_layouts(g);
  // A second layout: each piece's rest lengths shortened by a further 5 %.
  std::vector<std::vector<Vec2>> shorter = layouts;
  for (auto& l : shorter)
    for (Vec2& v : l) v *= 0.95;
  const std::unique_ptr<RelaxModel> model = wear_model(g);
  ASSERT_TRUE(model);
  for (const std::vector<std::vector<Vec2>>* set : {&layouts, &std::as_const(shorter)}) {
    const auto per_call = garment_wear_figures(g, pointers(*set));
    const auto once = garment_wear_figures(g, pointers(*set), model.get());
    for (int p = 0; p < 2; ++p) {
      ASSERT_TRUE(per_call[p] && once[p]);
      EXPECT_EQ(per_call[p]->vertex_pressures, once[p]->vertex_pressures);
      EXPECT_EQ(per_call[p]->vertex_tractions, once[p]->vertex_tractions);
    }
    ASSERT_EQ(once[0]->anchors.size(), 1u);
    ASSERT_TRUE(once[0]->anchors[0].pressure);
    EXPECT_EQ(per_call[0]->anchors[0].pressure, once[0]->anchors[0].pressure);
  }
  // The shorter layout presses harder: the model carried no strain over from the first.
  const auto first = garment_wear_figures(g, pointers(layouts), model.get());
  const auto second = garment_wear_figures(g, pointers(shorter), model.get());
  EXPECT_GT(*second[0]->anchors[0].pressure, 1.5 * *first[0]->anchors[0].pressure);
  EXPECT_FALSE(garment_wear_figures(g, pointers(layouts), nullptr)[0]->anchors[0].pressure);
  const Garment other = g;
  EXPECT_THROW(garment_wear_figures(other, pointers(layouts), model.get()), Error);
  // A garment the model cannot be built from: no model, and no throw.
  Garment stale = g;
  stale.pieces[0].topology.edges.clear();
  EXPECT_FALSE(wear_model(stale));
}

// Under the paper's eq. 5 too: at a uniform strain the seam vertex's node presses as an
// interior vertex with the same triangulation around it does (two columns on, the alternating
// diagonals' period; eq. 5 is not Laplace's law, so a vertex of other valence differs), and
// off the seam the value is the piece's own, bit for bit.
TEST(wear, under_eq_5_a_seam_anchor_presses_as_one_off_the_seam) {
  Garment g = testing::sewn_half_shells(spec());
  g.material.pressure_model = PressureModel::paper;
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);
  const double z = g.pieces[0].mesh.positions[g.pieces[0].anchors[0].vertex].z();
  std::vector<double> angles;
  for (const Vec3& q : g.pieces[0].mesh.positions)
    if (std::abs(q.z() - z) < 1e-9) angles.push_back(std::atan2(q.y(), q.x()));
  std::sort(angles.begin(), angles.end());
  ASSERT_GE(angles.size(), 3u);
  testing::add_anchor(g, 0, {radius * std::cos(angles[2]), radius * std::sin(angles[2]), z}, 50.0);
  const auto layouts = uniform_strain_layouts(g);
  const auto worn = garment_wear_figures(g, pointers(layouts));
  ASSERT_TRUE(worn[0]);
  EXPECT_EQ(worn[0]->pressure_model, PressureModel::paper);
  const auto& anchors = worn[0]->anchors;
  ASSERT_TRUE(anchors[0].pressure && anchors[1].pressure);
  EXPECT_GT(*anchors[1].pressure, 0.0);
  EXPECT_NEAR(*anchors[0].pressure, *anchors[1].pressure, 1e-9 * *anchors[1].pressure);
  const WearFigures alone = wear_figures(g.pieces[0], g.material, layouts[0]);
  EXPECT_EQ(*alone.anchors[1].pressure, *anchors[1].pressure);
  // Eq. 5's balance has no unit of pressure: no friction figure under it.
  EXPECT_TRUE(worn[0]->vertex_tractions.empty());
  EXPECT_EQ(worn[0]->friction.vertices, 0);
}

// A garment the solver's model cannot take (here edge kinds out of date with the topology)
// leaves a seam anchor's pressure unknown, not the one-sided value.
TEST(wear, a_seam_anchor_is_unknown_not_one_sided_where_the_model_cannot_be_built) {
  Garment g = testing::sewn_half_shells(spec());
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);
  testing::add_anchor(g, 0, {0, radius, 50}, 50.0);
  const auto layouts = uniform_strain_layouts(g);
  g.pieces[1].edge_kind.pop_back();
  const auto worn = garment_wear_figures(g, pointers(layouts));
  ASSERT_TRUE(worn[0]);
  EXPECT_EQ(worn[0]->anchors[0].sewn_vertices, 2);
  EXPECT_FALSE(worn[0]->anchors[0].pressure);
  ASSERT_TRUE(worn[0]->anchors[1].pressure);
  EXPECT_EQ(*worn[0]->pressure_error, std::abs(*worn[0]->anchors[1].pressure - 50));
  // Without the model no traction is known: no friction figure, rather than a one-sided one.
  EXPECT_TRUE(worn[0]->vertex_tractions.empty());
  EXPECT_EQ(worn[0]->friction.vertices, 0);
}

// A tube cut open along one generator is sewn to itself: its anchor there counts both sides too.
TEST(wear, an_anchor_on_a_self_seam_counts_both_sides) {
  Garment g = testing::make_garment({make_cylinder_cut_open(spec())});
  ASSERT_FALSE(g.sewn_nodes.empty());
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);
  testing::add_anchor(g, 0, {-radius, 0, 50}, 50.0);
  const auto layouts = uniform_strain_layouts(g);
  const auto worn = garment_wear_figures(g, pointers(layouts));
  ASSERT_TRUE(worn[0]);
  const auto& anchors = worn[0]->anchors;
  ASSERT_EQ(anchors.size(), 2u);
  EXPECT_EQ(anchors[0].sewn_vertices, 2);
  ASSERT_TRUE(anchors[0].pressure && anchors[1].pressure);
  EXPECT_NEAR(*anchors[0].pressure, *anchors[1].pressure, 1e-9 * *anchors[1].pressure);
}

// Where a piece sewn to the anchor's vertex has no layout, the pressure there is not known.
TEST(wear, a_seam_anchor_has_no_pressure_where_a_sewn_piece_has_no_layout) {
  Garment g = testing::sewn_half_shells(spec());
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);
  testing::add_anchor(g, 0, {0, radius, 50}, 50.0);
  const auto layouts = uniform_strain_layouts(g);
  const auto worn = garment_wear_figures(g, {&layouts[0], nullptr});
  ASSERT_TRUE(worn[0]);
  EXPECT_FALSE(worn[1]);
  EXPECT_FALSE(worn[0]->anchors[0].pressure);
  ASSERT_TRUE(worn[0]->anchors[1].pressure);
  EXPECT_EQ(*worn[0]->pressure_error, std::abs(*worn[0]->anchors[1].pressure - 50));
}

// The vertices of a piece on none of its free edges (its openings), where the map's summary looks.
std::vector<int> off_the_openings(const Piece& piece) {
  std::vector<std::uint8_t> on(piece.mesh.vertex_count(), 0);
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.edge_kind[e] == EdgeKind::free) on[piece.topology.edges[e][0]] = on[piece.topology.edges[e][1]] = 1;
  std::vector<int> out;
  for (int v = 0; v < piece.mesh.vertex_count(); ++v)
    if (!on[v]) out.push_back(v);
  return out;
}

// Laplace's law at every vertex, not only at the anchors: a uniformly stretched tube presses T / R
// everywhere off its openings, on the seams too (where each node counts both pieces' bars), and
// the vertices sewn into one node have one pressure, bit for bit.
TEST(wear, a_uniformly_stretched_tube_presses_by_laplaces_law_at_every_vertex_off_its_openings) {
  Garment g = testing::sewn_half_shells(spec());
  const auto layouts = uniform_strain_layouts(g);
  const auto worn = garment_wear_figures(g, pointers(layouts));
  const double laplace = 1000.0 * g.material.stiffness * strain / radius;
  for (int p = 0; p < 2; ++p) {
    ASSERT_TRUE(worn[p]);
    const auto& map = worn[p]->vertex_pressures;
    ASSERT_EQ(static_cast<int>(map.size()), g.pieces[p].mesh.vertex_count());
    const std::vector<int> inside = off_the_openings(g.pieces[p]);
    for (const int v : inside) {
      ASSERT_TRUE(map[v]) << g.pieces[p].name << " vertex " << v;
      EXPECT_NEAR(*map[v], laplace, 1e-9 * laplace) << g.pieces[p].name << " vertex " << v;
    }
    const PressureMapSummary& summary = worn[p]->pressure_map;
    EXPECT_EQ(summary.vertices, static_cast<int>(inside.size()));
    EXPECT_EQ(summary.undefined, 0);
    EXPECT_NEAR(summary.min, laplace, 1e-9 * laplace);
    EXPECT_NEAR(summary.max, laplace, 1e-9 * laplace);
    EXPECT_NEAR(summary.mean, laplace, 1e-9 * laplace);
    EXPECT_NEAR(summary.p05, laplace, 1e-9 * laplace);
    EXPECT_NEAR(summary.p95, laplace, 1e-9 * laplace);
    EXPECT_EQ(summary.negative_area_fraction, 0.0);
  }
  // Balanced by Laplace's law: no friction needed anywhere, seams included.
  for (int p = 0; p < 2; ++p) {
    const auto& tractions = worn[p]->vertex_tractions;
    ASSERT_EQ(tractions.size(), worn[p]->vertex_pressures.size());
    for (const int v : off_the_openings(g.pieces[p])) {
      ASSERT_TRUE(tractions[v]) << g.pieces[p].name << " vertex " << v;
      EXPECT_LE(*tractions[v], 1e-9 * laplace) << g.pieces[p].name << " vertex " << v;
    }
    EXPECT_EQ(worn[p]->friction.vertices, static_cast<int>(off_the_openings(g.pieces[p]).size()));
    EXPECT_LE(worn[p]->friction.p95, 1e-9);
  }
  EXPECT_LE(summarize_garment_friction(g, worn).max, 1e-9);
  int seam_vertices = 0;
  for (const auto& node : g.sewn_nodes) {
    ASSERT_GE(node.size(), 2u);
    const auto first = worn[node[0].piece]->vertex_pressures[node[0].vertex];
    ASSERT_TRUE(first);
    for (const VertexRef& r : node) {
      EXPECT_EQ(worn[r.piece]->vertex_pressures[r.vertex], first);
      ++seam_vertices;
    }
  }
  EXPECT_GT(seam_vertices, 0);
}

// A tube worn over a limb presses T / R on it; worn inside a pipe (the faces turned over, so
// that the body lies on the other side) the same pattern pulls away from it, -T / R over all its
// area. The tube is cut open along one generator and sewn to itself there.
TEST(wear, a_tube_presses_over_a_limb_and_pulls_away_inside_a_pipe) {
  const TriangleMesh limb = make_cylinder_cut_open(spec());
  TriangleMesh pipe = limb;
  for (auto& t : pipe.triangles) std::swap(t[1], t[2]);
  std::vector<WearFigures> worn;
  double laplace = 0;
  for (const TriangleMesh* mesh : {&limb, static_cast<const TriangleMesh*>(&pipe)}) {
    Garment g = testing::make_garment({*mesh});
    ASSERT_FALSE(g.sewn_nodes.empty());
    laplace = 1000.0 * g.material.stiffness * strain / radius;
    const auto layouts = uniform_strain_layouts(g);
    worn.push_back(*garment_wear_figures(g, pointers(layouts))[0]);
  }
  for (const bool over : {true, false}) {
    SCOPED_TRACE(over ? "over a limb" : "inside a pipe");
    const PressureMapSummary& m = worn[over ? 0 : 1].pressure_map;
    const double expected = over ? laplace : -laplace;
    ASSERT_GT(m.vertices, 100);
    EXPECT_EQ(m.undefined, 0);
    for (const double q : {m.min, m.p05, m.median, m.mean, m.p95, m.max}) EXPECT_NEAR(q, expected, 1e-9 * laplace);
    EXPECT_EQ(m.negative_area_fraction, over ? 0.0 : 1.0);
  }
  for (size_t v = 0; v < worn[0].vertex_pressures.size(); ++v) {
    ASSERT_TRUE(worn[0].vertex_pressures[v] && worn[1].vertex_pressures[v]);
    EXPECT_NEAR(*worn[1].vertex_pressures[v], -*worn[0].vertex_pressures[v], 1e-9 * laplace) << v;
  }
}

// The summary weighs each vertex by its area: on a disk whose interior vertices are given
// pressures 1, 2, 3, ... Pa in vertex order, and areas 1 mm^2 except one vertex a quarter of
// the way of 1e6 mm^2, that vertex's pressure is every quantile, where vertex counts would put
// them a twentieth, half and 95 % of the way. A value that is not finite counts as undefined,
// and only pressures below -lifting_floor_pa count as pulling away.
TEST(wear, the_pressure_map_summary_weighs_vertices_by_area) {
  CapSpec disk;
  disk.radius = 40.0;
  Garment g = testing::make_garment({make_flat_disk(disk)});
  const Piece& piece = g.pieces[0];
  const std::vector<int> inside = off_the_openings(piece);
  ASSERT_GT(inside.size(), 20u);
  std::vector<std::optional<double>> pressures(piece.mesh.vertex_count(), -1e6);  // on the rim: not counted
  std::vector<double> areas(piece.mesh.vertex_count(), 1.0);
  for (size_t k = 0; k < inside.size(); ++k) pressures[inside[k]] = static_cast<double>(k + 1);
  const int heavy = inside[inside.size() / 4];
  areas[heavy] = 1e6;
  pressures[inside.back()] = std::numeric_limits<double>::quiet_NaN();
  pressures[inside[inside.size() - 2]].reset();
  pressures[inside[0]] = -0.5 * lifting_floor_pa;  // rounding about 0: not pulling away
  pressures[inside[1]] = -2.0 * lifting_floor_pa;  // pulling away
  const PressureMapSummary m = summarize_pressure_map(piece, pressures, areas);
  const int n = static_cast<int>(inside.size());
  EXPECT_EQ(m.vertices, n - 2);
  EXPECT_EQ(m.undefined, 2);
  EXPECT_EQ(m.min, -2.0 * lifting_floor_pa);
  EXPECT_EQ(m.max, static_cast<double>(n - 2));
  EXPECT_EQ(m.p05, *pressures[heavy]);
  EXPECT_EQ(m.median, *pressures[heavy]);
  EXPECT_EQ(m.p95, *pressures[heavy]);
  const double total = (n - 3) + 1e6;
  EXPECT_NEAR(m.negative_area_fraction, 1.0 / total, 1e-18);
  double weighted = 0.0;
  for (const int v : inside)
    if (pressures[v] && std::isfinite(*pressures[v])) weighted += areas[v] * *pressures[v];
  EXPECT_NEAR(m.mean, weighted / total, 1e-12 * m.max);
  // All areas 0 (degenerate faces): the vertices weigh alike, so the median is the middle one.
  const PressureMapSummary alike = summarize_pressure_map(piece, pressures, std::vector<double>(areas.size(), 0.0));
  EXPECT_EQ(alike.vertices, n - 2);
  EXPECT_NEAR(alike.negative_area_fraction, 1.0 / (n - 2), 1e-15);
  EXPECT_NEAR(alike.median, (n - 2) / 2.0, 1.0);
}

// The garment's summary weighs every piece's vertices together: the front pressing T / R and the
// back, laid out 3 % smaller, more, each with half the area, so the garment's 5 % quantile is
// the front's pressure and its 95 % the back's, where neither piece's own quantiles span both.
TEST(wear, the_garments_pressure_map_summary_takes_every_piece_at_once) {
  Garment g = testing::sewn_half_shells(spec());
  auto layouts = uniform_strain_layouts(g);
  for (Vec2& q : layouts[1]) q *= 0.97;
  const auto worn = garment_wear_figures(g, pointers(layouts));
  const PressureMapSummary whole = summarize_garment_pressure_map(g, worn);
  const PressureMapSummary& front = worn[0]->pressure_map;
  const PressureMapSummary& back = worn[1]->pressure_map;
  EXPECT_EQ(whole.vertices, front.vertices + back.vertices);
  EXPECT_LT(front.p95, back.p05);  // the seams lie between
  EXPECT_EQ(whole.min, std::min(front.min, back.min));
  EXPECT_EQ(whole.max, std::max(front.max, back.max));
  EXPECT_LE(whole.p05, front.median);
  EXPECT_GE(whole.p95, back.median);
  EXPECT_GT(whole.median, front.p05);
  EXPECT_LT(whole.median, back.p95);
  EXPECT_THROW(summarize_garment_pressure_map(g, {worn[0]}), Error);
}

// A layout of the 3D lengths themselves (an isometry, as LSCM gives a developable piece) presses
// nothing: the map is 0 Pa to rounding, and none of it counts as pulling away.
TEST(wear, an_isometric_layout_presses_nothing_and_pulls_nowhere) {
  Garment g = testing::sewn_half_shells(spec());
  std::vector<std::vector<Vec2>> layouts;
  for (const Piece& piece : g.pieces)
    layouts.push_back(
        flatten_from_lengths(piece.mesh, piece.topology, edge_lengths(piece.mesh, piece.topology)).positions);
  const auto worn = garment_wear_figures(g, pointers(layouts));
  for (const auto& w : worn) {
    ASSERT_TRUE(w);
    ASSERT_GT(w->pressure_map.vertices, 100);
    EXPECT_LT(std::max(std::abs(w->pressure_map.min), std::abs(w->pressure_map.max)), 1e-6);
    EXPECT_EQ(w->pressure_map.negative_area_fraction, 0.0);
  }
}

// The map and the anchors' figures are one formula: at an anchor, on a seam or off it, the map
// gives the anchor's pressure.
TEST(wear, the_pressure_map_at_an_anchor_is_the_anchors_pressure) {
  Garment g = testing::sewn_half_shells(spec());
  testing::add_anchor(g, 0, {radius, 0, 50}, 50.0);
  testing::add_anchor(g, 0, {0, radius, 50}, 50.0);
  auto layouts = uniform_strain_layouts(g);
  // Not uniform, so that the seam's node sums two different sides: the back 3 % longer.
  for (Vec2& q : layouts[1]) q *= 0.97;
  const auto worn = garment_wear_figures(g, pointers(layouts));
  ASSERT_TRUE(worn[0]);
  for (const AnchorPressure& a : worn[0]->anchors) {
    ASSERT_TRUE(a.pressure && worn[0]->vertex_pressures[a.vertex]);
    EXPECT_NEAR(*worn[0]->vertex_pressures[a.vertex], *a.pressure, 1e-12 * std::abs(*a.pressure)) << a.vertex;
  }
  EXPECT_EQ(worn[0]->anchors[0].sewn_vertices, 2);
  EXPECT_GT(*worn[0]->anchors[0].pressure, *worn[0]->anchors[1].pressure);  // the back's side pulls harder
}

// Where a piece sewn to a vertex has no layout, the map does not know the pressure there: each
// seam vertex off the openings is counted undefined, and the rest of the map stands.
TEST(wear, the_pressure_map_is_unknown_at_seam_vertices_whose_other_piece_has_no_layout) {
  Garment g = testing::sewn_half_shells(spec());
  const auto layouts = uniform_strain_layouts(g);
  const auto worn = garment_wear_figures(g, {&layouts[0], nullptr});
  ASSERT_TRUE(worn[0]);
  std::vector<std::uint8_t> sewn(g.pieces[0].mesh.vertex_count(), 0);
  for (const auto& node : g.sewn_nodes)
    for (const VertexRef& r : node)
      if (r.piece == 0) sewn[r.vertex] = 1;
  int unknown = 0;
  for (const int v : off_the_openings(g.pieces[0])) {
    EXPECT_EQ(worn[0]->vertex_pressures[v].has_value(), !sewn[v]) << v;
    unknown += sewn[v];
  }
  EXPECT_GT(unknown, 0);
  EXPECT_EQ(worn[0]->pressure_map.undefined, unknown);
  EXPECT_EQ(worn[0]->pressure_map.vertices + unknown, static_cast<int>(off_the_openings(g.pieces[0]).size()));
}

// Eq. 5 divides by the mean curvature: on a flat disk it is undefined at every vertex, and the
// map says so (no value, never a NaN); the membrane model gives 0 Pa there, as a flat sheet does.
TEST(wear, on_a_flat_disk_eq_5_leaves_the_map_undefined_and_the_membrane_gives_zero) {
  CapSpec disk;
  disk.radius = 40.0;
  Garment g = testing::make_garment({make_flat_disk(disk)});
  std::vector<Vec2> layout;
  for (const Vec3& q : g.pieces[0].mesh.positions) layout.emplace_back(q.x() / 1.1, q.y() / 1.1);
  const WearFigures membrane = wear_figures(g.pieces[0], g.material, layout);
  ASSERT_GT(membrane.pressure_map.vertices, 0);
  EXPECT_EQ(membrane.pressure_map.undefined, 0);
  EXPECT_NEAR(membrane.pressure_map.max, 0.0, 1e-9);
  EXPECT_NEAR(membrane.pressure_map.min, 0.0, 1e-9);
  g.material.pressure_model = PressureModel::paper;
  const auto paper = garment_wear_figures(g, {&layout});
  ASSERT_TRUE(paper[0]);
  for (const auto& p : paper[0]->vertex_pressures) EXPECT_FALSE(p.has_value());
  EXPECT_EQ(paper[0]->pressure_map.vertices, 0);
  EXPECT_EQ(paper[0]->pressure_map.undefined, static_cast<int>(off_the_openings(g.pieces[0]).size()));
}

}  // namespace
}  // namespace pattern
