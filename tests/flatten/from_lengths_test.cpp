// Flattening from lengths on meshes with known flat shapes.
#include "pattern/flatten/from_lengths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pattern/error.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "support/mesh_fixtures.h"

namespace pattern {
namespace {

constexpr double pi = std::numbers::pi;

// Vertices at angle 0 of the bottom (z = 0) and top (z = height) rings of a cut-open cylinder:
// {bottom start, bottom end, top start, top end}, where "end" is the duplicated copy.
std::array<int, 4> cylinder_corners(const TriangleMesh& mesh, double radius, double height) {
  std::array<int, 4> corners = {-1, -1, -1, -1};
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.positions[v];
    if (std::abs(p.y()) > 1e-9 || p.x() < radius - 1e-9) continue;
    const int base = std::abs(p.z()) < 1e-9 ? 0 : std::abs(p.z() - height) < 1e-9 ? 2 : -1;
    if (base < 0) continue;
    (corners[base] < 0 ? corners[base] : corners[base + 1]) = v;
  }
  return corners;
}

TEST(FlattenFromLengths, cylinder_cut_open_becomes_rectangle_of_chord_corrected_circumference) {
  CylinderSpec spec;
  spec.radius = 50.0;
  spec.height = 100.0;
  spec.edge_length = 8.0;
  const TriangleMesh mesh = make_cylinder_cut_open(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const FlattenResult result = flatten_from_lengths(mesh, topo, rest);

  EXPECT_LE(result.length_error, 1e-9);
  EXPECT_TRUE(result.validity.valid());
  EXPECT_EQ(result.validity.flipped_triangles, 0);
  EXPECT_EQ(result.validity.boundary_crossings, 0);

  // Segments around: count the bottom ring's edges (boundary edges at z = 0).
  int segments = 0;
  for (int e = 0; e < topo.edge_count(); ++e)
    if (std::abs(mesh.positions[topo.edges[e][0]].z()) < 1e-9 && std::abs(mesh.positions[topo.edges[e][1]].z()) < 1e-9)
      ++segments;
  ASSERT_GT(segments, 6);
  const double width = segments * 2.0 * spec.radius * std::sin(pi / segments);
  const auto c = cylinder_corners(mesh, spec.radius, spec.height);
  for (int v : c) ASSERT_GE(v, 0);
  const auto& p = result.positions;
  EXPECT_NEAR((p[c[0]] - p[c[1]]).norm(), width, 1e-7 * width);
  EXPECT_NEAR((p[c[2]] - p[c[3]]).norm(), width, 1e-7 * width);
  EXPECT_NEAR((p[c[0]] - p[c[2]]).norm(), spec.height, 1e-7 * spec.height);
  EXPECT_NEAR((p[c[1]] - p[c[3]]).norm(), spec.height, 1e-7 * spec.height);
  // Right angles: both diagonals are sqrt(W^2 + H^2).
  const double diagonal = std::hypot(width, spec.height);
  EXPECT_NEAR((p[c[0]] - p[c[3]]).norm(), diagonal, 1e-7 * diagonal);
  EXPECT_NEAR((p[c[1]] - p[c[2]]).norm(), diagonal, 1e-7 * diagonal);
}

TEST(FlattenFromLengths, longest_edge_is_fixed_on_the_x_axis_with_its_rest_length) {
  CylinderSpec spec;
  spec.alternate_diagonals = false;
  const TriangleMesh mesh = make_cylinder_cut_open(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const LayoutResult layout = layout_from_lengths(mesh, topo, rest);
  ASSERT_EQ(layout.fixed_vertices.size(), 1u);
  const auto [a, b] = layout.fixed_vertices[0];
  EXPECT_EQ(layout.positions[a], Vec2(0, 0));
  const double longest = *std::max_element(rest.begin(), rest.end());
  EXPECT_EQ(layout.positions[b], Vec2(longest, 0));
}

TEST(FlattenFromLengths, least_squares_layout_alone_is_exact_on_developable_lengths) {
  CylinderSpec spec;
  const TriangleMesh mesh = make_cylinder_cut_open(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const LayoutResult layout = layout_from_lengths(mesh, topo, rest);
  // The angles of a developable piece are consistent, so the linear system has an exact solution.
  EXPECT_LE(layout.length_error, 1e-9);
  EXPECT_EQ(layout.flipped_triangles, 0);
}

// Distances from two vertices to all others match: the two layouts are congruent.
void expect_congruent(const std::vector<Vec2>& a, const std::vector<Vec2>& b, int i, int j, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t v = 0; v < a.size(); ++v) {
    EXPECT_NEAR((a[v] - a[i]).norm(), (b[v] - b[i]).norm(), tol) << "vertex " << v;
    EXPECT_NEAR((a[v] - a[j]).norm(), (b[v] - b[j]).norm(), tol) << "vertex " << v;
  }
}

TEST(FlattenFromLengths, flat_disk_lifted_into_3d_comes_back_congruent) {
  CapSpec spec;
  spec.radius = 60.0;
  TriangleMesh mesh = make_flat_disk(spec);
  std::vector<Vec2> original;
  for (const auto& p : mesh.positions) original.emplace_back(p.x(), p.y());
  // Lift: a rotation about an oblique axis and a translation.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : mesh.positions) p = r * p + Vec3(10, -20, 30);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const FlattenResult result = flatten_from_lengths(mesh, topo, rest);
  EXPECT_LE(result.length_error, 1e-9);
  EXPECT_TRUE(result.validity.valid());
  expect_congruent(result.positions, original, 0, mesh.vertex_count() - 1, 1e-7);
}

// The exact development of a truncated cone mesh's vertices onto the plane: a known flat mesh
// with the cone's connectivity.
std::vector<Vec2> cone_development(const TriangleMesh& mesh, const ConeSpec& spec) {
  const double slant = std::hypot(spec.height, spec.bottom_radius - spec.top_radius);
  const double apex_to_bottom = spec.bottom_radius * slant / (spec.bottom_radius - spec.top_radius);
  const double opening = spec.bottom_radius / apex_to_bottom;  // flat angle per unit 3D angle
  std::vector<Vec2> flat(mesh.positions.size());
  std::vector<char> seen_zero_at(mesh.positions.size(), 0);
  std::vector<double> zero_z;  // rings whose angle-0 vertex was already seen
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.positions[v];
    double angle = std::atan2(p.y(), p.x());
    if (angle < 0) angle += 2 * pi;
    if (std::abs(p.y()) < 1e-12 && p.x() > 0) {
      bool second = false;
      for (double z : zero_z) second = second || z == p.z();
      if (second) angle = 2 * pi;
      else zero_z.push_back(p.z());
    }
    const double r = std::hypot(p.x(), p.y());
    const double rho = r * slant / (spec.bottom_radius - spec.top_radius);
    flat[v] = rho * Vec2(std::cos(opening * angle), std::sin(opening * angle));
  }
  return flat;
}

TEST(FlattenFromLengths, developable_cone_lengths_give_its_development) {
  ConeSpec spec;
  spec.cut_open = true;
  const TriangleMesh mesh = make_truncated_cone(spec);
  const Topology topo = build_topology(mesh);
  ASSERT_EQ(topo.boundary_loops.size(), 1u);
  const auto development = cone_development(mesh, spec);
  const auto rest = flat_edge_lengths(topo, development);
  const FlattenResult result = flatten_from_lengths(mesh, topo, rest);
  EXPECT_LE(result.length_error, 1e-9);
  EXPECT_TRUE(result.validity.valid());
  expect_congruent(result.positions, development, 0, mesh.vertex_count() - 1, 1e-7);
}

TEST(FlattenFromLengths, cone_mesh_3d_lengths_flatten_validly_with_small_error) {
  ConeSpec spec;
  spec.cut_open = true;
  const TriangleMesh mesh = make_truncated_cone(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const FlattenResult result = flatten_from_lengths(mesh, topo, rest);
  EXPECT_TRUE(result.validity.valid());
  EXPECT_LE(result.length_error, 1e-3);
  EXPECT_LE(result.refine.energy_after, result.refine.energy_before);
}

TEST(FlattenFromLengths, refinement_lowers_error_on_a_curved_cap_and_keeps_triangles_unflipped) {
  CapSpec spec;
  const TriangleMesh mesh = make_hemisphere_cap(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const FlattenResult result = flatten_from_lengths(mesh, topo, rest);
  EXPECT_EQ(result.refine.flipped_after, 0);
  EXPECT_TRUE(result.validity.valid());
  EXPECT_LT(result.refine.energy_after, result.refine.energy_before);
  EXPECT_LT(result.refine.length_error_after, result.refine.length_error_before);
  EXPECT_GT(result.length_error, 1e-3);  // a hemisphere is not developable: some error must remain
}

TEST(FlattenFromLengths, shrunk_lengths_scale_the_pattern) {
  CylinderSpec spec;
  const TriangleMesh mesh = make_cylinder_cut_open(spec);
  const Topology topo = build_topology(mesh);
  auto rest = edge_lengths(mesh, topo);
  const FlattenResult full = flatten_from_lengths(mesh, topo, rest);
  for (double& l : rest) l *= 0.9;
  const FlattenResult shrunk = flatten_from_lengths(mesh, topo, rest);
  EXPECT_LE(shrunk.length_error, 1e-9);
  const auto strains = wear_strains(mesh, topo, shrunk.positions);
  for (double s : strains) EXPECT_NEAR(s, 1.0 / 0.9 - 1.0, 1e-8);
  EXPECT_NEAR((shrunk.positions[5] - shrunk.positions[0]).norm(), 0.9 * (full.positions[5] - full.positions[0]).norm(), 1e-7);
}

TEST(FlattenFromLengths, output_is_bit_identical_run_to_run) {
  CapSpec spec;
  const TriangleMesh mesh = make_hemisphere_cap(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const auto a = flatten_from_lengths(mesh, topo, rest).positions;
  const auto b = flatten_from_lengths(mesh, topo, rest).positions;
  ASSERT_EQ(a.size(), b.size());
  for (size_t v = 0; v < a.size(); ++v) EXPECT_TRUE(a[v] == b[v]) << "vertex " << v;
}

TEST(FlattenFromLengths, non_positive_rest_length_is_a_clear_error) {
  const TriangleMesh mesh = make_flat_disk({});
  const Topology topo = build_topology(mesh);
  auto rest = edge_lengths(mesh, topo);
  rest[3] = 0.0;
  EXPECT_THROW(flatten_from_lengths(mesh, topo, rest), Error);
}

}  // namespace
}  // namespace pattern

namespace pattern {
namespace {

TEST(FlattenUpright, body_up_is_pattern_up_on_a_standing_cylinder) {
  CylinderSpec spec;
  const TriangleMesh mesh = make_cylinder_cut_open(spec);
  const Topology topo = build_topology(mesh);
  const FlattenResult r = flatten_from_lengths(mesh, topo, edge_lengths(mesh, topo));
  // Every vertex's flat y is its height z (the rectangle stands upright, bottom at y = 0).
  for (int v = 0; v < mesh.vertex_count(); ++v) EXPECT_NEAR(r.positions[v].y(), mesh.positions[v].z(), 1e-7) << v;
}

// The same cylinder lying along y (a MakeHuman scene's up, "up": "+y"), or hanging along -x:
// with the scene's up the rectangle stands upright again, its flat y the height along up.
TEST(FlattenUpright, the_scenes_up_is_pattern_up_whatever_the_mesh_axes) {
  CylinderSpec spec;
  const TriangleMesh standing = make_cylinder_cut_open(spec);
  for (const Vec3& up : {Vec3(Vec3::UnitY()), Vec3(-Vec3::UnitX())}) {
    // A rotation taking +z to `up`: (x, y, z) to (x, z, -y) for +y, to (-z, y, x) for -x.
    TriangleMesh mesh = standing;
    for (Vec3& p : mesh.positions)
      p = up.y() > 0 ? Vec3(p.x(), p.z(), -p.y()) : Vec3(-p.z(), p.y(), p.x());
    const Topology topo = build_topology(mesh);
    FlattenOptions options;
    options.up = up;
    const FlattenResult r = flatten_from_lengths(mesh, topo, edge_lengths(mesh, topo), options);
    // Every vertex's flat y is its height along up (the bottom at y = 0, as standing).
    for (int v = 0; v < mesh.vertex_count(); ++v) EXPECT_NEAR(r.positions[v].y(), up.dot(mesh.positions[v]), 1e-7) << v;
    // Left at +z, the same mesh lies sideways on the sheet: its flat y is not its height.
    const FlattenResult sideways = flatten_from_lengths(mesh, topo, edge_lengths(mesh, topo));
    double largest = 0.0;
    for (int v = 0; v < mesh.vertex_count(); ++v)
      largest = std::max(largest, std::abs(sideways.positions[v].y() - up.dot(mesh.positions[v])));
    EXPECT_GT(largest, 10.0);
  }
}

// Tutte's embedding needs a disk: a torus with one hole (one boundary loop, genus 1) lays out
// folded, and the refinement starts from that layout, not from Tutte's, and says so.
TEST(FlattenTutte, a_piece_with_a_handle_is_not_started_from_tutte) {
  const TriangleMesh mesh = testing::torus_with_a_hole(12);
  const Topology topo = build_topology(mesh);
  ASSERT_EQ(topo.boundary_loops.size(), 1u);
  ASSERT_EQ(topo.genus(), 1);
  const FlattenResult r = flatten_from_lengths(mesh, topo, edge_lengths(mesh, topo));
  EXPECT_FALSE(check_pattern(mesh, topo, r.layout.positions).valid());
  EXPECT_FALSE(r.started_from_tutte);
}

TEST(FlattenTutte, a_folded_least_squares_layout_is_replaced_by_a_valid_one) {
  // A deep cup (a hemisphere stretched to three times its height) folds the angle-based layout
  // of its 3D lengths; starting from Tutte's embedding the refinement must end unfolded.
  TriangleMesh mesh = make_hemisphere_cap({});
  for (auto& p : mesh.positions) p.z() *= 3.0;
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  const FlattenResult r = flatten_from_lengths(mesh, topo, rest);
  EXPECT_TRUE(r.validity.valid()) << r.validity.flipped_triangles << " flipped, " << r.validity.boundary_crossings;
  if (r.started_from_tutte) EXPECT_GT(r.layout.flipped_triangles + check_pattern(mesh, topo, r.layout.positions).boundary_crossings, 0);
  std::vector<Vec2> tutte(mesh.positions.size(), Vec2::Zero());
  ASSERT_EQ(tutte_layout(mesh, topo, rest, tutte), 1);
  EXPECT_EQ(check_pattern(mesh, topo, tutte).flipped_triangles, 0);
}

}  // namespace
}  // namespace pattern

namespace pattern {
namespace {

TEST(FlattenRefine, gauss_newton_from_a_perturbed_layout_recovers_developable_lengths) {
  // Start from the exact flat disk with every vertex moved by up to 1 mm (a fixed pseudo-random
  // pattern), so the refinement itself must do the work.
  CapSpec spec;
  spec.radius = 60.0;
  const TriangleMesh mesh = make_flat_disk(spec);
  const Topology topo = build_topology(mesh);
  const auto rest = edge_lengths(mesh, topo);
  std::vector<Vec2> start;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    start.emplace_back(mesh.positions[v].x() + std::sin(12.9898 * v), mesh.positions[v].y() + std::cos(78.233 * v));
  const RefineResult r = refine_layout(mesh, topo, rest, start);
  EXPECT_GT(r.length_error_before, 1e-2);
  EXPECT_LE(r.length_error_after, 1e-9);
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_LE(r.iterations, 30);
}

}  // namespace
}  // namespace pattern
