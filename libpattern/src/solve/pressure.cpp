#include "pattern/solve/pressure.h"

#include <algorithm>
#include <cmath>

#include "pattern/mesh/geometry.h"

namespace pattern {
namespace {

double cotangent(const Vec3& u, const Vec3& w) {
  const double s = u.cross(w).norm();
  return s > 0 ? u.dot(w) / s : 0.0;
}

}  // namespace

PressureGeometry pressure_geometry(const TriangleMesh& mesh, const Topology& topo) {
  PressureGeometry g;
  const int nv = mesh.vertex_count();
  const int ne = topo.edge_count();
  std::vector<double> cot_sum(ne, 0.0);
  g.vertex_areas.assign(nv, 0.0);
  g.curvature_vectors.assign(nv, Vec3::Zero());
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    double cot[3];
    for (int k = 0; k < 3; ++k) cot[k] = cotangent(p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
    for (int k = 0; k < 3; ++k) cot_sum[topo.face_edges[f][k]] += cot[k];
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    int obtuse = -1;
    for (int k = 0; k < 3; ++k)
      if ((p[(k + 1) % 3] - p[k]).dot(p[(k + 2) % 3] - p[k]) < 0) obtuse = k;
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;  // edge (i, j) opposite corner k
      // Curvature vector: edge (i,j) with weight cot[k]/2 contributes to both ends.
      g.curvature_vectors[t[i]] += 0.5 * cot[k] * (p[i] - p[j]);
      g.curvature_vectors[t[j]] += 0.5 * cot[k] * (p[j] - p[i]);
      if (obtuse < 0) {
        // Voronoi region: the part of the triangle closer to a vertex, 1/8 |e|^2 cot opposite.
        const double contribution = (p[i] - p[j]).squaredNorm() * cot[k] / 8.0;
        g.vertex_areas[t[i]] += contribution;
        g.vertex_areas[t[j]] += contribution;
      }
    }
    if (obtuse >= 0)
      for (int k = 0; k < 3; ++k) g.vertex_areas[t[k]] += k == obtuse ? area / 2 : area / 4;
  }
  g.widths.assign(ne, 0.0);
  for (int e = 0; e < ne; ++e) {
    const double l = (mesh.positions[topo.edges[e][0]] - mesh.positions[topo.edges[e][1]]).norm();
    double c = cot_sum[e];
    if (c < 0) {
      // A bar with negative width would push: clamp (the edge is not Delaunay).
      if (c < -1e-12) ++g.clamped_widths;
      c = 0;
    }
    g.widths[e] = 0.5 * c * l;
  }
  g.normals = vertex_normals(mesh, topo);
  return g;
}

std::vector<double> barycentric_vertex_areas(const TriangleMesh& mesh, const Topology& topo) {
  std::vector<double> areas(mesh.vertex_count(), 0.0);
  const auto fa = face_areas(mesh);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) areas[mesh.triangles[f][k]] += fa[f] / 3.0;
  return areas;
}

double paper_theta(const TriangleMesh& mesh, const Topology& topo, int edge, int vertex) {
  double sum = 0;
  for (int s = 0; s < 2; ++s) {
    const int f = topo.edge_faces[edge][s];
    if (f < 0) continue;
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] == vertex) {
        const Vec3 u = mesh.positions[t[(k + 1) % 3]] - mesh.positions[vertex];
        const Vec3 w = mesh.positions[t[(k + 2) % 3]] - mesh.positions[vertex];
        sum += std::atan2(u.cross(w).norm(), u.dot(w));
      }
  }
  return 0.5 * sum;
}

std::vector<double> membrane_pressures(const TriangleMesh& mesh, const Topology& topo,
                                       const std::vector<double>& strains, double stiffness,
                                       const std::vector<double>* areas) {
  return membrane_pressures(mesh, topo, pressure_geometry(mesh, topo), strains, stiffness, areas);
}

std::vector<double> membrane_pressures(const TriangleMesh& mesh, const Topology& topo, const PressureGeometry& g,
                                       const std::vector<double>& strains, double stiffness,
                                       const std::vector<double>* areas) {
  const std::vector<double>& a = areas ? *areas : g.vertex_areas;
  std::vector<Vec3> force(mesh.vertex_count(), Vec3::Zero());
  for (int e = 0; e < topo.edge_count(); ++e) {
    const int u = topo.edges[e][0], v = topo.edges[e][1];
    const Vec3 d = mesh.positions[v] - mesh.positions[u];
    const double l = d.norm();
    if (l == 0) continue;
    // N/m * mm = mN; force on u points towards v.
    const Vec3 f = stiffness * g.widths[e] * strains[e] * (d / l);
    force[u] += f;
    force[v] -= f;
  }
  std::vector<double> p(mesh.vertex_count(), 0.0);
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if (a[v] > 0) p[v] = -1000.0 * g.normals[v].dot(force[v]) / a[v];  // mN / mm^2 = 1000 Pa
  return p;
}

std::vector<std::optional<double>> paper_pressures(const TriangleMesh& mesh, const Topology& topo,
                                                   const std::vector<double>& strains, double s) {
  return paper_pressures(mesh, topo, pressure_geometry(mesh, topo), strains, s);
}

std::vector<std::optional<double>> paper_pressures(const TriangleMesh& mesh, const Topology& topo,
                                                   const PressureGeometry& g,
                                                   const std::vector<double>& strains, double s) {
  const auto lengths = edge_lengths(mesh, topo);
  double mean_edge = 0;
  for (double l : lengths) mean_edge += l;
  mean_edge /= std::max<size_t>(1, lengths.size());
  std::vector<std::optional<double>> p(mesh.vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    if (!(g.vertex_areas[v] > 0)) continue;
    const double kappa = g.curvature_vectors[v].dot(g.normals[v]) / (2.0 * g.vertex_areas[v]);
    if (!(std::abs(kappa) * mean_edge >= paper_flat_curvature_threshold)) continue;
    double sum = 0;
    for (const int* it = topo.vertex_edges.begin(v); it != topo.vertex_edges.end(v); ++it) {
      const int e = *it;
      const int w = topo.other_vertex(e, v);
      const Vec3 t = (mesh.positions[w] - mesh.positions[v]).normalized();
      sum += -t.dot(g.normals[v]) * paper_theta(mesh, topo, e, v) * strains[e];
    }
    p[v] = s / (2.0 * M_PI * kappa) * sum;
  }
  return p;
}

}  // namespace pattern
