// The pressure models: Laplace's law for the membrane model on every resolution, what goes
// wrong with barycentric areas, obtuse triangles, and how the paper's eq. 5 scales.
#include "pattern/solve/pressure.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pattern/mesh/generate.h"

namespace pattern {
namespace {

struct Tube {
  TriangleMesh mesh;
  Topology topo;
};
Tube tube(double radius, double edge) {
  CylinderSpec spec;
  spec.radius = radius;
  spec.height = 48;
  spec.edge_length = edge;
  spec.alternate_diagonals = true;
  Tube t{make_cylinder_tube(spec), {}};
  t.topo = build_topology(t.mesh, "tube");
  return t;
}

TEST(pressure, uniform_membrane_on_cylinder_obeys_laplace_at_every_vertex_and_resolution) {
  const double radius = 54.75, k = 10.04, eps = 0.2725;
  const double laplace = 1000.0 * k * eps / radius;  // Pa
  for (double edge : {8.0, 4.0, 2.0}) {
    const Tube t = tube(radius, edge);
    const std::vector<double> strains(t.topo.edge_count(), eps);
    const auto p = membrane_pressures(t.mesh, t.topo, strains, k);
    int checked = 0;
    for (int v = 0; v < t.mesh.vertex_count(); ++v) {
      if (t.topo.is_boundary_vertex[v]) continue;
      EXPECT_NEAR(p[v] / laplace, 1.0, 1e-12) << "vertex " << v << " at " << edge << " mm";
      ++checked;
    }
    EXPECT_GT(checked, 50);
  }
}

TEST(pressure, barycentric_areas_make_laplace_alternate_between_three_quarters_and_one_and_a_half) {
  const double radius = 54.75, k = 10.04, eps = 0.2725;
  const double laplace = 1000.0 * k * eps / radius;
  for (double edge : {8.0, 4.0, 2.0}) {
    const Tube t = tube(radius, edge);
    const std::vector<double> strains(t.topo.edge_count(), eps);
    const auto areas = barycentric_vertex_areas(t.mesh, t.topo);
    const auto p = membrane_pressures(t.mesh, t.topo, strains, k, &areas);
    int low = 0, high = 0;
    for (int v = 0; v < t.mesh.vertex_count(); ++v) {
      if (t.topo.is_boundary_vertex[v]) continue;
      const double ratio = p[v] / laplace;
      if (std::abs(ratio - 0.75) < 1e-9) ++low;
      else if (std::abs(ratio - 1.5) < 1e-9) ++high;
      else ADD_FAILURE() << "ratio " << ratio << " at vertex " << v;
    }
    EXPECT_GT(low, 0);
    EXPECT_GT(high, 0);
  }
}

TEST(pressure, mixed_voronoi_areas_sum_to_the_surface_area_with_obtuse_triangles) {
  // A flat strip of obtuse triangles: Voronoi cells would leave the triangles there.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {5, 1, 0}, {15, 1, 0}};
  m.triangles = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}};
  const Topology topo = build_topology(m, "strip");
  const PressureGeometry g = pressure_geometry(m, topo);
  double sum = 0;
  for (double a : g.vertex_areas) {
    EXPECT_GT(a, 0);
    sum += a;
  }
  EXPECT_NEAR(sum, 15.0, 1e-12);  // three triangles of base 10 and height 1
}

TEST(pressure, non_delaunay_edges_get_zero_width_never_negative) {
  // Two obtuse triangles sharing the long edge (0,1): opposite angles sum to more than pi.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {10, 0, 0}, {5, 1, 0}, {5, -1, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};
  const Topology topo = build_topology(m, "kite");
  const PressureGeometry g = pressure_geometry(m, topo);
  EXPECT_EQ(g.clamped_widths, 1);
  for (double w : g.widths) EXPECT_GE(w, 0.0);
  // The shared edge's width is exactly 0: a bar under tension there does not push.
  for (int e = 0; e < topo.edge_count(); ++e)
    if (topo.edges[e] == std::array<int, 2>{0, 1}) EXPECT_EQ(g.widths[e], 0.0);
}

TEST(pressure, paper_eq5_pressure_is_proportional_to_edge_length_at_fixed_strain) {
  // Eq. 5 divides by the mean curvature but sums dimensionless angles times (t.n) ~ l / R: at
  // a fixed strain its pressure halves when the edges halve.
  const double radius = 54.75, eps = 0.2725;
  double previous = 0;
  for (double edge : {8.0, 4.0, 2.0}) {
    const Tube t = tube(radius, edge);
    const std::vector<double> strains(t.topo.edge_count(), eps);
    const auto p = paper_pressures(t.mesh, t.topo, strains, 242.56);
    double mean = 0;
    int n = 0;
    for (int v = 0; v < t.mesh.vertex_count(); ++v)
      if (!t.topo.is_boundary_vertex[v] && p[v]) {
        mean += *p[v];
        ++n;
      }
    mean /= n;
    if (previous > 0) EXPECT_NEAR(previous / mean, 2.0, 0.1) << edge << " mm";
    previous = mean;
  }
}

TEST(pressure, paper_eq5_is_undefined_on_a_flat_disk_not_infinite) {
  CapSpec spec;
  spec.radius = 30;
  spec.edge_length = 6;
  const TriangleMesh m = make_flat_disk(spec);
  const Topology topo = build_topology(m, "disk");
  const auto p = paper_pressures(m, topo, std::vector<double>(topo.edge_count(), 0.1), 1.0);
  for (int v = 0; v < m.vertex_count(); ++v)
    if (!topo.is_boundary_vertex[v]) EXPECT_FALSE(p[v].has_value()) << "vertex " << v;
}

}  // namespace
}  // namespace pattern
