#include "pattern/flatten/overlap_cut.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <utility>

#include "pattern/error.h"
#include "pattern/flatten/layout_from_lengths.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/mesh/split_piece.h"

namespace pattern {
namespace {

// The interior edges a shortest path of faces from `from` to `to` crosses (breadth first over
// interior edges, neighbours in face-edge order, so the path is the same every run).
std::vector<int> dual_path_edges(const Topology& topo, int from, int to) {
  const int faces = static_cast<int>(topo.face_edges.size());
  std::vector<int> via(faces, -1);  // the edge a face was reached across
  std::vector<char> seen(faces, 0);
  std::queue<int> queue;
  queue.push(from);
  seen[from] = 1;
  while (!queue.empty() && !seen[to]) {
    const int f = queue.front();
    queue.pop();
    for (const int e : topo.face_edges[f]) {
      if (topo.is_boundary_edge(e)) continue;
      const int g = topo.edge_faces[e][0] == f ? topo.edge_faces[e][1] : topo.edge_faces[e][0];
      if (seen[g]) continue;
      seen[g] = 1;
      via[g] = e;
      queue.push(g);
    }
  }
  std::vector<int> crossed;
  if (!seen[to]) return crossed;
  for (int f = to; f != from;) {
    const int e = via[f];
    crossed.push_back(e);
    f = topo.edge_faces[e][0] == f ? topo.edge_faces[e][1] : topo.edge_faces[e][0];
  }
  return crossed;
}

// The shortest path along interior edges from a boundary vertex to another that crosses every
// dual path of `flips` an odd number of times: such a path separates each overlap's two faces
// (a path from boundary to boundary cuts a disk in two, and a face path from one side to the
// other crosses it an odd number of times). Dijkstra over (vertex, parity of each dual path).
std::vector<int> separating_path(const TriangleMesh& mesh, const Topology& topo, const std::vector<std::uint32_t>& flips,
                                 std::uint32_t all) {
  const int nv = static_cast<int>(mesh.positions.size());
  const std::uint32_t states = all + 1;
  const auto id = [&](int v, std::uint32_t mask) { return static_cast<size_t>(v) * states + mask; };
  std::vector<double> dist(static_cast<size_t>(nv) * states, std::numeric_limits<double>::infinity());
  std::vector<long long> from(dist.size(), -1);
  std::vector<int> source(dist.size(), -1);
  using Entry = std::pair<double, size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (int v = 0; v < nv; ++v)
    if (topo.is_boundary_vertex[v]) {
      dist[id(v, 0)] = 0;
      source[id(v, 0)] = v;
      queue.push({0.0, id(v, 0)});
    }
  while (!queue.empty()) {
    const auto [d, node] = queue.top();
    queue.pop();
    if (d > dist[node]) continue;
    const int v = static_cast<int>(node / states);
    const std::uint32_t mask = static_cast<std::uint32_t>(node % states);
    if (from[node] >= 0 && topo.is_boundary_vertex[v]) {  // reached, not a source
      if (mask == all && source[node] != v) {
        std::vector<int> path;
        for (long long n = static_cast<long long>(node); n >= 0; n = from[static_cast<size_t>(n)])
          path.push_back(static_cast<int>(static_cast<size_t>(n) / states));
        std::reverse(path.begin(), path.end());
        return path;
      }
      continue;  // a cut ends where it meets the boundary
    }
    for (const int* e = topo.vertex_edges.begin(v); e != topo.vertex_edges.end(v); ++e) {
      if (topo.is_boundary_edge(*e)) continue;
      const int w = topo.other_vertex(*e, v);
      const size_t next = id(w, mask ^ flips[*e]);
      const double nd = d + (mesh.positions[v] - mesh.positions[w]).norm();
      if (nd < dist[next]) {
        dist[next] = nd;
        from[next] = static_cast<long long>(node);
        source[next] = source[node];
        queue.push({nd, next});
      }
    }
  }
  return {};
}

// Splits the piece along `path` and lays out each part from the same lengths.
bool parts_lay_out_validly(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                           const std::vector<int>& path) {
  const std::vector<MeshPart> parts = cut_along_path(mesh, topo, path, "the cut piece");
  if (parts.size() != 2) return false;
  for (const MeshPart& part : parts) {
    std::vector<double> lengths;
    for (const int e : part.source_edge) lengths.push_back(rest_lengths[e]);
    try {
      const LayoutResult layout = layout_from_lengths(part.mesh, part.topology, lengths);
      if (layout.length_error > 1e-9 || !check_pattern(part.mesh, part.topology, layout.positions).valid()) return false;
    } catch (const Error&) {
      return false;  // a part the least squares cannot lay out is not a valid part
    }
  }
  return true;
}

double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Whether the interiors of flat triangles t and u (counter-clockwise) meet: an edge of one
// crosses an edge of the other properly, or a corner of one lies strictly inside the other.
bool interiors_meet(const std::vector<Vec2>& flat, const std::array<int, 3>& t, const std::array<int, 3>& u) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec2 &a = flat[t[i]], &b = flat[t[(i + 1) % 3]], &c = flat[u[j]], &d = flat[u[(j + 1) % 3]];
      const double o1 = cross(a, b, c), o2 = cross(a, b, d), o3 = cross(c, d, a), o4 = cross(c, d, b);
      if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
    }
  const auto inside = [&](const std::array<int, 3>& tri, const Vec2& p) {
    return cross(flat[tri[0]], flat[tri[1]], p) > 0 && cross(flat[tri[1]], flat[tri[2]], p) > 0 &&
           cross(flat[tri[2]], flat[tri[0]], p) > 0;
  };
  for (int i = 0; i < 3; ++i)
    if (inside(u, flat[t[i]]) || inside(t, flat[u[i]])) return true;
  return false;
}

// Pairs of faces (f < g, sharing no vertex) that lie on each other in `flat`, in (f, g) order:
// the two sheets of every place where the layout covers the plane twice. Faces are bucketed by
// their boxes on a grid of the median box size, so only near pairs are tested.
std::vector<std::pair<int, int>> overlapping_faces(const TriangleMesh& mesh, const std::vector<Vec2>& flat) {
  const int nf = static_cast<int>(mesh.triangles.size());
  std::vector<Eigen::AlignedBox2d> boxes(nf);
  std::vector<double> sizes(nf);
  for (int f = 0; f < nf; ++f) {
    for (const int v : mesh.triangles[f]) boxes[f].extend(flat[v]);
    sizes[f] = boxes[f].sizes().maxCoeff();
  }
  if (nf == 0) return {};
  // Cells of the median face's size; a face wider than 8 cells (a spike of a bad layout) is
  // tested against every face instead, so that it cannot put every face in one cell (the mean
  // size let one vertex at 1e6 mm put 115k faces in a few cells: 36 s, a reviewer measured).
  std::vector<double> sorted = sizes;
  std::nth_element(sorted.begin(), sorted.begin() + nf / 2, sorted.end());
  const double size = sorted[static_cast<size_t>(nf / 2)] > 0 ? sorted[static_cast<size_t>(nf / 2)] : 1.0;
  std::map<std::pair<long, long>, std::vector<int>> grid;
  std::vector<int> wide;
  for (int f = 0; f < nf; ++f) {
    if (sizes[f] > 8 * size) {
      wide.push_back(f);
      continue;
    }
    const long x0 = std::lround(std::floor(boxes[f].min().x() / size)), x1 = std::lround(std::floor(boxes[f].max().x() / size));
    const long y0 = std::lround(std::floor(boxes[f].min().y() / size)), y1 = std::lround(std::floor(boxes[f].max().y() / size));
    for (long x = x0; x <= x1; ++x)
      for (long y = y0; y <= y1; ++y) grid[{x, y}].push_back(f);
  }
  std::set<std::pair<int, int>> pairs;
  const auto test = [&](int f, int g) {
    const auto& t = mesh.triangles[f];
    const auto& u = mesh.triangles[g];
    bool shared = false;
    for (const int a : t) shared |= a == u[0] || a == u[1] || a == u[2];
    if (!shared && boxes[f].intersects(boxes[g]) && interiors_meet(flat, t, u)) pairs.insert(std::minmax(f, g));
  };
  for (const auto& [cell, faces] : grid)
    for (size_t i = 0; i < faces.size(); ++i)
      for (size_t j = i + 1; j < faces.size(); ++j) test(faces[i], faces[j]);
  // At most 256 of them (the cost stays below 256 times the faces); a layout with more is
  // too broken for its overlaps to say where to cut.
  if (wide.size() <= 256)
    for (const int f : wide)
      for (int g = 0; g < nf; ++g)
        if (g != f) test(f, g);
  return {pairs.begin(), pairs.end()};
}

}  // namespace

OverlapCut propose_overlap_cut(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                               const std::vector<Vec2>& layout, const OverlapCutOptions& options) {
  OverlapCut result;
  if (!topo.is_disk()) return result;  // elsewhere a cut from boundary to boundary need not part anything
  for (const Vec2& p : layout)
    if (!p.allFinite()) return result;
  result.crossings = static_cast<int>(boundary_crossing_pairs(topo, layout).size());
  if (result.crossings == 0) return result;
  // The faces that lie on each other, as pairs. Measured on the tights' right_back: the two
  // faces of its crossing boundary segments alone were parted by a snip of 26 mm across a
  // corner that left the rest of the overlap in one part.
  const std::vector<std::pair<int, int>> overlaps = overlapping_faces(mesh, layout);
  // Spread over the list (ordered by face), so that they come from all over the overlap.
  const int k = std::min<int>(std::clamp(options.max_overlaps, 1, 10), static_cast<int>(overlaps.size()));
  std::vector<std::pair<int, int>> chosen;
  for (int i = 0; i < k; ++i) chosen.push_back(overlaps[static_cast<size_t>(i) * overlaps.size() / static_cast<size_t>(k)]);
  result.overlaps = k;
  // The largest set of them (first ones first) that one cut separates.
  for (int used = k; used >= 1 && result.path.empty(); --used) {
    std::vector<std::uint32_t> flips(topo.edges.size(), 0);
    for (int i = 0; i < used; ++i)
      for (const int e : dual_path_edges(topo, chosen[static_cast<size_t>(i)].first, chosen[static_cast<size_t>(i)].second))
        flips[static_cast<size_t>(e)] ^= 1u << i;
    result.path = separating_path(mesh, topo, flips, (1u << used) - 1);
    // The parity search may come back through a vertex with other parities: such a path
    // would cut the piece into more than two parts.
    std::vector<int> visited = result.path;
    std::sort(visited.begin(), visited.end());
    if (std::adjacent_find(visited.begin(), visited.end()) != visited.end()) result.path.clear();
    if (!result.path.empty()) result.separated = used;
  }
  if (result.path.empty()) return result;
  for (size_t i = 0; i + 1 < result.path.size(); ++i)
    result.length += (mesh.positions[result.path[i]] - mesh.positions[result.path[i + 1]]).norm();
  result.parts_valid = parts_lay_out_validly(mesh, topo, rest_lengths, result.path);
  return result;
}

}  // namespace pattern
