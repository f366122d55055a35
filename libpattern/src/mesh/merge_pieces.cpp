#include "pattern/mesh/merge_pieces.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <utility>

#include "mesh/seam_names.h"
#include "mesh/sewn_groups.h"
#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/mesh/geometry.h"

namespace pattern {
namespace {

bool joins(const Seam& seam, int into, int from) {
  return (seam.side_a.piece == into && seam.side_b.piece == from) || (seam.side_a.piece == from && seam.side_b.piece == into);
}

// What joining the two would make, computed before anything changes, so that a refusal leaves
// the garment as it was.
struct Join {
  std::string refused;
  std::vector<int> vertex_of;  // #V of `from`: its vertex in the joined piece
  int welded = 0;
  TriangleMesh mesh;
  Topology topology;
  std::vector<int> edge_of_into, edge_of_from;  // each piece's edges: the joined piece's edge on them
  std::vector<char> seam_edge_of_into, seam_edge_of_from;  // on a seam between the two
};

// Each vertex of `from` that a seam between the two sews to a vertex of `into` becomes that
// vertex; a vertex sewn to two is a pinch, and refused.
void weld(const Garment& garment, int into, int from, Join& join) {
  const Piece& a = garment.pieces[into];
  const Piece& b = garment.pieces[from];
  join.vertex_of.assign(b.mesh.vertex_count(), -1);
  std::vector<int> from_vertex_of(a.mesh.vertex_count(), -1);
  join.seam_edge_of_into.assign(a.topology.edges.size(), 0);
  join.seam_edge_of_from.assign(b.topology.edges.size(), 0);
  std::vector<double> shortest(b.mesh.vertex_count(), std::numeric_limits<double>::infinity());
  const std::vector<double> lengths = edge_lengths(b.mesh, b.topology);
  for (int e = 0; e < b.topology.edge_count(); ++e)
    for (const int v : b.topology.edges[e]) shortest[v] = std::min(shortest[v], lengths[e]);
  for (const Seam& seam : garment.seams) {
    if (!joins(seam, into, from)) continue;
    const Seam::Side& side_into = seam.side_a.piece == into ? seam.side_a : seam.side_b;
    const Seam::Side& side_from = seam.side_a.piece == into ? seam.side_b : seam.side_a;
    for (const int e : side_into.edges) join.seam_edge_of_into[e] = 1;
    for (const int e : side_from.edges) join.seam_edge_of_from[e] = 1;
    for (size_t i = 0; i < side_into.vertices.size(); ++i) {
      const int u = side_into.vertices[i], v = side_from.vertices[i];
      // seams.tag sews vertices within its tolerance (up to 10 mm) and leaves each where it
      // was; the weld puts `from`'s at `into`'s place, which is only harmless where that moves
      // it little against its own edges.
      const double apart = (a.mesh.positions[u] - b.mesh.positions[v]).norm();
      if (apart > 0.01 * shortest[v]) {
        join.refused = "seam '" + seam.name + "' sews vertex " + std::to_string(u) + " of '" + a.name + "' to vertex " +
                       std::to_string(v) + " of '" + b.name + "', " + format_number(apart) +
                       " mm away, over 1 % of its shortest edge";
        return;
      }
      if ((join.vertex_of[v] >= 0 && join.vertex_of[v] != u) || (from_vertex_of[u] >= 0 && from_vertex_of[u] != v)) {
        join.refused = "vertex " + std::to_string(u) + " of '" + a.name + "' and vertex " + std::to_string(v) + " of '" +
                       b.name + "' are each sewn to two vertices of the other piece";
        return;
      }
      join.welded += join.vertex_of[v] < 0;
      join.vertex_of[v] = u;
      from_vertex_of[u] = v;
    }
  }
  if (join.welded == 0) join.refused = "no seam sews '" + b.name + "' to '" + a.name + "'";
}

// The joined mesh, its topology, and where each piece's edges went; refused where it is not a
// manifold oriented mesh, gains a hole or a handle, closes, or joins edges no seam sews.
void build(const Garment& garment, int into, int from, Join& join) {
  const Piece& a = garment.pieces[into];
  const Piece& b = garment.pieces[from];
  join.mesh = a.mesh;
  for (int v = 0; v < b.mesh.vertex_count(); ++v)
    if (join.vertex_of[v] < 0) {
      join.vertex_of[v] = join.mesh.vertex_count();
      join.mesh.positions.push_back(b.mesh.positions[v]);
    }
  for (const auto& t : b.mesh.triangles) join.mesh.triangles.push_back({join.vertex_of[t[0]], join.vertex_of[t[1]], join.vertex_of[t[2]]});
  try {
    join.topology = build_topology(join.mesh, a.name + " joined with " + b.name);
  } catch (const Error& e) {
    join.refused = e.message();
    return;
  }
  const Topology& t = join.topology;
  if (t.boundary_loops.empty()) {
    join.refused = "the joined piece would be closed, with no outline to cut along";
    return;
  }
  // Joined along one run, two outlines become one; a second run between them closes a hole
  // between the runs (two half-shells sewn on both sides make a tube).
  if (t.boundary_loops.size() + 1 > a.topology.boundary_loops.size() + b.topology.boundary_loops.size()) {
    join.refused = "the seams between them meet its outline more than once, so the joined piece would have a hole";
    return;
  }
  if (t.genus() > a.topology.genus() + b.topology.genus()) {
    join.refused = "the joined piece would have a handle";
    return;
  }
  const auto map_edges = [&](const Piece& piece, const std::vector<int>* vertex_of, const std::vector<char>& on_seam,
                             std::vector<int>& edge_of) {
    edge_of.resize(piece.topology.edges.size());
    for (size_t e = 0; e < edge_of.size(); ++e) {
      const auto [u, v] = piece.topology.edges[e];
      edge_of[e] = vertex_of ? t.edge_between((*vertex_of)[u], (*vertex_of)[v]) : t.edge_between(u, v);
      if (edge_of[e] < 0) throw Error(ErrorCode::internal, "merge_pieces: an edge of '" + piece.name + "' was lost");
      if (piece.topology.is_boundary_edge(static_cast<int>(e)) && !t.is_boundary_edge(edge_of[e]) && !on_seam[e]) {
        join.refused = "their edges at vertices " + std::to_string(t.edges[edge_of[e]][0]) + " and " +
                       std::to_string(t.edges[edge_of[e]][1]) + " of the joined piece would close, where no seam sews them";
        return;
      }
    }
  };
  map_edges(a, nullptr, join.seam_edge_of_into, join.edge_of_into);
  if (join.refused.empty()) map_edges(b, &join.vertex_of, join.seam_edge_of_from, join.edge_of_from);
}

// The joined piece: `into`'s edge data where an edge is `into`'s, else `from`'s; a seam's edges
// interior. Edge seams are still the garment's old seam indices.
Piece joined_piece(const Garment& garment, int into, int from, Join& join) {
  const Piece& a = garment.pieces[into];
  const Piece& b = garment.pieces[from];
  Piece joined;
  joined.name = a.name;
  joined.source = a.source;
  joined.mesh = std::move(join.mesh);
  joined.topology = std::move(join.topology);
  joined.reset_edge_kinds();
  const size_t ne = joined.topology.edges.size();
  const bool rest = a.rest_lengths.size() == a.topology.edges.size() && b.rest_lengths.size() == b.topology.edges.size();
  const bool strains = a.strains.size() == a.topology.edges.size() && b.strains.size() == b.topology.edges.size();
  if (rest) joined.rest_lengths.assign(ne, 0.0);
  if (strains) joined.strains.assign(ne, 0.0);
  // `from` first, so that on a seam's edges, where both pieces have a bar, `into`'s value stays:
  // its sewn bars' (a seam's bars are unstrained, on either side).
  for (const auto& [piece, edge_of, on_seam] :
       {std::tuple{&b, &join.edge_of_from, &join.seam_edge_of_from}, std::tuple{&a, &join.edge_of_into, &join.seam_edge_of_into}}) {
    for (size_t e = 0; e < edge_of->size(); ++e) {
      const int m = (*edge_of)[e];
      if (!(*on_seam)[e] && piece->edge_kind.size() == piece->topology.edges.size()) {
        joined.edge_kind[m] = piece->edge_kind[e];
        joined.edge_seam[m] = piece->edge_seam[e];
      }
      if (rest) joined.rest_lengths[m] = piece->rest_lengths[e];
      if (strains) joined.strains[m] = piece->strains[e];
    }
  }
  joined.anchors = a.anchors;
  for (Anchor anchor : b.anchors) {
    if (anchor.vertex >= 0) anchor.vertex = join.vertex_of[anchor.vertex];
    joined.anchors.push_back(anchor);
  }
  return joined;
}

// Two seams made one: every edge that named `gone` names `kept`, and the seams after `gone`
// move down one, so that edge_seam stays an index into garment.seams.
void fold_seam_into(Garment& garment, int gone, int kept) {
  for (Piece& piece : garment.pieces)
    for (int& s : piece.edge_seam)
      if (s == gone)
        s = kept > gone ? kept - 1 : kept;
      else if (s > gone)
        --s;
  garment.seams.erase(garment.seams.begin() + gone);
}

// `next` starts at `side`'s last vertex, which it must not list twice.
void append_side(Seam::Side& side, const Seam::Side& next) {
  side.edges.insert(side.edges.end(), next.edges.begin(), next.edges.end());
  side.vertices.insert(side.vertices.end(), next.vertices.begin() + 1, next.vertices.end());
}

// Along both sides the other way, which keeps side_a.vertices[i] sewn to side_b.vertices[i].
void reverse_seam(Seam& seam) {
  for (Seam::Side* side : {&seam.side_a, &seam.side_b}) {
    std::reverse(side->edges.begin(), side->edges.end());
    std::reverse(side->vertices.begin(), side->vertices.end());
  }
}

// Two seams of the joined piece with one other piece, both named from their pieces, that meet
// end to end in one direction on both sides become one (the merge's new seam runs on from the
// seam it continues, as the tights' split seam continues the seam it divided).
void concatenate_seams(Garment& garment, int piece, PieceMerge& result) {
  const auto open = [](const Seam& s) { return !s.side_a.edges.empty() && s.side_a.vertices.size() == s.side_a.edges.size() + 1; };
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t x = 0; x < garment.seams.size() && !changed; ++x)
      for (size_t y = 0; y < garment.seams.size() && !changed; ++y) {
        if (x == y) continue;
        Seam& first = garment.seams[x];
        const int pa = first.side_a.piece, pb = first.side_b.piece;
        const Seam& other = garment.seams[y];
        if (pa == pb || (pa != piece && pb != piece) || !open(first) || !open(other)) continue;
        const bool swapped = other.side_a.piece == pb && other.side_b.piece == pa;
        if (!swapped && (other.side_a.piece != pa || other.side_b.piece != pb)) continue;
        Seam second = other;
        if (swapped) std::swap(second.side_a, second.side_b);
        const std::string base = seam_names::base_for(garment.pieces[std::min(pa, pb)].name, garment.pieces[std::max(pa, pb)].name);
        if (!seam_names::named_from_pieces(first.name, base) || !seam_names::named_from_pieces(second.name, base)) continue;
        // Either may run either way: a split's new seam runs along its cut, not along an outline.
        const auto meets = [](const Seam& s, const Seam& t) {
          return s.side_a.vertices.back() == t.side_a.vertices.front() && s.side_b.vertices.back() == t.side_b.vertices.front();
        };
        std::optional<Seam> joined;
        for (const bool reversed : {false, true}) {
          Seam next = second;
          if (reversed) reverse_seam(next);
          if (meets(first, next)) {
            joined = first;
            append_side(joined->side_a, next.side_a);
            append_side(joined->side_b, next.side_b);
          } else if (meets(next, first)) {
            joined = next;
            append_side(joined->side_a, first.side_a);
            append_side(joined->side_b, first.side_b);
            joined->name = first.name;
          } else {
            continue;
          }
          break;
        }
        if (!joined) continue;
        // Gone all round on both sides: a closed seam. On one side only, a side would pass a
        // vertex twice, so the two stay apart.
        const bool closes_a = joined->side_a.vertices.front() == joined->side_a.vertices.back();
        const bool closes_b = joined->side_b.vertices.front() == joined->side_b.vertices.back();
        if (closes_a != closes_b) continue;
        if (closes_a) {
          joined->side_a.vertices.pop_back();
          joined->side_b.vertices.pop_back();
        }
        result.concatenated_seams.push_back({first.name, second.name});
        first = std::move(*joined);
        fold_seam_into(garment, static_cast<int>(y), static_cast<int>(x));
        const int kept = static_cast<int>(y < x ? x - 1 : x);
        garment.seams[kept].name = seam_names::unused(garment, base, std::string(), kept);
        result.concatenated_seams.back().push_back(garment.seams[kept].name);
        changed = true;
      }
  }
}

}  // namespace

PieceMerge merge_pieces(Garment& garment, int into, int from) {
  const int n = static_cast<int>(garment.pieces.size());
  if (into < 0 || into >= n || from < 0 || from >= n || into == from)
    throw Error(ErrorCode::bad_usage, "merge_pieces: pieces " + std::to_string(into) + " and " + std::to_string(from) +
                                          " are not two pieces of the garment's " + std::to_string(n));
  PieceMerge result;
  Join join;
  weld(garment, into, from, join);
  if (join.refused.empty()) build(garment, into, from, join);
  if (!join.refused.empty()) {
    result.refused = join.refused;
    return result;
  }
  result.merged = true;
  result.welded_vertices = join.welded;
  const auto piece_after = [&](int p) {
    if (p == from) p = into;
    return p > from ? p - 1 : p;
  };
  result.piece = piece_after(into);

  // Seams: those between the two go; the rest follow their pieces' new edges and indices.
  std::vector<int> new_index(garment.seams.size(), -1);
  std::vector<Seam> seams;
  std::vector<std::pair<int, std::string>> follow;  // seams named from `from`: new index, old base
  for (size_t s = 0; s < garment.seams.size(); ++s) {
    Seam seam = garment.seams[s];
    if (joins(seam, into, from)) {
      result.joined_seams.push_back(seam.name);
      continue;
    }
    const int a = seam.side_a.piece, b = seam.side_b.piece;
    for (Seam::Side* side : {&seam.side_a, &seam.side_b}) {
      if (side->piece == into)
        for (int& e : side->edges) e = join.edge_of_into[e];
      if (side->piece == from) {
        for (int& e : side->edges) e = join.edge_of_from[e];
        for (int& v : side->vertices) v = join.vertex_of[v];
      }
      side->piece = piece_after(side->piece);
    }
    new_index[s] = static_cast<int>(seams.size());
    if (a == from || b == from)
      follow.emplace_back(new_index[s], seam_names::base_for(garment.pieces[std::min(a, b)].name, garment.pieces[std::max(a, b)].name));
    seams.push_back(std::move(seam));
  }

  // Sewn nodes: the welded copies are one vertex now; a node left with one member goes.
  std::vector<std::vector<VertexRef>> groups;
  for (const auto& group : garment.sewn_nodes) {
    std::vector<VertexRef> renumbered;
    for (const VertexRef& ref : group)
      renumbered.push_back({piece_after(ref.piece), ref.piece == from ? join.vertex_of[ref.vertex] : ref.vertex});
    groups.push_back(std::move(renumbered));
  }

  Piece joined = joined_piece(garment, into, from, join);
  garment.pieces[into] = std::move(joined);
  garment.pieces.erase(garment.pieces.begin() + from);
  garment.seams = std::move(seams);
  for (Piece& piece : garment.pieces)
    for (int& s : piece.edge_seam)
      if (s >= 0) s = new_index[s];
  garment.sewn_nodes = merged_sewn_groups(groups);

  for (const auto& [s, old_base] : follow) {
    Seam& seam = garment.seams[s];
    if (!seam_names::named_from_pieces(seam.name, old_base)) continue;
    const int a = seam.side_a.piece, b = seam.side_b.piece;
    const std::string base = seam_names::base_for(garment.pieces[std::min(a, b)].name, garment.pieces[std::max(a, b)].name);
    const std::string was = seam.name;
    seam.name = seam_names::unused(garment, base, std::string(), s);
    result.renamed_seams.push_back({was, seam.name});
  }
  concatenate_seams(garment, result.piece, result);
  return result;
}

}  // namespace pattern
