// Pressure models: how the strains of the bars around a vertex turn into the normal pressure
// the fabric exerts on the body there.
//
// `membrane` (the default): bar e carries the force  k * w_e * eps_e  (k the membrane stiffness
// in N/m, w_e the bar's share of membrane width), and the pressure is the inward normal
// component of the net bar force divided by the vertex's area. With w_e the cotan dual edge
// length (cot a + cot b) / 2 * l_e and the mixed Voronoi area (Meyer et al. 2003), a uniformly
// stretched membrane gives exactly the discrete mean-curvature normal, hence Laplace's law
// p = 2 H T (p = T / R on a cylinder) on every triangulation without obtuse triangles.
//
// `paper`: eq. 5 of Wang et al., p = s / (2 pi kappa_H) sum_e (-t_e . n_v) theta_e eps_e.
#pragma once

#include <optional>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// Per-piece geometry both models need, from the 3D mesh.
struct PressureGeometry {
  // #E cotan dual widths (cot a + cot b) / 2 * l_e, mm. An edge whose opposite angles sum to
  // more than pi (a non-Delaunay edge: obtuse corners) would get a negative width, i.e. a bar
  // that pushes; its width is clamped to 0 and counted in `clamped_widths`.
  std::vector<double> widths;
  int clamped_widths = 0;
  // #V mixed Voronoi areas (Meyer et al.): the Voronoi cell in non-obtuse triangles, half the
  // triangle at an obtuse corner, a quarter at the other two corners. mm^2. They sum to the area.
  std::vector<double> vertex_areas;
  // #V  sum_j (cot a + cot b) / 2 (x_i - x_j)  over the ring (unclamped weights), mm. On a
  // closed ring it equals  2 kappa_H A_i n_i  (kappa_H the mean curvature, 1/mm); on a boundary
  // vertex the ring is open and it is not a curvature.
  std::vector<Vec3> curvature_vectors;
  std::vector<Vec3> normals;  // #V angle-weighted unit vertex normals
  // #V x (ring) data for eq. 5 is computed on demand from corner angles (see paper_theta).
};

PressureGeometry pressure_geometry(const TriangleMesh& mesh, const Topology& topo);

// #V barycentric vertex areas (a third of each incident triangle), for comparison only:
// with them a uniform membrane on a cylinder with alternating diagonals does NOT obey Laplace.
std::vector<double> barycentric_vertex_areas(const TriangleMesh& mesh, const Topology& topo);

// theta_e at end v of edge e for eq. 5: the mean of the corner angles at v of the (one or two)
// faces incident to e; a boundary edge has one face, and theta_e is half its corner angle, so
// that the theta_e around v sum to v's angle sum.
double paper_theta(const TriangleMesh& mesh, const Topology& topo, int edge, int vertex);

// #V membrane pressures (Pa) of a single piece whose bars have strains `strains` (#E) and
// stiffness `stiffness` (N/m): p_v = -n_v . sum_e k w_e eps_e t_e / A_v, with `areas` the #V
// vertex areas to divide by (mixed Voronoi unless given).
std::vector<double> membrane_pressures(const TriangleMesh& mesh, const Topology& topo,
                                       const std::vector<double>& strains, double stiffness,
                                       const std::vector<double>* areas = nullptr);
// The same with the piece's geometry already at hand (pressure_geometry(mesh, topo)).
std::vector<double> membrane_pressures(const TriangleMesh& mesh, const Topology& topo, const PressureGeometry& geometry,
                                       const std::vector<double>& strains, double stiffness,
                                       const std::vector<double>* areas = nullptr);

// #V pressures (Pa) of eq. 5 with coefficient s, kappa_H = curvature_vectors . n / (2 A).
// nullopt at a vertex whose |kappa_H| * (mean edge length) < 1e-9: eq. 5 is undefined there.
std::vector<std::optional<double>> paper_pressures(const TriangleMesh& mesh, const Topology& topo,
                                                   const std::vector<double>& strains, double s);
std::vector<std::optional<double>> paper_pressures(const TriangleMesh& mesh, const Topology& topo,
                                                   const PressureGeometry& geometry,
                                                   const std::vector<double>& strains, double s);

// Relative mean curvature below which eq. 5 is declared undefined (|kappa_H| * mean edge < this).
inline constexpr double paper_flat_curvature_threshold = 1e-9;

}  // namespace pattern
