// Splitting vertices along cut edges and extracting sub-meshes: the CGAL-free core of the cut
// and of splitting a remeshed assembly back into its pieces.
#include <algorithm>

#include "mesh/disjoint_sets.h"
#include "pattern/mesh/cut.h"

namespace pattern {

SplitMesh split_along_edges(const TriangleMesh& mesh, const std::vector<std::array<int, 2>>& cut_edges) {
  const int nf = mesh.face_count();
  // Every face side as (min, max, corner of its first end), sorted: equal keys are one edge.
  struct Side {
    int a, b, face, k;  // the side from corner k to corner k+1 of face
  };
  std::vector<Side> sides;
  sides.reserve(3 * nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = mesh.triangles[f][k], w = mesh.triangles[f][(k + 1) % 3];
      sides.push_back({std::min(u, w), std::max(u, w), f, k});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.face < y.face;
  });
  std::vector<std::array<int, 2>> cuts;
  cuts.reserve(cut_edges.size());
  for (const auto& e : cut_edges) cuts.push_back({std::min(e[0], e[1]), std::max(e[0], e[1])});
  std::sort(cuts.begin(), cuts.end());

  // Corners 3f + k joined across uncut edges with exactly two faces.
  DisjointSets sets(3 * nf);
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].a == sides[i].a && sides[j].b == sides[i].b) ++j;
    const bool is_cut = std::binary_search(cuts.begin(), cuts.end(), std::array<int, 2>{sides[i].a, sides[i].b});
    if (j - i == 2 && !is_cut) {
      const Side &s = sides[i], &t = sides[i + 1];
      // Corners at each end of the shared edge: side s runs corner k -> k+1 of its face.
      auto corner_at = [&](const Side& side, int vertex) {
        const int k = mesh.triangles[side.face][side.k] == vertex ? side.k : (side.k + 1) % 3;
        return 3 * side.face + k;
      };
      sets.unite(corner_at(s, s.a), corner_at(t, s.a));
      sets.unite(corner_at(s, s.b), corner_at(t, s.b));
    }
    i = j;
  }

  // Fans per vertex, ordered by (vertex, smallest corner).
  struct Fan {
    int vertex, corner;
  };
  std::vector<Fan> fans;
  for (int c = 0; c < 3 * nf; ++c)
    if (sets.find(c) == c) fans.push_back({mesh.triangles[c / 3][c % 3], c});
  std::sort(fans.begin(), fans.end(), [](const Fan& x, const Fan& y) {
    return x.vertex != y.vertex ? x.vertex < y.vertex : x.corner < y.corner;
  });
  std::vector<int> fan_vertex(3 * nf, -1);
  SplitMesh out;
  out.mesh.positions.reserve(fans.size());
  out.source_vertex.reserve(fans.size());
  for (const auto& fan : fans) {
    fan_vertex[fan.corner] = static_cast<int>(out.mesh.positions.size());
    out.mesh.positions.push_back(mesh.positions[fan.vertex]);
    out.source_vertex.push_back(fan.vertex);
  }
  out.mesh.triangles.resize(nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) out.mesh.triangles[f][k] = fan_vertex[sets.find(3 * f + k)];
  return out;
}

SplitMesh extract_faces(const TriangleMesh& mesh, const std::vector<int>& faces) {
  std::vector<int> used(mesh.vertex_count(), -1);
  for (int f : faces)
    for (int v : mesh.triangles[f]) used[v] = 1;
  SplitMesh out;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if (used[v] > 0) {
      used[v] = static_cast<int>(out.mesh.positions.size());
      out.mesh.positions.push_back(mesh.positions[v]);
      out.source_vertex.push_back(v);
    }
  out.mesh.triangles.reserve(faces.size());
  for (int f : faces) {
    const auto& t = mesh.triangles[f];
    out.mesh.triangles.push_back({used[t[0]], used[t[1]], used[t[2]]});
  }
  return out;
}

}  // namespace pattern
