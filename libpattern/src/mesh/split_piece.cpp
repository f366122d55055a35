#include "pattern/mesh/split_piece.h"

#include <algorithm>
#include <array>
#include <utility>

#include "mesh/seam_names.h"
#include "mesh/sewn_groups.h"
#include "pattern/error.h"
#include "pattern/mesh/cut.h"

namespace pattern {
namespace {

// One part of the split piece and where its elements came from.
struct Part {
  Piece piece;
  std::vector<int> source_vertex;  // #V of the part: the vertex of the piece it copies
  std::vector<int> source_edge;    // #E of the part: the edge of the piece it lies on
  std::vector<int> edge_of;        // #E of the piece: the part's edge on it, or -1
};

// Per-edge data of the piece, carried to the part's edges; empty where the piece has none.
template <class T>
std::vector<T> carried(const std::vector<T>& of_piece, const std::vector<int>& source_edge, size_t piece_edges) {
  std::vector<T> out;
  if (of_piece.size() != piece_edges) return out;
  out.reserve(source_edge.size());
  for (const int e : source_edge) out.push_back(of_piece[e]);
  return out;
}

// The part's copy of `vertex`, taken from the ends of the part's copy of `edge`, which has it.
int vertex_on_edge(const Part& part, int edge, int vertex) {
  for (const int v : part.piece.topology.edges[part.edge_of[edge]])
    if (part.source_vertex[v] == vertex) return v;
  throw Error(ErrorCode::internal, "split_piece_along_path: a part's edge lost its vertex");
}

void check_path(const Garment& garment, int piece, const std::vector<int>& path, const std::string& first_name,
                const std::string& second_name, const std::string& seam_name) {
  if (piece < 0 || piece >= static_cast<int>(garment.pieces.size()))
    throw Error(ErrorCode::bad_usage, "split_piece_along_path: no piece " + std::to_string(piece));
  const Piece& p = garment.pieces[piece];
  const auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::bad_usage, p.name + ": cannot split the piece along the path: " + what,
                "give a path of vertices from a boundary vertex along interior edges to another boundary vertex");
  };
  const auto name_free = [&](const std::string& name) {
    const int taken = garment.piece_index(name);
    return !name.empty() && (taken < 0 || taken == piece);
  };
  if (!name_free(first_name) || !name_free(second_name) || first_name == second_name)
    fail("the parts' names '" + first_name + "' and '" + second_name + "' must differ, and neither be empty nor another piece's");
  if (seam_name.empty() || seam_names::taken(garment, seam_name))
    fail("the seam's name '" + seam_name + "' is empty or taken");
  if (path.size() < 2) fail("it has fewer than two vertices");
  const int nv = p.mesh.vertex_count();
  std::vector<char> seen(nv, 0);
  for (size_t k = 0; k < path.size(); ++k) {
    const int v = path[k];
    if (v < 0 || v >= nv) fail("vertex " + std::to_string(v) + " is not in the mesh");
    if (seen[v]) fail("it passes vertex " + std::to_string(v) + " twice");
    seen[v] = 1;
    const bool end = k == 0 || k + 1 == path.size();
    if (static_cast<bool>(p.topology.is_boundary_vertex[v]) != end)
      fail("vertex " + std::to_string(v) + (end ? " is an end but not on the boundary" : " is inside the path but on the boundary"));
    if (k > 0) {
      const int e = p.topology.edge_between(path[k - 1], v);
      if (e < 0 || p.topology.is_boundary_edge(e))
        fail("vertices " + std::to_string(path[k - 1]) + " and " + std::to_string(v) + " are not joined by an interior edge");
    }
  }
}

// The two parts, the larger (by faces) first, with every per-edge and per-vertex datum carried.
std::array<Part, 2> cut_parts(const Piece& piece, const std::vector<int>& path, const std::string& first_name,
                              const std::string& second_name) {
  std::vector<MeshPart> cut = cut_along_path(piece.mesh, piece.topology, path, piece.name + " (split)");
  if (cut.size() != 2)
    throw Error(ErrorCode::bad_usage,
                piece.name + ": cannot split the piece along the path: it leaves " + std::to_string(cut.size()) +
                    " connected parts, not 2",
                "give a path that runs from one boundary to another across the piece");
  std::array<Part, 2> parts;
  const size_t ne = piece.topology.edges.size();
  for (int i = 0; i < 2; ++i) {
    Part& part = parts[i];
    MeshPart& m = cut[i];
    part.piece.name = i == 0 ? first_name : second_name;
    part.piece.source = piece.source;
    part.piece.mesh = std::move(m.mesh);
    part.piece.topology = std::move(m.topology);
    part.source_vertex = std::move(m.source_vertex);
    part.source_edge = std::move(m.source_edge);
    part.edge_of.assign(ne, -1);
    for (size_t e = 0; e < part.source_edge.size(); ++e) part.edge_of[part.source_edge[e]] = static_cast<int>(e);
    part.piece.reset_edge_kinds();  // sized; overwritten by the piece's own below
    if (piece.edge_kind.size() == ne && piece.edge_seam.size() == ne) {
      part.piece.edge_kind = carried(piece.edge_kind, part.source_edge, ne);
      part.piece.edge_seam = carried(piece.edge_seam, part.source_edge, ne);
    }
    part.piece.rest_lengths = carried(piece.rest_lengths, part.source_edge, ne);
    part.piece.strains = carried(piece.strains, part.source_edge, ne);
  }
  // An anchor on the path goes with the larger part, as does one with no vertex.
  for (const Anchor& anchor : piece.anchors) {
    if (anchor.vertex < 0) parts[0].piece.anchors.push_back(anchor);
    for (Part& part : parts) {
      const auto it = std::find(part.source_vertex.begin(), part.source_vertex.end(), anchor.vertex);
      if (it == part.source_vertex.end()) continue;
      part.piece.anchors.push_back(anchor);
      part.piece.anchors.back().vertex = static_cast<int>(it - part.source_vertex.begin());
      break;
    }
  }
  return parts;
}

// Divides every seam with a side on the split piece where its edges change part, and points
// each run's sides and edges at the parts; renames a seam that lies on one part where its name
// was made from the split piece's (`renamed`). `seam_name` is the new seam's, not yet added.
std::vector<DividedSeam> divide_seams(Garment& garment, int piece, int second, std::array<Part, 2>& parts,
                                      const std::string& seam_name, std::vector<RenamedSeam>& renamed) {
  const auto part_of = [&](int edge) { return parts[0].edge_of[edge] >= 0 ? 0 : 1; };
  const auto piece_name = [&](int p) {
    return p == piece ? parts[0].piece.name : p == second ? parts[1].piece.name : garment.pieces[p].name;
  };
  std::vector<DividedSeam> divided;
  const int seam_count = static_cast<int>(garment.seams.size());
  for (int s = 0; s < seam_count; ++s) {
    Seam seam = garment.seams[s];
    const bool on_a = seam.side_a.piece == piece, on_b = seam.side_b.piece == piece;
    if (!on_a && !on_b) continue;
    const int n = static_cast<int>(seam.side_a.edges.size());
    const auto label = [&](int i) {
      return std::pair{on_a ? part_of(seam.side_a.edges[i]) : -1, on_b ? part_of(seam.side_b.edges[i]) : -1};
    };
    const bool closed = n > 0 && seam.side_a.vertices.size() == seam.side_a.edges.size();
    // A closed seam divided somewhere is opened at a division, so that its runs are plain.
    int start = 0;
    if (closed)
      for (int i = 0; i < n; ++i)
        if (label(i) != label((i + n - 1) % n)) {
          start = i;
          break;
        }
    std::vector<int> breaks{0};
    for (int i = 1; i < n; ++i)
      if (label((start + i) % n) != label((start + i - 1) % n)) breaks.push_back(i);
    breaks.push_back(n);
    const bool is_divided = breaks.size() > 2;
    const std::string old_base = seam_names::base_for(garment.pieces[std::min(seam.side_a.piece, seam.side_b.piece)].name,
                                                      garment.pieces[std::max(seam.side_a.piece, seam.side_b.piece)].name);
    const bool stays_closed = closed && !is_divided;
    if (is_divided) divided.push_back({seam.name, {}});
    for (size_t r = 0; r + 1 < breaks.size(); ++r) {
      Seam run;
      const int index = r == 0 ? s : static_cast<int>(garment.seams.size());
      for (auto [from, to] : {std::pair{&seam.side_a, &run.side_a}, std::pair{&seam.side_b, &run.side_b}}) {
        const bool split_side = from->piece == piece;
        const int p = split_side ? part_of(from->edges[(start + breaks[r]) % n]) : -1;
        to->piece = split_side ? (p == 0 ? piece : second) : from->piece;
        for (int i = breaks[r]; i < breaks[r + 1]; ++i) {
          const int k = (start + i) % n, edge = from->edges[k];
          const int vertex = from->vertices[k];
          if (split_side) {
            to->edges.push_back(parts[p].edge_of[edge]);
            to->vertices.push_back(vertex_on_edge(parts[p], edge, vertex));
            parts[p].piece.edge_seam[parts[p].edge_of[edge]] = index;
          } else {
            to->edges.push_back(edge);
            to->vertices.push_back(vertex);
            garment.pieces[from->piece].edge_seam[edge] = index;
          }
        }
        if (!stays_closed) {
          const int last = (start + breaks[r + 1] - 1) % n, vertex = from->vertices[(last + 1) % from->vertices.size()];
          to->vertices.push_back(split_side ? vertex_on_edge(parts[p], from->edges[last], vertex) : vertex);
        }
      }
      run.name = seam.name;
      if (!is_divided && seam_names::named_from_pieces(seam.name, old_base)) {
        const int a = run.side_a.piece, b = run.side_b.piece;
        const std::string base = seam_names::base_for(piece_name(std::min(a, b)), piece_name(std::max(a, b)));
        if (base != old_base) {
          // Named as the divided runs are, so that a pair's names follow one scheme.
          run.name = seam_names::unused(garment, base, seam_name, s);
          renamed.push_back({seam.name, s});
        }
      }
      if (is_divided) {
        const int a = run.side_a.piece, b = run.side_b.piece;
        // Seam s's old name does not count for its first run, which replaces it; later runs
        // must not take the first run's new name, which slot s holds by then.
        const std::string base = seam_names::base_for(piece_name(std::min(a, b)), piece_name(std::max(a, b)));
        run.name = seam_names::unused(garment, base, seam_name, r == 0 ? s : -1);
        divided.back().runs.push_back(index);
      }
      if (r == 0)
        garment.seams[s] = std::move(run);
      else
        garment.seams.push_back(std::move(run));
    }
  }
  return divided;
}

// Sewn nodes with the piece's vertices replaced by all their copies in the parts, and the two
// copies of each path vertex sewn together (merged with a node an end of the path was in).
void renumber_sewn_nodes(Garment& garment, int piece, int second, const std::array<Part, 2>& parts,
                         const std::vector<int>& path) {
  std::vector<std::vector<VertexRef>> copies(garment.pieces[piece].mesh.vertex_count());
  for (int i = 0; i < 2; ++i)
    for (size_t v = 0; v < parts[i].source_vertex.size(); ++v)
      copies[parts[i].source_vertex[v]].push_back({i == 0 ? piece : second, static_cast<int>(v)});
  std::vector<std::vector<VertexRef>> groups;
  for (const auto& group : garment.sewn_nodes) {
    std::vector<VertexRef> renumbered;
    for (const VertexRef& ref : group) {
      if (ref.piece != piece) {
        renumbered.push_back(ref);
        continue;
      }
      for (const VertexRef& copy : copies[ref.vertex]) renumbered.push_back(copy);
    }
    groups.push_back(std::move(renumbered));
  }
  for (const int v : path) groups.push_back(copies[v]);
  // A group an end of the path was already in joins that vertex's new group.
  garment.sewn_nodes = merged_sewn_groups(groups);
}

}  // namespace

std::string unused_seam_name(const Garment& garment, const std::string& base) {
  return seam_names::unused(garment, base, std::string(), -1);
}

std::vector<MeshPart> cut_along_path(const TriangleMesh& mesh, const Topology& topology, const std::vector<int>& path,
                                     const std::string& what) {
  std::vector<std::array<int, 2>> cut;
  for (size_t k = 0; k + 1 < path.size(); ++k) cut.push_back({path[k], path[k + 1]});
  const SplitMesh split = split_along_edges(mesh, cut);
  const Topology split_topo = build_topology(split.mesh, what);
  std::vector<std::vector<int>> faces(split_topo.component_count);
  for (int f = 0; f < split.mesh.face_count(); ++f) faces[split_topo.face_component[f]].push_back(f);
  // Larger first; components are numbered by their smallest face, so ties keep that order.
  std::stable_sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<MeshPart> parts(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    MeshPart& part = parts[i];
    // split_along_edges and extract_faces keep each face's corners in order, so face k of the
    // part is face faces[i][k] of the input, corner for corner.
    SplitMesh sub = extract_faces(split.mesh, faces[i]);
    part.topology = build_topology(sub.mesh, what);
    part.source_vertex.resize(sub.mesh.vertex_count());
    for (size_t v = 0; v < part.source_vertex.size(); ++v) part.source_vertex[v] = split.source_vertex[sub.source_vertex[v]];
    part.source_edge.assign(part.topology.edges.size(), -1);
    for (size_t k = 0; k < faces[i].size(); ++k)
      for (int c = 0; c < 3; ++c) part.source_edge[part.topology.face_edges[k][c]] = topology.face_edges[faces[i][k]][c];
    part.mesh = std::move(sub.mesh);
  }
  return parts;
}

PieceSplit split_piece_along_path(Garment& garment, int piece, const std::vector<int>& path,
                                  const std::string& first_name, const std::string& second_name,
                                  const std::string& seam_name) {
  check_path(garment, piece, path, first_name, second_name, seam_name);
  std::array<Part, 2> parts = cut_parts(garment.pieces[piece], path, first_name, second_name);
  PieceSplit result;
  result.second = static_cast<int>(garment.pieces.size());
  result.divided_seams = divide_seams(garment, piece, result.second, parts, seam_name, result.renamed_seams);

  // The new seam: the path on both parts, in path order.
  result.seam = static_cast<int>(garment.seams.size());
  Seam seam;
  seam.name = seam_name;
  const Topology& topo = garment.pieces[piece].topology;
  for (int i = 0; i < 2; ++i) {
    Seam::Side& side = i == 0 ? seam.side_a : seam.side_b;
    side.piece = i == 0 ? piece : result.second;
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      const int edge = topo.edge_between(path[k], path[k + 1]);
      const int e = parts[i].edge_of[edge];
      side.edges.push_back(e);
      side.vertices.push_back(vertex_on_edge(parts[i], edge, path[k]));
      parts[i].piece.edge_kind[e] = EdgeKind::sewn;
      parts[i].piece.edge_seam[e] = result.seam;
    }
    side.vertices.push_back(vertex_on_edge(parts[i], topo.edge_between(path[path.size() - 2], path.back()), path.back()));
  }
  garment.seams.push_back(std::move(seam));

  renumber_sewn_nodes(garment, piece, result.second, parts, path);
  garment.pieces[piece] = std::move(parts[0].piece);
  garment.pieces.push_back(std::move(parts[1].piece));
  return result;
}

}  // namespace pattern
