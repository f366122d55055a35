// What a layout gives when worn: the pressure at an anchor on a seam counts every sewn vertex.
#include "pattern/flatten/wear.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pattern/flatten/from_lengths.h"
#include "pattern/mesh/geometry.h"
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

}  // namespace
}  // namespace pattern
