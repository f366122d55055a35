// The baseline flattenings: exact where the answer is known, valid on curved pieces, and clear
// refusals on meshes CGAL cannot parameterise.
#include <gtest/gtest.h>

#include <cmath>

#include "pattern/error.h"
#include "pattern/flatten/arap.h"
#include "pattern/flatten/lscm.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/flatten/shrink.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "flatten/flatten_fixtures.h"

namespace pattern {
namespace {

using testing::cgal_baselines;
using testing::MeshWithTopology;
using testing::with_topology;

MeshWithTopology cylinder() { return with_topology(make_cylinder_cut_open({})); }
MeshWithTopology cap() { return with_topology(make_hemisphere_cap({})); }

TEST(Baselines, lscm_of_a_developable_piece_is_an_isometry_after_area_matching) {
  const MeshWithTopology p = cylinder();
  const BaselineResult r = lscm_layout(p.mesh, p.topo);
  EXPECT_EQ(r.method, "lscm");
  EXPECT_TRUE(check_pattern(p.mesh, p.topo, r.positions).valid());
  EXPECT_LE(length_error(p.topo, r.positions, edge_lengths(p.mesh, p.topo)), 1e-6);
}

TEST(Baselines, arap_of_a_developable_piece_is_an_isometry) {
  const MeshWithTopology p = cylinder();
  const BaselineResult r = arap_layout(p.mesh, p.topo);
  EXPECT_TRUE(check_pattern(p.mesh, p.topo, r.positions).valid());
  EXPECT_LE(length_error(p.topo, r.positions, edge_lengths(p.mesh, p.topo)), 1e-4);
}

TEST(Baselines, lscm_and_arap_flatten_a_hemisphere_without_flips_or_overlap) {
  const MeshWithTopology p = cap();
  for (const BaselineResult& r : cgal_baselines(p)) {
    testing::expect_valid_pattern(p, r.positions, r.method);
    // A sphere cannot flatten isometrically: both methods must distort lengths somewhat.
    EXPECT_GT(length_error(p.topo, r.positions, edge_lengths(p.mesh, p.topo)), 1e-3) << r.method;
  }
}

TEST(Baselines, lscm_area_matches_the_3d_area) {
  const MeshWithTopology p = cap();
  const BaselineResult r = lscm_layout(p.mesh, p.topo);
  double a3 = 0, a2 = 0;
  for (double a : face_areas(p.mesh)) a3 += a;
  for (const auto& t : p.mesh.triangles) {
    const Vec2 u = r.positions[t[1]] - r.positions[t[0]], w = r.positions[t[2]] - r.positions[t[0]];
    a2 += 0.5 * (u.x() * w.y() - u.y() * w.x());
  }
  EXPECT_NEAR(a2, a3, 1e-9 * a3);
}

TEST(Baselines, shrink_compresses_every_bar_by_the_reduction_on_a_developable_piece) {
  const MeshWithTopology p = cylinder();
  ShrinkOptions options;
  options.reduction = 0.1;
  const BaselineResult r = shrink_layout(p.mesh, p.topo, options);
  for (double s : wear_strains(p.mesh, p.topo, r.positions)) EXPECT_NEAR(s, 1.0 / 0.9 - 1.0, 1e-8);
  EXPECT_THROW(shrink_layout(p.mesh, p.topo, ShrinkOptions{1.0, {}}), Error);
}

void expect_bad_mesh_mentioning(const TriangleMesh& mesh, const std::string& words) {
  const Topology topo = build_topology(mesh);
  for (int method = 0; method < 2; ++method) {
    try {
      if (method == 0) lscm_layout(mesh, topo, {}, "leg");
      else arap_layout(mesh, topo, {}, "leg");
      ADD_FAILURE() << "no error for a mesh with " << words;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
      EXPECT_NE(e.message().find(words), std::string::npos) << e.message();
      EXPECT_NE(e.message().find("leg"), std::string::npos) << e.message();
      EXPECT_FALSE(e.hint().empty());
    }
  }
}

TEST(Baselines, tube_with_two_boundary_loops_is_rejected_with_a_cut_hint) {
  expect_bad_mesh_mentioning(make_cylinder_tube({}), "2 boundary loops");
}

TEST(Baselines, two_components_are_rejected) {
  auto shells = make_cylinder_half_shells({});
  TriangleMesh both = shells[0];
  const int offset = both.vertex_count();
  for (const auto& p : shells[1].positions) both.positions.push_back(p + Vec3(500, 0, 0));
  for (auto t : shells[1].triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  expect_bad_mesh_mentioning(both, "2 connected components");
}

}  // namespace
}  // namespace pattern
