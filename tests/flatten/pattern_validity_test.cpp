// The validity checks must catch what they are for: a flipped triangle, a boundary that crosses
// itself, and seam sides of different length.
#include "pattern/flatten/pattern_validity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

std::vector<Vec2> flat_of(const TriangleMesh& mesh) {
  std::vector<Vec2> flat;
  for (const auto& p : mesh.positions) flat.emplace_back(p.x(), p.y());
  return flat;
}

TEST(PatternValidity, a_flat_disk_as_it_is_is_valid) {
  const TriangleMesh mesh = make_flat_disk({});
  const Topology topo = build_topology(mesh);
  const PatternValidity v = check_pattern(mesh, topo, flat_of(mesh));
  EXPECT_TRUE(v.valid());
  EXPECT_EQ(v.max_abs_z, 0.0);
}

TEST(PatternValidity, an_interior_vertex_pushed_past_its_ring_flips_triangles) {
  const TriangleMesh mesh = make_flat_disk({});
  const Topology topo = build_topology(mesh);
  auto flat = flat_of(mesh);
  const int pole = mesh.vertex_count() - 1;  // the centre, an interior vertex
  ASSERT_FALSE(topo.is_boundary_vertex[pole]);
  flat[pole] += Vec2(20.0, 0.0);  // well past its ring of radius ~8 mm
  const PatternValidity v = check_pattern(mesh, topo, flat);
  EXPECT_GT(v.flipped_triangles, 0);
  EXPECT_FALSE(v.valid());
}

TEST(PatternValidity, a_boundary_folded_over_itself_is_a_crossing) {
  // A long strip (a cut cylinder laid flat) bent round so its far end crosses its near end,
  // with every triangle still counter-clockwise: only the boundary check can see it.
  CylinderSpec spec;
  spec.radius = 50.0;
  spec.height = 20.0;
  const TriangleMesh mesh = make_cylinder_cut_open(spec);
  const Topology topo = build_topology(mesh);
  std::vector<Vec2> flat(mesh.positions.size());
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.positions[v];
    double angle = std::atan2(p.y(), p.x());
    if (angle < 0) angle += 2 * std::acos(-1.0);
    // Vertices at angle 0 are the start or, for the duplicated copies, the end of the strip.
    const bool end_copy = angle == 0 && v > mesh.vertex_count() / 2;
    if (end_copy) angle = 2 * std::acos(-1.0);
    const double sweep = angle * 1.15;  // 1.15 turns: the ends overlap
    const double r = 100.0 - p.z();  // z grows inward, which keeps the faces counter-clockwise
    flat[v] = r * Vec2(std::cos(sweep), std::sin(sweep));
  }
  const PatternValidity v = check_pattern(mesh, topo, flat);
  EXPECT_EQ(v.flipped_triangles, 0);
  EXPECT_GT(v.boundary_crossings, 0);
  EXPECT_FALSE(v.valid());
}

TEST(PatternValidity, seam_sides_of_different_flat_length_are_reported_unequal) {
  Garment g = testing::sewn_half_shells();
  ASSERT_EQ(g.seams.size(), 2u);
  // Lay each piece flat by its (x, z): not a development, but both sides of each seam are the
  // same straight generator, so they match. Then stretch the back piece by 1% in z.
  std::vector<std::vector<Vec2>> flats(2);
  for (int i = 0; i < 2; ++i)
    for (const auto& p : g.pieces[i].mesh.positions) flats[i].emplace_back(p.x(), p.z());
  std::vector<const std::vector<Vec2>*> layouts = {&flats[0], &flats[1]};
  for (const auto& c : check_seam_lengths(g, layouts)) EXPECT_TRUE(c.equal) << c.seam << " " << c.relative_difference;
  for (auto& q : flats[1]) q.y() *= 1.01;
  for (const auto& c : check_seam_lengths(g, layouts)) {
    EXPECT_FALSE(c.equal) << c.seam;
    EXPECT_NEAR(c.relative_difference, 0.01 / 1.01, 1e-9) << c.seam;
  }
}

}  // namespace
}  // namespace pattern
