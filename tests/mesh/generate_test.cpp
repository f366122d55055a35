#include "pattern/mesh/generate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pattern/mesh/geometry.h"

namespace pattern {
namespace {

double min_face_area(const TriangleMesh& mesh) {
  double smallest = INFINITY;
  for (double a : face_areas(mesh)) smallest = std::min(smallest, a);
  return smallest;
}

// Every face normal points away from the z axis (or up, for flat and saddle patches).
void expect_outward(const TriangleMesh& mesh, bool radial) {
  const auto normals = face_normals(mesh);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    const Vec3 out = radial ? Vec3(c.x(), c.y(), 0.0) : Vec3(0, 0, 1);
    ASSERT_GT(normals[f].dot(out), 0.0) << "face " << f;
  }
}

TEST(generate, cylinder_tube_is_an_open_annulus_with_outward_normals) {
  const auto mesh = make_cylinder_tube({.radius = 50, .height = 100, .edge_length = 8});
  const auto topo = build_topology(mesh);
  EXPECT_EQ(topo.boundary_loops.size(), 2u);
  EXPECT_EQ(topo.component_count, 1);
  EXPECT_EQ(topo.euler_characteristic(mesh.vertex_count()), 0);  // annulus
  expect_outward(mesh, true);
  EXPECT_GT(min_face_area(mesh), 0.0);
}

TEST(generate, cylinder_cut_open_is_a_disk_whose_cut_sides_coincide_exactly) {
  const CylinderSpec spec{.radius = 54.75, .height = 100, .edge_length = 4};
  const auto mesh = make_cylinder_cut_open(spec);
  const auto topo = build_topology(mesh);
  EXPECT_EQ(topo.boundary_loops.size(), 1u);
  EXPECT_EQ(topo.euler_characteristic(mesh.vertex_count()), 1);  // disk
  const int rows = static_cast<int>(std::lround(spec.height / spec.edge_length));
  const int last_column = (mesh.vertex_count() / (rows + 1)) - 1;
  for (int j = 0; j <= rows; ++j)
    EXPECT_EQ(mesh.positions[j], mesh.positions[last_column * (rows + 1) + j]) << "row " << j;
  expect_outward(mesh, true);
}

TEST(generate, half_shells_meet_on_two_seams_with_bit_identical_vertices) {
  const auto shells = make_cylinder_half_shells({.radius = 64.75, .height = 100, .edge_length = 8});
  int shared = 0;
  for (const auto& p : shells[0].positions)
    for (const auto& q : shells[1].positions) shared += p == q;
  const int rows = static_cast<int>(std::lround(100.0 / 8.0));
  EXPECT_EQ(shared, 2 * (rows + 1));
  for (const auto& shell : shells) {
    const auto topo = build_topology(shell);
    EXPECT_EQ(topo.boundary_loops.size(), 1u);
    expect_outward(shell, true);
  }
}

TEST(generate, cylinder_edges_are_near_the_target_length) {
  const auto mesh = make_cylinder_tube({.radius = 50, .height = 100, .edge_length = 4, .alternate_diagonals = true});
  const auto topo = build_topology(mesh);
  const auto lengths = edge_lengths(mesh, topo);
  for (double l : lengths) {
    EXPECT_GT(l, 3.5);
    EXPECT_LT(l, 4.5 * std::sqrt(2.0));  // diagonals are sqrt(2) longer
  }
}

TEST(generate, cone_hemisphere_disk_and_saddle_are_valid_disks_or_annuli) {
  const auto cone = make_truncated_cone({.bottom_radius = 50, .top_radius = 35, .height = 120, .edge_length = 6});
  auto topo = build_topology(cone);
  EXPECT_EQ(topo.boundary_loops.size(), 2u);
  expect_outward(cone, true);

  const auto cone_cut = make_truncated_cone({.edge_length = 6, .cut_open = true});
  topo = build_topology(cone_cut);
  EXPECT_EQ(topo.boundary_loops.size(), 1u);
  EXPECT_EQ(topo.euler_characteristic(cone_cut.vertex_count()), 1);

  const auto cap = make_hemisphere_cap({.radius = 50, .edge_length = 5});
  topo = build_topology(cap);
  EXPECT_EQ(topo.boundary_loops.size(), 1u);
  EXPECT_EQ(topo.euler_characteristic(cap.vertex_count()), 1);
  for (const auto& p : cap.positions) EXPECT_NEAR(p.norm(), 50.0, 1e-9);
  expect_outward(cap, false);  // every cap face faces up and out; z-component is positive
  double area = 0;
  for (double a : face_areas(cap)) area += a;
  EXPECT_NEAR(area, 2 * std::numbers::pi * 50 * 50, 0.02 * 2 * std::numbers::pi * 50 * 50);

  const auto disk = make_flat_disk({.radius = 40, .edge_length = 4});
  topo = build_topology(disk);
  EXPECT_EQ(topo.boundary_loops.size(), 1u);
  EXPECT_EQ(topo.euler_characteristic(disk.vertex_count()), 1);
  expect_outward(disk, false);
  EXPECT_GT(min_face_area(disk), 1.0);

  const auto saddle = make_saddle({.size = 100, .curvature = 0.01, .edge_length = 5});
  topo = build_topology(saddle);
  EXPECT_EQ(topo.boundary_loops.size(), 1u);
  expect_outward(saddle, false);
}

}  // namespace
}  // namespace pattern
