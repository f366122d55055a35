#include "pattern/mesh/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"

namespace pattern {
namespace {

// Largest distance from a point on the cylinder of radius r (axis z) to that cylinder.
double max_radial_error(const TriangleMesh& mesh, double r) {
  double worst = 0.0;
  for (const auto& p : mesh.positions) worst = std::max(worst, std::abs(std::hypot(p.x(), p.y()) - r));
  return worst;
}

TEST(remesh, half_shells_keep_coincident_seam_vertices_and_meet_quality) {
  // Long thin triangles: 4 mm around, 16 mm along.
  CylinderSpec spec{.radius = 40, .height = 120, .edge_length = 4, .alternate_diagonals = false};
  auto shells = make_cylinder_half_shells(spec);
  RemeshOptions options;
  options.target_edge_length = 6.0;
  const auto result = remesh_assembly({shells[0], shells[1]}, options, {"front", "back"});
  ASSERT_FALSE(result.skipped);
  ASSERT_EQ(result.meshes.size(), 2u);
  for (size_t p = 0; p < 2; ++p) {
    const auto& q = result.after[p];
    SCOPED_TRACE(p);
    EXPECT_GE(q.min_angle_deg, 20.0);
    EXPECT_GE(q.fraction_within_aspect, 0.95);
    EXPECT_NEAR(q.edge_mean, 6.0, 1.0);
    EXPECT_LT(max_radial_error(result.meshes[p], 40.0), 0.5);
    const Topology topo = build_topology(result.meshes[p]);
    EXPECT_EQ(topo.boundary_loops.size(), 1u);
    EXPECT_EQ(topo.component_count, 1);
  }
  // Sewing the remeshed pieces at tolerance 0 finds both seams, full height.
  Garment garment;
  garment.pieces.push_back(make_piece("front", result.meshes[0]));
  garment.pieces.push_back(make_piece("back", result.meshes[1]));
  const auto sew = sew_coincident_boundaries(garment, {});
  ASSERT_EQ(sew.seams, 2);
  for (const auto& seam : garment.seams) {
    const auto& pa = garment.pieces[seam.side_a.piece].mesh.positions;
    double zmin = 1e9, zmax = -1e9;
    for (int v : seam.side_a.vertices) {
      zmin = std::min(zmin, pa[v].z());
      zmax = std::max(zmax, pa[v].z());
    }
    EXPECT_DOUBLE_EQ(zmin, 0.0);
    EXPECT_DOUBLE_EQ(zmax, 120.0);
  }
}

TEST(remesh, a_mesh_that_meets_the_target_is_left_alone_and_says_why) {
  const auto shells = make_cylinder_half_shells({.radius = 40, .height = 60, .edge_length = 5});
  const auto result = remesh_assembly({shells[0], shells[1]}, {});
  EXPECT_TRUE(result.skipped);
  EXPECT_NE(result.skip_reason.find("already meets the quality target"), std::string::npos);
  EXPECT_EQ(result.meshes[0].positions, shells[0].positions);
  EXPECT_EQ(result.meshes[1].triangles, shells[1].triangles);
}

TEST(remesh, output_is_bit_identical_run_to_run) {
  const auto cone = make_truncated_cone({.bottom_radius = 50, .top_radius = 30, .height = 100, .edge_length = 9,
                                         .cut_open = true});
  RemeshOptions options;
  options.target_edge_length = 5.0;
  const auto a = remesh_assembly({cone}, options);
  const auto b = remesh_assembly({cone}, options);
  ASSERT_FALSE(a.skipped);
  EXPECT_EQ(a.meshes[0].positions, b.meshes[0].positions);
  EXPECT_EQ(a.meshes[0].triangles, b.meshes[0].triangles);
}

TEST(remesh, protected_constraints_keep_every_boundary_vertex_and_split_long_ones) {
  // A cut-open tube with 10 mm boundary edges remeshed at 4 mm: every original boundary vertex
  // stays, bit for bit, and every boundary edge ends up no longer than the target.
  const auto tube = make_cylinder_cut_open({.radius = 30, .height = 60, .edge_length = 10});
  const Topology before = build_topology(tube);
  RemeshOptions options;
  options.target_edge_length = 4.0;
  options.protect_constraints = true;
  const auto result = remesh_assembly({tube}, options);
  ASSERT_FALSE(result.skipped);
  const TriangleMesh& out = result.meshes[0];
  const Topology after = build_topology(out);
  for (int v = 0; v < tube.vertex_count(); ++v) {
    if (!before.is_boundary_vertex[v]) continue;
    bool found = false;
    for (int w = 0; w < out.vertex_count() && !found; ++w) found = after.is_boundary_vertex[w] && out.positions[w] == tube.positions[v];
    EXPECT_TRUE(found) << "boundary vertex " << v << " lost";
  }
  for (int e = 0; e < after.edge_count(); ++e)
    if (after.is_boundary_edge(e))
      EXPECT_LE((out.positions[after.edges[e][0]] - out.positions[after.edges[e][1]]).norm(), 4.0 * 4.0 / 3.0 + 1e-9);
  EXPECT_EQ(after.boundary_loops.size(), 1u);
}

TEST(remesh, a_derived_target_gives_about_the_asked_face_count) {
  const auto tube = make_cylinder_tube({.radius = 40, .height = 120, .edge_length = 3, .alternate_diagonals = false});
  RemeshOptions options;
  options.target_faces = 2000;
  options.skip_if_good = false;
  const auto result = remesh_assembly({tube}, options);
  ASSERT_FALSE(result.skipped);
  EXPECT_NEAR(result.meshes[0].face_count(), 2000, 400);
  EXPECT_GE(result.after[0].min_angle_deg, 20.0);
}

}  // namespace
}  // namespace pattern
