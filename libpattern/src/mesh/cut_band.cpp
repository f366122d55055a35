// Free openings sewn to elastic bands: found by a point, taken whole across the pieces they
// run through, tagged sewn.
#include <algorithm>
#include <limits>

#include "mesh/disjoint_sets.h"
#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/mesh/cut.h"

namespace pattern {
namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double ll = ab.squaredNorm();
  const double t = ll > 0 ? std::clamp((p - a).dot(ab) / ll, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

std::vector<BandRun> sew_openings_to_bands(Garment& garment, const std::vector<BandRequest>& requests) {
  std::vector<BandRun> runs;
  if (requests.empty()) return runs;
  const int np = static_cast<int>(garment.pieces.size());

  // One node per vertex, except that the members of a sewn node share one: an opening goes on
  // across a seam's end into the next piece.
  std::vector<std::vector<int>> node_of(np);
  int nodes = 0;
  for (const auto& group : garment.sewn_nodes) {
    for (const VertexRef& r : group) {
      if (node_of[r.piece].empty()) node_of[r.piece].assign(garment.pieces[r.piece].mesh.vertex_count(), -1);
      node_of[r.piece][r.vertex] = nodes;
    }
    ++nodes;
  }
  for (int p = 0; p < np; ++p) {
    if (node_of[p].empty()) node_of[p].assign(garment.pieces[p].mesh.vertex_count(), -1);
    for (int& n : node_of[p])
      if (n < 0) n = nodes++;
  }

  // Free edges, joined into openings where they share a node.
  std::vector<VertexRef> free_edges;
  for (int p = 0; p < np; ++p) {
    const Piece& piece = garment.pieces[p];
    for (int e = 0; e < piece.topology.edge_count(); ++e)
      if (piece.edge_kind[e] == EdgeKind::free) free_edges.push_back({p, e});
  }
  DisjointSets sets(static_cast<int>(free_edges.size()));
  std::vector<int> first_edge_at(nodes, -1);
  for (int i = 0; i < static_cast<int>(free_edges.size()); ++i) {
    const Piece& piece = garment.pieces[free_edges[i].piece];
    for (int v : piece.topology.edges[free_edges[i].vertex]) {
      int& first = first_edge_at[node_of[free_edges[i].piece][v]];
      if (first < 0) {
        first = i;
        continue;
      }
      sets.unite(first, i);
    }
  }

  std::vector<int> taken_by(free_edges.size(), -1);  // by opening root: the request that took it
  for (size_t r = 0; r < requests.size(); ++r) {
    const BandRequest& request = requests[r];
    if (!request.point.allFinite())
      throw Error(ErrorCode::bad_scene, "band '" + request.name + "': its point is not finite", "give numbers");
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(free_edges.size()); ++i) {
      const Piece& piece = garment.pieces[free_edges[i].piece];
      const auto& edge = piece.topology.edges[free_edges[i].vertex];
      const double d = distance_to_segment(request.point, piece.mesh.positions[edge[0]], piece.mesh.positions[edge[1]]);
      if (d < best_d) best_d = d, best = i;  // strict: the first of equals, so the choice is deterministic
    }
    if (best < 0)
      throw Error(ErrorCode::bad_scene,
                  "band '" + request.name + "' at " + format_point(request.point) +
                      ": there is no free opening to sew it to (every boundary edge is sewn)",
                  "a band goes on an opening that no seam closes (a cuff, a waist); drop the band or the seam");
    const int opening = sets.find(best);
    if (taken_by[opening] >= 0)
      throw Error(ErrorCode::bad_scene,
                  "bands '" + requests[taken_by[opening]].name + "' and '" + request.name +
                      "' name the same opening: the free boundary nearest " + format_point(request.point) + " is " +
                      format_mm(best_d) + " away and already has a band",
                  "give each band a point near its own opening (on the opening's edge is safest)");
    taken_by[opening] = static_cast<int>(r);
    BandRun run;
    run.name = request.name;
    run.distance = best_d;
    for (int i = 0; i < static_cast<int>(free_edges.size()); ++i) {
      if (sets.find(i) != opening) continue;
      Piece& piece = garment.pieces[free_edges[i].piece];
      const int e = free_edges[i].vertex;
      piece.edge_kind[e] = EdgeKind::sewn;
      piece.edge_seam[e] = -1;
      const auto& edge = piece.topology.edges[e];
      run.length += (piece.mesh.positions[edge[0]] - piece.mesh.positions[edge[1]]).norm();
      run.edges.push_back(free_edges[i]);
      if (run.pieces.empty() || run.pieces.back() != free_edges[i].piece) run.pieces.push_back(free_edges[i].piece);
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace pattern
