#include "pattern/mesh/triangle_mesh.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "mesh/disjoint_sets.h"
#include "pattern/error.h"

namespace pattern {
namespace {

std::string face_text(int f, const std::array<int, 3>& t) {
  return "face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) +
         ", " + std::to_string(t[2]) + ")";
}

Adjacency build_rows(int row_count, const std::vector<std::pair<int, int>>& row_item) {
  Adjacency adj;
  adj.offsets.assign(row_count + 1, 0);
  for (const auto& [row, item] : row_item) ++adj.offsets[row + 1];
  std::partial_sum(adj.offsets.begin(), adj.offsets.end(), adj.offsets.begin());
  adj.items.resize(row_item.size());
  std::vector<int> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  for (const auto& [row, item] : row_item) adj.items[fill[row]++] = item;
  for (int r = 0; r < row_count; ++r) std::sort(adj.items.begin() + adj.offsets[r], adj.items.begin() + adj.offsets[r + 1]);
  return adj;
}

}  // namespace

Topology build_topology(const TriangleMesh& mesh, const std::string& what) {
  const int nv = mesh.vertex_count();
  const int nf = mesh.face_count();
  Topology topo;

  // Directed halfedges (a -> b) of face f, keyed by the undirected edge.
  struct Half {
    int lo, hi, face, corner;
    bool forward;  // a < b in the face's own order
  };
  std::vector<Half> halves;
  halves.reserve(3 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv)
        throw Error(ErrorCode::bad_mesh,
                    what + ": " + face_text(f, t) + " refers to vertex " + std::to_string(t[k]) +
                        ", but the mesh has " + std::to_string(nv) + " vertices",
                    "the file is truncated or its indices are corrupt; re-export it");
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw Error(ErrorCode::bad_mesh, what + ": " + face_text(f, t) + " repeats a vertex",
                  "remove degenerate faces (pattern info lists them), or re-export the mesh");
    for (int k = 0; k < 3; ++k) {
      const int a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      halves.push_back({std::min(a, b), std::max(a, b), f, k, a < b});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.face < y.face;
  });

  topo.face_edges.assign(nf, {-1, -1, -1});
  for (size_t i = 0; i < halves.size();) {
    size_t j = i;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
    const int e = static_cast<int>(topo.edges.size());
    const Half& h0 = halves[i];
    if (j - i > 2)
      throw Error(ErrorCode::bad_mesh,
                  what + ": edge (" + std::to_string(h0.lo) + ", " + std::to_string(h0.hi) + ") is shared by " +
                      std::to_string(j - i) + " faces (non-manifold edge), among them " +
                      face_text(halves[i].face, mesh.triangles[halves[i].face]) + " and " +
                      face_text(halves[i + 2].face, mesh.triangles[halves[i + 2].face]),
                  "split the mesh into pieces that meet along seams, or remove the extra faces");
    if (j - i == 2 && halves[i].forward == halves[i + 1].forward)
      throw Error(ErrorCode::bad_mesh,
                  what + ": " + face_text(halves[i].face, mesh.triangles[halves[i].face]) + " and " +
                      face_text(halves[i + 1].face, mesh.triangles[halves[i + 1].face]) +
                      " traverse edge (" + std::to_string(h0.lo) + ", " + std::to_string(h0.hi) +
                      ") in the same direction (inconsistent orientation)",
                  "re-orient the faces consistently (for example with 'repair': ['orient'] in the scene)");
    topo.edges.push_back({h0.lo, h0.hi});
    topo.edge_faces.push_back({halves[i].face, j - i == 2 ? halves[i + 1].face : -1});
    topo.edge_opposite_corner.push_back({halves[i].corner, j - i == 2 ? halves[i + 1].corner : -1});
    for (size_t k = i; k < j; ++k) topo.face_edges[halves[k].face][halves[k].corner] = e;
    i = j;
  }

  const int ne = topo.edge_count();
  std::vector<std::pair<int, int>> ve, vf;
  ve.reserve(2 * static_cast<size_t>(ne));
  vf.reserve(3 * static_cast<size_t>(nf));
  for (int e = 0; e < ne; ++e) {
    ve.push_back({topo.edges[e][0], e});
    ve.push_back({topo.edges[e][1], e});
  }
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vf.push_back({mesh.triangles[f][k], f});
  topo.vertex_edges = build_rows(nv, ve);
  topo.vertex_faces = build_rows(nv, vf);

  topo.is_boundary_vertex.assign(nv, 0);
  for (int e = 0; e < ne; ++e)
    if (topo.is_boundary_edge(e)) topo.is_boundary_vertex[topo.edges[e][0]] = topo.is_boundary_vertex[topo.edges[e][1]] = 1;

  // A vertex is manifold when its faces form one fan: faces joined through the vertex's
  // interior edges are one connected set. Count fans with a union-find over the ring's faces.
  {
    DisjointSets sets(nf);
    for (int e = 0; e < ne; ++e)
      if (!topo.is_boundary_edge(e)) sets.unite(topo.edge_faces[e][0], topo.edge_faces[e][1]);
    topo.face_component.resize(nf);
    std::vector<int> label(nf, -1);
    int count = 0;
    for (int f = 0; f < nf; ++f) {
      const int r = sets.find(f);
      if (label[r] < 0) label[r] = count++;
      topo.face_component[f] = label[r];
    }
    topo.component_count = count;

    // Per-vertex fans: local union-find over the incident faces via incident interior edges.
    DisjointSets fan_sets;
    for (int v = 0; v < nv; ++v) {
      const int deg = topo.vertex_faces.size(v);
      if (deg <= 1) continue;
      const int* faces = topo.vertex_faces.begin(v);
      fan_sets.reset(deg);
      auto local = [&](int f) { return static_cast<int>(std::lower_bound(faces, faces + deg, f) - faces); };
      for (const int* pe = topo.vertex_edges.begin(v); pe != topo.vertex_edges.end(v); ++pe) {
        if (topo.is_boundary_edge(*pe)) continue;
        fan_sets.unite(local(topo.edge_faces[*pe][0]), local(topo.edge_faces[*pe][1]));
      }
      int fans = 0;
      for (int i = 0; i < deg; ++i) fans += fan_sets.find(i) == i;
      if (fans > 1)
        throw Error(ErrorCode::bad_mesh,
                    what + ": vertex " + std::to_string(v) + " is non-manifold: its " + std::to_string(deg) +
                        " faces form " + std::to_string(fans) + " separate fans (pinched vertex)",
                    "duplicate the vertex once per fan (\"repair\": [\"split_nonmanifold\"] in the scene), or fix the mesh");
    }
  }

  // Boundary loops: each boundary edge as the halfedge its face traverses, then chain them.
  std::vector<int> next_on_boundary(nv, -1);
  for (int e = 0; e < ne; ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    const int f = topo.edge_faces[e][0], k = topo.edge_opposite_corner[e][0];
    const int a = mesh.triangles[f][(k + 1) % 3], b = mesh.triangles[f][(k + 2) % 3];
    next_on_boundary[a] = b;  // manifold vertices have at most one outgoing boundary halfedge
  }
  std::vector<std::uint8_t> visited(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (next_on_boundary[v] < 0 || visited[v]) continue;
    std::vector<int> loop;
    int u = v;
    while (u >= 0 && !visited[u]) {
      visited[u] = 1;
      loop.push_back(u);
      u = next_on_boundary[u];
    }
    if (u != v)
      throw Error(ErrorCode::internal, what + ": boundary at vertex " + std::to_string(v) + " does not close",
                  "please report this mesh");
    topo.boundary_loops.push_back(std::move(loop));
  }
  return topo;
}

}  // namespace pattern
