#include "pattern/solve/area_stretch_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pattern/mesh/generate.h"
#include "pattern/solve/relax.h"
#include "solve/solve_fixtures.h"

namespace pattern {
namespace {

using pattern::testing::make_garment;

TEST(area_stretch_bound, hemisphere_needs_twice_its_area) {
  // Area 2 pi R^2 against a rim of 2 pi R: 2 pi R^2 / (pi R^2) = 2, up to the polygonal rim.
  CapSpec spec;
  spec.radius = 40;
  spec.edge_length = 3;
  const Piece piece = make_piece("cap", make_hemisphere_cap(spec));
  const auto b = area_stretch_bound(piece);
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->stretch, 2.0, 0.05);
  EXPECT_GT(b->stretch, needs_cut_stretch);
}

TEST(area_stretch_bound, cut_open_cylinder_follows_area_over_perimeter_squared) {
  // The grid's faces are flat strips: area = h * P exactly, boundary = 2 h + 2 P, with P the
  // ring polygon's perimeter.
  CylinderSpec spec;
  spec.radius = 50;
  spec.height = 120;
  spec.segments = 40;
  const Piece piece = make_piece("tube", make_cylinder_cut_open(spec));
  const double p = 40 * 2 * spec.radius * std::sin(std::numbers::pi / 40);
  const double expected = 4 * std::numbers::pi * spec.height * p / std::pow(2 * spec.height + 2 * p, 2);
  const auto b = area_stretch_bound(piece);
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->surface_area, spec.height * p, 1e-9 * spec.height * p);
  EXPECT_NEAR(b->stretch, expected, 1e-9);
  EXPECT_LT(b->stretch, 1.0);
}

TEST(area_stretch_bound, flat_disk_is_just_below_one) {
  // The isoperimetric inequality is sharp for the circle; a polygonal disk is slightly below.
  CapSpec spec;
  spec.radius = 50;
  spec.edge_length = 4;
  const auto b = area_stretch_bound(make_piece("disk", make_flat_disk(spec)));
  ASSERT_TRUE(b.has_value());
  EXPECT_LT(b->stretch, 1.0);
  EXPECT_GT(b->stretch, 0.98);
}

TEST(area_stretch_bound, closed_piece_has_no_bound) {
  TriangleMesh tet;
  tet.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  EXPECT_FALSE(area_stretch_bound(make_piece("tet", tet)).has_value());
}

TEST(area_stretch_bound, solver_reports_a_hemisphere_as_needing_a_cut_and_not_a_shallow_cap) {
  for (const double flatten : {1.0, 0.3}) {
    CapSpec spec;
    spec.radius = 40;
    TriangleMesh cap = make_hemisphere_cap(spec);
    for (auto& q : cap.positions) q.z() *= flatten;
    const Garment g = make_garment({cap}, false);
    RelaxOptions o;
    o.mode = RelaxMode::paper;
    o.max_iterations = 1;
    const RelaxResult r = relax_lengths(g, o);
    int needs_cut = 0;
    for (const auto& d : r.diagnoses)
      if (d.kind == "needs_cut") {
        ++needs_cut;
        EXPECT_NE(d.message.find("cut it"), std::string::npos) << d.message;
      }
    ASSERT_TRUE(r.pieces[0].metrics.area_stretch_bound.has_value());
    EXPECT_EQ(needs_cut, flatten == 1.0 ? 1 : 0) << "flatten " << flatten << ", bound "
                                                 << *r.pieces[0].metrics.area_stretch_bound;
  }
}

}  // namespace
}  // namespace pattern
