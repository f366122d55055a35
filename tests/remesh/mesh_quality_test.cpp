#include "pattern/mesh/mesh_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pattern/mesh/generate.h"

namespace pattern {
namespace {

TEST(mesh_quality, aspect_ratio_is_one_for_equilateral_and_known_for_right_isosceles) {
  EXPECT_NEAR(triangle_aspect_ratio(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0)), 1.0, 1e-12);
  // l_max (a + b + c) / (4 sqrt(3) A) = sqrt(2) (2 + sqrt(2)) / (2 sqrt(3))
  EXPECT_NEAR(triangle_aspect_ratio(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)),
              std::sqrt(2.0) * (2 + std::sqrt(2.0)) / (2 * std::sqrt(3.0)), 1e-12);
  EXPECT_GT(triangle_aspect_ratio(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)), 1e6);  // degenerate: finite, huge
}

TEST(mesh_quality, right_isosceles_grid_has_45_degree_minimum_and_a_full_histogram) {
  // A flat grid of squares split into right isosceles triangles.
  TriangleMesh grid;
  const int n = 6;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) grid.positions.push_back(Vec3(i * 5.0, j * 5.0, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      grid.triangles.push_back({a, b, d});
      grid.triangles.push_back({a, d, c});
    }
  const Topology topo = build_topology(grid);
  const MeshQuality q = measure_quality(grid, topo);
  EXPECT_EQ(q.faces, 2 * n * n);
  EXPECT_NEAR(q.min_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(q.mean_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(q.max_angle_deg, 90.0, 1e-9);
  EXPECT_EQ(std::accumulate(q.aspect_counts.begin(), q.aspect_counts.end(), 0), q.faces);
  EXPECT_EQ(q.aspect_counts[3], q.faces);  // 1.394 lies in [1.3, 1.5)
  EXPECT_DOUBLE_EQ(q.fraction_within_aspect, 1.0);
  EXPECT_NEAR(q.edge_min, 5.0, 1e-12);
  EXPECT_NEAR(q.edge_max, 5.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(q.edge_spread, std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(q.meets_target);
  // A stricter target fails.
  EXPECT_FALSE(measure_quality(grid, topo, {.min_angle_deg = 50}).meets_target);
  EXPECT_FALSE(measure_quality(grid, topo, {.max_aspect_ratio = 1.2}).meets_target);
}

}  // namespace
}  // namespace pattern
