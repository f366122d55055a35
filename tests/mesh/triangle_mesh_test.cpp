#include "pattern/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pattern/error.h"
#include "pattern/mesh/generate.h"
#include "support/mesh_fixtures.h"

namespace pattern {
namespace {

using testing::octahedron;
using testing::torus_with_a_hole;

std::string thrown_message(const TriangleMesh& m) {
  try {
    build_topology(m, "m");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
    return e.message();
  }
  return "";
}

// Appends `b` to `a` as a separate component, with an unused vertex between them.
TriangleMesh side_by_side(TriangleMesh a, const TriangleMesh& b) {
  a.positions.emplace_back(1e3, 1e3, 1e3);
  const int offset = static_cast<int>(a.positions.size());
  for (const auto& p : b.positions) a.positions.push_back(p + Vec3(500, 0, 0));
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

// Genus sums over components and ignores unused vertices; a disk is one component, one loop,
// no handle.
TEST(topology, genus_sums_handles_over_components_and_only_a_disk_is_a_disk) {
  const TriangleMesh torus = torus_with_a_hole(8), disk = make_cylinder_cut_open({});
  const Topology t1 = build_topology(torus), t2 = build_topology(disk);
  EXPECT_EQ(t1.genus(), 1);
  EXPECT_FALSE(t1.is_disk());
  EXPECT_EQ(t2.genus(), 0);
  EXPECT_TRUE(t2.is_disk());
  const Topology both = build_topology(side_by_side(torus, disk));
  EXPECT_EQ(both.component_count, 2);
  EXPECT_EQ(both.genus(), 1);
  EXPECT_FALSE(both.is_disk());
  const Topology two_tori = build_topology(side_by_side(torus, torus));
  EXPECT_EQ(two_tori.genus(), 2);
  EXPECT_EQ(build_topology(side_by_side(disk, disk)).genus(), 0);
  EXPECT_EQ(build_topology(make_cylinder_tube({})).genus(), 0);
  EXPECT_FALSE(build_topology(make_cylinder_tube({})).is_disk());
}

TEST(build_topology, octahedron_edges_are_sorted_and_every_edge_has_two_faces) {
  const Topology t = build_topology(octahedron());
  ASSERT_EQ(t.edge_count(), 12);
  EXPECT_TRUE(std::is_sorted(t.edges.begin(), t.edges.end()));
  for (int e = 0; e < t.edge_count(); ++e) {
    EXPECT_LT(t.edges[e][0], t.edges[e][1]);
    EXPECT_FALSE(t.is_boundary_edge(e));
  }
  EXPECT_EQ(t.euler_characteristic(6), 2);
  EXPECT_EQ(t.component_count, 1);
  for (int v = 0; v < 6; ++v) EXPECT_EQ(t.vertex_faces.size(v), 4);
}

TEST(build_topology, face_edges_are_opposite_their_corners) {
  const TriangleMesh m = octahedron();
  const Topology t = build_topology(m);
  for (int f = 0; f < m.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto& e = t.edges[t.face_edges[f][k]];
      const int a = m.triangles[f][(k + 1) % 3], b = m.triangles[f][(k + 2) % 3];
      EXPECT_EQ(e[0], std::min(a, b));
      EXPECT_EQ(e[1], std::max(a, b));
    }
}

TEST(build_topology, tube_boundary_loops_follow_the_faces_and_start_at_their_smallest_vertex) {
  const TriangleMesh m = make_cylinder_tube({});
  const Topology t = build_topology(m);
  ASSERT_EQ(t.boundary_loops.size(), 2u);
  for (const auto& loop : t.boundary_loops) {
    EXPECT_EQ(loop.front(), *std::min_element(loop.begin(), loop.end()));
    for (int v : loop) EXPECT_TRUE(t.is_boundary_vertex[v]);
  }
  EXPECT_LT(t.boundary_loops[0][0], t.boundary_loops[1][0]);
  EXPECT_EQ(t.euler_characteristic(m.vertex_count()), 0);
}

TEST(build_topology, rejects_a_flipped_face_naming_both_faces) {
  TriangleMesh m = octahedron();
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const std::string msg = thrown_message(m);
  EXPECT_NE(msg.find("inconsistent orientation"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 3"), std::string::npos) << msg;
}

TEST(build_topology, rejects_non_manifold_edges_and_pinched_vertices) {
  TriangleMesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  EXPECT_NE(thrown_message(fin).find("shared by 3 faces"), std::string::npos);
  TriangleMesh bowtie;
  bowtie.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_NE(thrown_message(bowtie).find("vertex 0 is non-manifold"), std::string::npos);
  TriangleMesh bad;
  bad.positions = {{0, 0, 0}, {1, 0, 0}};
  bad.triangles = {{0, 1, 2}};
  EXPECT_NE(thrown_message(bad).find("refers to vertex 2"), std::string::npos);
}

TEST(build_topology, components_are_numbered_by_smallest_face) {
  TriangleMesh m = octahedron();
  const TriangleMesh o = octahedron();
  for (auto p : o.positions) m.positions.push_back(p + Vec3(5, 0, 0));
  // Interleave: the second octahedron's faces first.
  std::vector<std::array<int, 3>> faces;
  for (auto t : o.triangles) faces.push_back({t[0] + 6, t[1] + 6, t[2] + 6});
  faces.insert(faces.end(), o.triangles.begin(), o.triangles.end());
  m.triangles = faces;
  const Topology t = build_topology(m);
  EXPECT_EQ(t.component_count, 2);
  EXPECT_EQ(t.face_component[0], 0);
  EXPECT_EQ(t.face_component[8], 1);
}

}  // namespace
}  // namespace pattern
