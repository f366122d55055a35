#include "pattern/mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pattern {

std::vector<double> edge_lengths(const TriangleMesh& mesh, const Topology& topo) {
  std::vector<double> lengths(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e)
    lengths[e] = (mesh.positions[topo.edges[e][0]] - mesh.positions[topo.edges[e][1]]).norm();
  return lengths;
}

double angle_from_lengths(double a, double b, double c) {
  const double cosine = (b * b + c * c - a * a) / (2.0 * b * c);
  return std::acos(std::clamp(cosine, -1.0, 1.0));
}

std::vector<std::array<double, 3>> corner_angles(const Topology& topo, const std::vector<double>& lengths) {
  std::vector<std::array<double, 3>> angles(topo.face_edges.size());
  for (size_t f = 0; f < topo.face_edges.size(); ++f) {
    const auto& fe = topo.face_edges[f];
    const double l0 = lengths[fe[0]], l1 = lengths[fe[1]], l2 = lengths[fe[2]];
    angles[f] = {angle_from_lengths(l0, l1, l2), angle_from_lengths(l1, l2, l0), angle_from_lengths(l2, l0, l1)};
  }
  return angles;
}

std::vector<double> angle_sums(const TriangleMesh& mesh, const std::vector<std::array<double, 3>>& angles) {
  std::vector<double> sums(mesh.positions.size(), 0.0);
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) sums[mesh.triangles[f][k]] += angles[f][k];
  return sums;
}

std::vector<double> face_areas(const TriangleMesh& mesh) {
  std::vector<double> areas(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3& p0 = mesh.positions[t[0]];
    areas[f] = 0.5 * (mesh.positions[t[1]] - p0).cross(mesh.positions[t[2]] - p0).norm();
  }
  return areas;
}

double total_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const double a : face_areas(mesh)) area += a;
  return area;
}

std::vector<Vec3> face_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> normals(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3& p0 = mesh.positions[t[0]];
    const Vec3 n = (mesh.positions[t[1]] - p0).cross(mesh.positions[t[2]] - p0);
    const double len = n.norm();
    normals[f] = len > 0 ? Vec3(n / len) : Vec3::Zero();
  }
  return normals;
}

std::vector<Vec3> vertex_normals(const TriangleMesh& mesh, const Topology& topo) {
  const auto fn = face_normals(mesh);
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = mesh.positions[t[k]];
      const Vec3 u = mesh.positions[t[(k + 1) % 3]] - p, w = mesh.positions[t[(k + 2) % 3]] - p;
      const double nu = u.norm(), nw = w.norm();
      if (nu == 0 || nw == 0) continue;
      const double angle = std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0));
      normals[t[k]] += angle * fn[f];
    }
  }
  for (auto& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

Box3 bounding_box(const TriangleMesh& mesh) {
  Box3 box{Vec3::Constant(std::numeric_limits<double>::infinity()),
           Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& p : mesh.positions) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

}  // namespace pattern
