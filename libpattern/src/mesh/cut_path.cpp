// Shortest paths along mesh edges, for snapping seam curves to the mesh.
#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

#include "pattern/mesh/cut.h"

namespace pattern {

std::vector<int> shortest_edge_path(const TriangleMesh& mesh, const Topology& topo, int from, int to) {
  const int nv = mesh.vertex_count();
  if (from < 0 || to < 0 || from >= nv || to >= nv) return {};
  if (from == to) return {from};
  std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
  std::vector<int> previous(nv, -1);
  using Item = std::pair<double, int>;  // ties broken by vertex id: deterministic
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[from] = 0.0;
  queue.push({0.0, from});
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > dist[u]) continue;
    if (u == to) break;
    for (const int* pe = topo.vertex_edges.begin(u); pe != topo.vertex_edges.end(u); ++pe) {
      const int w = topo.other_vertex(*pe, u);
      const double dw = du + (mesh.positions[w] - mesh.positions[u]).norm();
      if (dw < dist[w]) {
        dist[w] = dw;
        previous[w] = u;
        queue.push({dw, w});
      }
    }
  }
  if (previous[to] < 0) return {};
  std::vector<int> path;
  for (int v = to; v != -1; v = previous[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace pattern
