// The benchmark's anchor placement (axis_anchors.h) on a generated tube, 200 mm long.
#include "pattern/solve/axis_anchors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "pattern/error.h"
#include "pattern/mesh/generate.h"
#include "pattern/solve/pressure.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

Garment long_tube() {
  CylinderSpec spec;
  spec.radius = 40.0;
  spec.height = 200.0;  // the longest axis is z
  spec.edge_length = 8.0;
  return testing::make_garment({make_cylinder_cut_open(spec)});
}

TEST(axis_anchors, four_anchors_sit_at_their_fractions_of_the_long_axis_and_ask_the_uniform_strains_pressure) {
  Garment g = long_tube();
  const AxisAnchors placed = add_axis_anchors(g, 4, PressureModel::membrane);
  ASSERT_EQ(placed.piece, 0);
  ASSERT_EQ(placed.anchors.size(), 4u);
  ASSERT_EQ(g.pieces[0].anchors.size(), 4u);
  const Piece& piece = g.pieces[0];
  const double fractions[] = {0.25, 0.4, 0.55, 0.7};
  const double strains[] = {0.10, 0.15, 0.08, 0.12};
  std::set<int> vertices;
  for (size_t i = 0; i < 4; ++i) {
    const AxisAnchor& a = placed.anchors[i];
    vertices.insert(a.vertex);
    EXPECT_FALSE(piece.topology.is_boundary_vertex[a.vertex]) << i;
    EXPECT_NEAR(a.point.z(), fractions[i] * 200.0, 8.0) << i;  // within an edge of its level
    EXPECT_GT(a.point.y(), 0.0) << "on the high side of the next axis";
    const std::vector<double> uniform(piece.topology.edge_count(), strains[i]);
    EXPECT_EQ(a.pressure, membrane_pressures(piece.mesh, piece.topology, uniform, g.material.stiffness)[a.vertex]);
    EXPECT_GT(a.pressure, 0.0);
    EXPECT_EQ(piece.anchors[i].vertex, a.vertex);
    EXPECT_EQ(piece.anchors[i].value, a.pressure);
    EXPECT_EQ(piece.anchors[i].target, AnchorTarget::pressure);
  }
  EXPECT_EQ(vertices.size(), 4u) << "each vertex once";
}

TEST(axis_anchors, no_anchor_for_zero_and_a_usage_error_beyond_four) {
  const Garment g = long_tube();
  EXPECT_TRUE(axis_anchors(g, 0, PressureModel::membrane).anchors.empty());
  try {
    axis_anchors(g, 5, PressureModel::membrane);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_usage);
  }
}

// The benchmark's --anchor-strain-scale: the same vertices, asking the pressures of the scaled
// strains; a scale that is not positive and finite is a usage error.
TEST(axis_anchors, a_strain_scale_keeps_the_vertices_and_scales_the_strains_asked) {
  const Garment g = long_tube();
  const AxisAnchors base = axis_anchors(g, 4, PressureModel::membrane);
  const AxisAnchors scaled = axis_anchors(g, 4, PressureModel::membrane, 0.05);
  ASSERT_EQ(scaled.anchors.size(), 4u);
  const Piece& piece = g.pieces[0];
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(scaled.anchors[i].vertex, base.anchors[i].vertex) << i;
    EXPECT_EQ(scaled.anchors[i].uniform_strain, 0.05 * base.anchors[i].uniform_strain) << i;
    const std::vector<double> uniform(piece.topology.edge_count(), scaled.anchors[i].uniform_strain);
    EXPECT_EQ(scaled.anchors[i].pressure,
              membrane_pressures(piece.mesh, piece.topology, uniform, g.material.stiffness)[scaled.anchors[i].vertex]);
  }
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")})
    try {
      axis_anchors(g, 1, PressureModel::membrane, bad);
      FAIL() << bad << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_usage) << bad;
    }
}

}  // namespace
}  // namespace pattern
