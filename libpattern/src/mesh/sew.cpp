#include "pattern/mesh/sew.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "mesh/disjoint_sets.h"

namespace pattern {
namespace {

struct Node {
  VertexRef ref;
  Vec3 position;
};

int boundary_edge_between(const Topology& topo, int a, int b) {
  const int e = topo.edge_between(a, b);  // a manifold mesh has at most one
  return e >= 0 && topo.is_boundary_edge(e) ? e : -1;
}

}  // namespace

SewResult sew_coincident_boundaries(Garment& garment, const SewOptions& options) {
  SewResult result;
  garment.seams.clear();
  garment.sewn_nodes.clear();
  for (auto& piece : garment.pieces) piece.reset_edge_kinds();

  auto pair_allowed = [&](int p, int q) -> const SewPair* {
    static const SewPair any{};
    if (options.pairs.empty()) return &any;
    for (const auto& pair : options.pairs)
      if ((pair.piece_a == p && pair.piece_b == q) || (pair.piece_a == q && pair.piece_b == p)) return &pair;
    return nullptr;
  };

  // 1. Boundary vertices of all pieces, grouped by coincidence (sweep along x, deterministic).
  std::vector<Node> nodes;
  std::vector<std::vector<int>> node_of(garment.pieces.size());
  for (int p = 0; p < static_cast<int>(garment.pieces.size()); ++p) {
    const auto& piece = garment.pieces[p];
    node_of[p].assign(piece.mesh.vertex_count(), -1);
    for (int v = 0; v < piece.mesh.vertex_count(); ++v)
      if (piece.topology.is_boundary_vertex[v]) {
        node_of[p][v] = static_cast<int>(nodes.size());
        nodes.push_back({{p, v}, piece.mesh.positions[v]});
      }
  }
  std::vector<int> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    if (nodes[i].position.x() != nodes[j].position.x()) return nodes[i].position.x() < nodes[j].position.x();
    return nodes[i].ref < nodes[j].ref;
  });
  DisjointSets sets(static_cast<int>(nodes.size()));
  const double tol2 = options.tolerance * options.tolerance;
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size(); ++j) {
      const Node &a = nodes[order[i]], &b = nodes[order[j]];
      if (b.position.x() - a.position.x() > options.tolerance) break;
      if ((a.position - b.position).squaredNorm() > tol2) continue;
      if (!pair_allowed(a.ref.piece, b.ref.piece)) continue;
      sets.unite(order[i], order[j]);
    }
  std::vector<int> group(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) group[i] = sets.find(static_cast<int>(i));

  // 2. Boundary edges keyed by their ends' groups; a key held by two or more edges is sewn.
  struct EdgeRef {
    int piece, edge;
  };
  std::map<std::pair<int, int>, std::vector<EdgeRef>> by_groups;
  for (int p = 0; p < static_cast<int>(garment.pieces.size()); ++p) {
    const auto& topo = garment.pieces[p].topology;
    for (int e = 0; e < topo.edge_count(); ++e) {
      if (!topo.is_boundary_edge(e)) continue;
      const int ga = group[node_of[p][topo.edges[e][0]]], gb = group[node_of[p][topo.edges[e][1]]];
      if (ga == gb) continue;  // both ends in one node: a degenerate seam edge
      by_groups[{std::min(ga, gb), std::max(ga, gb)}].push_back({p, e});
    }
  }
  // partner[p][e] = the edge sewn to boundary edge e of piece p, or {-1, -1}.
  std::vector<std::vector<EdgeRef>> partner(garment.pieces.size());
  for (size_t p = 0; p < garment.pieces.size(); ++p)
    partner[p].assign(garment.pieces[p].topology.edge_count(), {-1, -1});
  for (const auto& [key, edges] : by_groups) {
    if (edges.size() < 2) continue;
    if (edges.size() > 2)
      result.warnings.push_back(std::to_string(edges.size()) + " boundary edges coincide at " + garment.pieces[edges[0].piece].name +
                                " edge " + std::to_string(edges[0].edge) + "; only the first two are sewn");
    partner[edges[0].piece][edges[0].edge] = edges[1];
    partner[edges[1].piece][edges[1].edge] = edges[0];
  }

  // 3. Seams: maximal runs along each boundary loop of edges sewn to one partner piece.
  std::map<std::pair<int, int>, int> seams_per_pair;
  for (int p = 0; p < static_cast<int>(garment.pieces.size()); ++p) {
    auto& piece = garment.pieces[p];
    for (const auto& loop : piece.topology.boundary_loops) {
      const int n = static_cast<int>(loop.size());
      std::vector<int> loop_edges(n);
      for (int i = 0; i < n; ++i) loop_edges[i] = boundary_edge_between(piece.topology, loop[i], loop[(i + 1) % n]);
      auto partner_piece = [&](int i) { return partner[p][loop_edges[i]].piece; };
      // Start where the partner changes, so no run wraps around the loop's start.
      int start = 0;
      for (int i = 0; i < n; ++i)
        if (partner_piece(i) != partner_piece((i + n - 1) % n)) {
          start = i;
          break;
        }
      for (int k = 0; k < n;) {
        const int i0 = (start + k) % n;
        const int q = partner_piece(i0);
        int len = 1;
        while (k + len < n && partner_piece((start + k + len) % n) == q) ++len;
        const bool seen = q >= 0 && garment.pieces[p].edge_kind[loop_edges[i0]] == EdgeKind::sewn;
        if (q >= 0 && !seen) {
          Seam seam;
          seam.side_a.piece = p;
          seam.side_b.piece = q;
          for (int t = 0; t < len; ++t) {
            const int i = (start + k + t) % n;
            seam.side_a.edges.push_back(loop_edges[i]);
            seam.side_b.edges.push_back(partner[p][loop_edges[i]].edge);
            seam.side_a.vertices.push_back(loop[i]);
          }
          if (len < n) seam.side_a.vertices.push_back(loop[(start + k + len) % n]);
          const auto& partner_topo = garment.pieces[q].topology;
          for (size_t t = 0; t < seam.side_a.vertices.size(); ++t) {
            const int g = group[node_of[p][seam.side_a.vertices[t]]];
            const int f = seam.side_b.edges[std::min(t, seam.side_b.edges.size() - 1)];
            const int c = partner_topo.edges[f][0], d = partner_topo.edges[f][1];
            seam.side_b.vertices.push_back(group[node_of[q][c]] == g ? c : d);
          }
          const SewPair* pair = pair_allowed(p, q);
          const auto key = std::make_pair(std::min(p, q), std::max(p, q));
          const int index = ++seams_per_pair[key];
          std::string base = pair && !pair->name.empty() ? pair->name
                                                         : garment.pieces[key.first].name + "+" + garment.pieces[key.second].name;
          seam.name = base + "/" + std::to_string(index);
          const int seam_id = static_cast<int>(garment.seams.size());
          for (int e : seam.side_a.edges) {
            garment.pieces[p].edge_kind[e] = EdgeKind::sewn;
            garment.pieces[p].edge_seam[e] = seam_id;
          }
          for (int e : seam.side_b.edges) {
            garment.pieces[q].edge_kind[e] = EdgeKind::sewn;
            garment.pieces[q].edge_seam[e] = seam_id;
          }
          garment.seams.push_back(std::move(seam));
        }
        k += len;
      }
    }
  }
  // A pair with a single seam keeps the plain name.
  for (auto& seam : garment.seams) {
    const auto key = std::make_pair(std::min(seam.side_a.piece, seam.side_b.piece), std::max(seam.side_a.piece, seam.side_b.piece));
    if (seams_per_pair[key] == 1) seam.name = seam.name.substr(0, seam.name.rfind('/'));
  }

  // 4. Sewn nodes: groups of coincident vertices touched by a sewn edge.
  std::map<int, std::vector<VertexRef>> members;
  for (int p = 0; p < static_cast<int>(garment.pieces.size()); ++p) {
    const auto& piece = garment.pieces[p];
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      if (piece.edge_kind[e] != EdgeKind::sewn) continue;
      result.sewn_edges++;
      for (int v : piece.topology.edges[e]) members[group[node_of[p][v]]].push_back({p, v});
    }
  }
  for (auto& [g, refs] : members) {
    std::sort(refs.begin(), refs.end());
    refs.erase(std::unique(refs.begin(), refs.end()), refs.end());
    if (refs.size() >= 2) garment.sewn_nodes.push_back(refs);
  }
  std::sort(garment.sewn_nodes.begin(), garment.sewn_nodes.end());
  result.sewn_nodes = static_cast<int>(garment.sewn_nodes.size());
  result.seams = static_cast<int>(garment.seams.size());
  return result;
}

}  // namespace pattern
