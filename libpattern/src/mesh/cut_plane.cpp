// Clipping a mesh by a plane, exactly along the plane, and the point-triangle distance the cut
// uses to snap seam points onto the surface.
#include <algorithm>
#include <map>

#include "pattern/error.h"
#include "pattern/mesh/cut.h"

namespace pattern {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions of the vertices, edges, face.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0)) return a;  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

TriangleMesh clip_by_plane(const TriangleMesh& mesh, const CutPlane& plane, double snap) {
  const double norm = plane.normal.norm();
  if (!(norm > 0) || !plane.normal.allFinite() || !plane.point.allFinite())
    throw Error(ErrorCode::bad_scene, "cut plane has a zero or non-finite normal",
                "give each plane a point and a non-zero normal pointing into the part to keep");
  const Vec3 n = plane.normal / norm;
  TriangleMesh out;
  out.positions = mesh.positions;
  std::vector<double> d(mesh.vertex_count());
  std::vector<int> sign(mesh.vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    d[v] = (mesh.positions[v] - plane.point).dot(n);
    if (std::abs(d[v]) <= snap) {
      out.positions[v] -= d[v] * n;
      d[v] = 0.0;
    }
    sign[v] = d[v] > 0 ? 1 : (d[v] < 0 ? -1 : 0);
  }
  std::map<std::pair<int, int>, int> crossing;  // edge (min, max) -> new vertex
  auto cross = [&](int u, int w) {
    const std::pair<int, int> key{std::min(u, w), std::max(u, w)};
    auto it = crossing.find(key);
    if (it != crossing.end()) return it->second;
    const int a = key.first, b = key.second;
    const double t = d[a] / (d[a] - d[b]);
    const int id = out.vertex_count();
    out.positions.push_back(mesh.positions[a] + t * (mesh.positions[b] - mesh.positions[a]));
    crossing.emplace(key, id);
    return id;
  };
  for (const auto& t : mesh.triangles) {
    int plus = 0, minus = 0;
    for (int v : t) {
      plus += sign[v] > 0;
      minus += sign[v] < 0;
    }
    if (plus == 0) continue;
    if (minus == 0) {
      out.triangles.push_back(t);
      continue;
    }
    std::vector<int> poly;
    for (int k = 0; k < 3; ++k) {
      const int c = t[k], nx = t[(k + 1) % 3];
      if (sign[c] >= 0) poly.push_back(c);
      if (sign[c] * sign[nx] < 0) poly.push_back(cross(c, nx));
    }
    if (poly.size() == 3) {
      out.triangles.push_back({poly[0], poly[1], poly[2]});
    } else if (poly.size() == 4) {
      const auto& P = out.positions;
      if ((P[poly[0]] - P[poly[2]]).squaredNorm() <= (P[poly[1]] - P[poly[3]]).squaredNorm()) {
        out.triangles.push_back({poly[0], poly[1], poly[2]});
        out.triangles.push_back({poly[0], poly[2], poly[3]});
      } else {
        out.triangles.push_back({poly[1], poly[2], poly[3]});
        out.triangles.push_back({poly[1], poly[3], poly[0]});
      }
    }
  }
  std::vector<int> all(out.triangles.size());
  for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
  return extract_faces(out, all).mesh;
}

}  // namespace pattern
