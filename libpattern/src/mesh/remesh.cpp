// The only translation unit that instantiates CGAL's isotropic remeshing.
#include "pattern/mesh/remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>
#include <numeric>

#include "mesh/disjoint_sets.h"
#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/geometry.h"

namespace pattern {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using EdgeIndex = SurfaceMesh::Edge_index;
namespace PMP = CGAL::Polygon_mesh_processing;

// The pieces glued into one mesh along coincident boundary vertices.
struct Assembly {
  TriangleMesh mesh;
  std::vector<int> face_piece;
  std::vector<std::vector<int>> vertex_of;  // per piece, per vertex: the assembly vertex
  std::vector<std::array<int, 2>> constrained;  // assembly vertex pairs (min, max), sorted
  int welded = 0;
};

Assembly assemble(const std::vector<TriangleMesh>& pieces, const std::vector<Topology>& topos, double tolerance) {
  struct Node {
    int piece, vertex;
    Vec3 position;
  };
  std::vector<Node> nodes;
  for (int p = 0; p < static_cast<int>(pieces.size()); ++p)
    for (int v = 0; v < pieces[p].vertex_count(); ++v)
      if (topos[p].is_boundary_vertex[v]) nodes.push_back({p, v, pieces[p].positions[v]});
  std::vector<int> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    if (nodes[i].position.x() != nodes[j].position.x()) return nodes[i].position.x() < nodes[j].position.x();
    return i < j;
  });
  DisjointSets sets(static_cast<int>(nodes.size()));
  const double tol2 = tolerance * tolerance;
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size(); ++j) {
      const Node &a = nodes[order[i]], &b = nodes[order[j]];
      if (b.position.x() - a.position.x() > tolerance) break;
      if ((a.position - b.position).squaredNorm() > tol2) continue;
      sets.unite(order[i], order[j]);
    }

  Assembly assembly;
  assembly.vertex_of.resize(pieces.size());
  std::vector<int> node_vertex(nodes.size(), -1);
  std::vector<int> node_members(nodes.size(), 0);
  size_t next_node = 0;
  for (int p = 0; p < static_cast<int>(pieces.size()); ++p) {
    assembly.vertex_of[p].assign(pieces[p].vertex_count(), -1);
    for (int v = 0; v < pieces[p].vertex_count(); ++v) {
      int& id = assembly.vertex_of[p][v];
      if (topos[p].is_boundary_vertex[v]) {
        const int r = sets.find(static_cast<int>(next_node++));
        ++node_members[r];
        if (node_vertex[r] < 0) {
          node_vertex[r] = assembly.mesh.vertex_count();
          assembly.mesh.positions.push_back(nodes[r].position);
        }
        id = node_vertex[r];
      } else {
        id = assembly.mesh.vertex_count();
        assembly.mesh.positions.push_back(pieces[p].positions[v]);
      }
    }
  }
  for (int m : node_members) assembly.welded += m >= 2 ? 1 : 0;
  for (int p = 0; p < static_cast<int>(pieces.size()); ++p) {
    for (const auto& t : pieces[p].triangles) {
      assembly.mesh.triangles.push_back(
          {assembly.vertex_of[p][t[0]], assembly.vertex_of[p][t[1]], assembly.vertex_of[p][t[2]]});
      assembly.face_piece.push_back(p);
    }
    for (int e = 0; e < topos[p].edge_count(); ++e)
      if (topos[p].is_boundary_edge(e)) {
        const int a = assembly.vertex_of[p][topos[p].edges[e][0]], b = assembly.vertex_of[p][topos[p].edges[e][1]];
        assembly.constrained.push_back({std::min(a, b), std::max(a, b)});
      }
  }
  std::sort(assembly.constrained.begin(), assembly.constrained.end());
  assembly.constrained.erase(std::unique(assembly.constrained.begin(), assembly.constrained.end()),
                             assembly.constrained.end());
  return assembly;
}

Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

template <class EdgeMap, class VertexMap>
int constrained_degree(const SurfaceMesh& sm, VertexIndex v, const EdgeMap& ecm) {
  int degree = 0;
  for (auto h : CGAL::halfedges_around_target(sm.halfedge(v), sm)) degree += ecm[sm.edge(h)] ? 1 : 0;
  return degree;
}

// CGAL refuses a collapse when a merged edge would be longer than 4/3 of the target, so a short
// edge between long ones can survive every round and leave a thin triangle (seen along cut
// planes). Collapse such edges here; the next round splits what became long. A vertex on a
// constrained polyline is only removed along its polyline (the kept vertex does not move, so the
// polyline keeps original points); corners, junctions and fixed vertices are never removed.
template <class EdgeMap, class VertexMap>
int collapse_short_edges(SurfaceMesh& sm, EdgeMap& ecm, VertexMap& vcm, double threshold) {
  std::vector<std::pair<double, EdgeIndex>> short_edges;
  for (EdgeIndex e : sm.edges()) {
    const double l = std::sqrt(CGAL::squared_distance(sm.point(sm.vertex(e, 0)), sm.point(sm.vertex(e, 1))));
    if (l < threshold) short_edges.push_back({l, e});
  }
  std::sort(short_edges.begin(), short_edges.end());
  int collapsed = 0;
  for (const auto& [length, e] : short_edges) {
    if (sm.is_removed(e)) continue;
    const bool constrained = ecm[e];
    const VertexIndex a = sm.vertex(e, 0), b = sm.vertex(e, 1);
    // The other constrained neighbour of v along its polyline.
    auto polyline_neighbour = [&](VertexIndex v, VertexIndex not_this) {
      for (auto h : CGAL::halfedges_around_target(sm.halfedge(v), sm))
        if (ecm[sm.edge(h)] && sm.source(h) != not_this) return sm.source(h);
      return SurfaceMesh::null_vertex();
    };
    // Remove v, keep k: prefer the removal that leaves the shorter longest edge.
    VertexIndex v = SurfaceMesh::null_vertex(), k = SurfaceMesh::null_vertex();
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [rm, keep] : {std::pair{a, b}, std::pair{b, a}}) {
      if (vcm[rm]) continue;
      const int degree = constrained_degree<EdgeMap, VertexMap>(sm, rm, ecm);
      if (degree != (constrained ? 2 : 0)) continue;
      double merged = 0.0;
      if (constrained) {
        const VertexIndex n = polyline_neighbour(rm, keep);
        if (n == SurfaceMesh::null_vertex()) continue;
        merged = std::sqrt(CGAL::squared_distance(sm.point(n), sm.point(keep)));
      } else {
        for (auto h : CGAL::halfedges_around_target(sm.halfedge(rm), sm))
          merged = std::max(merged, std::sqrt(CGAL::squared_distance(sm.point(sm.source(h)), sm.point(keep))));
      }
      if (merged < best) best = merged, v = rm, k = keep;
    }
    if (v == SurfaceMesh::null_vertex()) continue;
    bool ok = CGAL::Euler::does_satisfy_link_condition(e, sm);
    // Each face on the edge merges its two other edges into one: at most one of them may be
    // constrained, and the constraint-aware collapse then keeps that one.
    for (int side = 0; side < 2 && ok; ++side) {
      const auto h = sm.halfedge(e, side);
      if (sm.is_border(h)) continue;
      ok = !(ecm[sm.edge(sm.next(h))] && ecm[sm.edge(sm.prev(h))]);
    }
    // No face around v may flip or degenerate when v moves onto k.
    const Vec3 pk = to_vec(sm.point(k));
    for (FaceIndex f : CGAL::faces_around_target(sm.halfedge(v), sm)) {
      if (!ok) break;
      if (f == SurfaceMesh::null_face()) continue;
      std::array<Vec3, 3> before, after;
      bool touches_k = false;
      int i = 0;
      for (VertexIndex w : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
        before[i] = to_vec(sm.point(w));
        after[i] = w == v ? pk : before[i];
        touches_k |= w == k;
        ++i;
      }
      if (touches_k) continue;  // this face disappears
      const Vec3 n0 = (before[1] - before[0]).cross(before[2] - before[0]);
      const Vec3 n1 = (after[1] - after[0]).cross(after[2] - after[0]);
      ok = n1.norm() > 1e-12 * (1.0 + n0.norm()) && n0.dot(n1) > 0.5 * n0.norm() * n1.norm();
    }
    if (!ok) continue;
    // Euler::collapse_edge keeps the target of halfedge(e): give it k's place and status.
    const VertexIndex kept_id = sm.target(sm.halfedge(e));
    sm.point(kept_id) = sm.point(k);
    vcm[kept_id] = vcm[k];
    ecm[e] = false;  // the edge itself disappears; the Euler operation wants it free
    CGAL::Euler::collapse_edge(e, sm, ecm);
    ++collapsed;
  }
  return collapsed;
}

double corner_angle(const Vec3& at, const Vec3& p, const Vec3& q) {
  const Vec3 u = p - at, w = q - at;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::min({corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)});
}

// CGAL flips for valence, not for angles; a few obtuse triangles stay along boundaries. Flip
// free edges whose opposite angles sum to more than pi (the Delaunay criterion) when the flip
// raises the smaller minimum angle of the two faces and keeps them facing the same way.
template <class EdgeMap>
int delaunay_flips(SurfaceMesh& sm, const EdgeMap& ecm) {
  int flips = 0;
  for (int sweep = 0; sweep < 10; ++sweep) {
    int flipped = 0;
    for (EdgeIndex e : sm.edges()) {
      if (sm.is_removed(e) || ecm[e] || sm.is_border(e)) continue;
      const auto h = sm.halfedge(e, 0), g = sm.halfedge(e, 1);
      const VertexIndex a = sm.source(h), b = sm.target(h);
      const VertexIndex c = sm.target(sm.next(h)), d = sm.target(sm.next(g));
      if (c == d || sm.halfedge(c, d) != SurfaceMesh::null_halfedge()) continue;
      const Vec3 pa = to_vec(sm.point(a)), pb = to_vec(sm.point(b)), pc = to_vec(sm.point(c)), pd = to_vec(sm.point(d));
      if (corner_angle(pc, pa, pb) + corner_angle(pd, pa, pb) <= std::numbers::pi + 1e-9) continue;
      // Faces (a, b, c) and (b, a, d) become (c, d, b)... orientation: h runs a -> b in face (a, b, c).
      const Vec3 n_old = (pb - pa).cross(pc - pa) + (pa - pb).cross(pd - pb);
      const Vec3 n1 = (pd - pc).cross(pb - pc), n2 = (pc - pd).cross(pa - pd);
      if (n1.dot(n_old) <= 0.5 * n1.norm() * n_old.norm() || n2.dot(n_old) <= 0.5 * n2.norm() * n_old.norm())
        continue;
      if (std::min(min_angle(pc, pd, pb), min_angle(pd, pc, pa)) <= std::min(min_angle(pa, pb, pc), min_angle(pb, pa, pd)))
        continue;
      CGAL::Euler::flip_edge(h, sm);
      ++flipped;
    }
    flips += flipped;
    if (flipped == 0) break;
  }
  return flips;
}

}  // namespace

RemeshResult remesh_assembly(const std::vector<TriangleMesh>& pieces, const RemeshOptions& options,
                             const std::vector<std::string>& names_in) {
  RemeshResult result;
  std::vector<std::string> names = names_in;
  if (names.size() != pieces.size()) {
    names.clear();
    for (size_t i = 0; i < pieces.size(); ++i) names.push_back("piece " + std::to_string(i));
  }
  if (pieces.empty()) throw Error(ErrorCode::bad_usage, "remesh: no pieces to remesh", "import a mesh first");
  if (options.iterations < 1 || options.relaxation_steps < 0)
    throw Error(ErrorCode::bad_usage, "remesh: iterations must be >= 1 and relaxation_steps >= 0",
                "for example iterations 5, relaxation_steps 3");

  std::vector<Topology> topos;
  double area = 0.0;
  for (size_t p = 0; p < pieces.size(); ++p) {
    topos.push_back(build_topology(pieces[p], names[p]));
    result.before.push_back(measure_quality(pieces[p], topos.back(), options.target));
    for (double a : face_areas(pieces[p])) area += a;
  }

  if (options.target_edge_length) {
    const double l = *options.target_edge_length;
    if (!(l > 0.0) || !std::isfinite(l))
      throw Error(ErrorCode::bad_usage, "remesh: target_edge_length must be a positive length in mm",
                  "give it in the scene's units, for example 5 (mm)");
    result.target_edge_length = l;
  } else {
    if (options.target_faces < 1)
      throw Error(ErrorCode::bad_usage, "remesh: target_faces must be >= 1", "for example 6000");
    // An equilateral triangle of side L has area sqrt(3)/4 L^2.
    result.target_edge_length = std::sqrt(4.0 * area / (std::sqrt(3.0) * options.target_faces));
    if (!(result.target_edge_length > 0.0))
      throw Error(ErrorCode::bad_mesh, "remesh: the pieces have zero area", "check the meshes' units and faces");
  }
  const double target = result.target_edge_length;

  if (options.skip_if_good) {
    bool good = true;
    for (size_t p = 0; p < pieces.size() && good; ++p) {
      const auto& q = result.before[p];
      good = q.meets_target;
      if (good && options.target_edge_length)
        good = q.edge_mean >= 0.8 * target && q.edge_mean <= 1.25 * target;
    }
    if (good) {
      result.skipped = true;
      result.skip_reason = "every piece already meets the quality target (min angle >= " +
                           std::to_string(options.target.min_angle_deg).substr(0, 4) + " deg, " +
                           std::to_string(static_cast<int>(std::lround(100 * options.target.aspect_fraction))) +
                           "% of triangles with aspect ratio <= " +
                           std::to_string(options.target.max_aspect_ratio).substr(0, 4) + ")";
      result.meshes = pieces;
      result.after = result.before;
      result.meets_target = true;
      return result;
    }
  }

  Assembly assembly = assemble(pieces, topos, std::max(0.0, options.weld_tolerance));
  result.welded_vertices = assembly.welded;

  SurfaceMesh sm;
  for (const auto& p : assembly.mesh.positions) sm.add_vertex(Point(p.x(), p.y(), p.z()));
  for (int f = 0; f < assembly.mesh.face_count(); ++f) {
    const auto& t = assembly.mesh.triangles[f];
    const FaceIndex face = (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
                               ? SurfaceMesh::null_face()
                               : sm.add_face(VertexIndex(t[0]), VertexIndex(t[1]), VertexIndex(t[2]));
    if (face == SurfaceMesh::null_face()) {
      const int p = assembly.face_piece[f];
      throw Error(ErrorCode::bad_mesh,
                  "remesh: welding the coincident boundaries of the pieces makes the assembly non-manifold at a face "
                  "of '" + names[p] + "' near " + format_point(assembly.mesh.positions[t[0]]),
                  "pieces may share a boundary edge with at most one other piece; set remesh.weld_tolerance to 0 or "
                  "separate the pieces");
    }
  }

  auto ecm = sm.add_property_map<EdgeIndex, bool>("e:pattern_constrained", false).first;
  auto vcm = sm.add_property_map<VertexIndex, bool>("v:pattern_fixed", false).first;
  auto fpm = sm.add_property_map<FaceIndex, int>("f:pattern_piece", -1).first;
  for (FaceIndex f : sm.faces()) fpm[f] = assembly.face_piece[static_cast<int>(f)];
  std::vector<EdgeIndex> constrained_edges;
  for (EdgeIndex e : sm.edges()) {
    const int a = static_cast<int>(sm.vertex(e, 0)), b = static_cast<int>(sm.vertex(e, 1));
    const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
    if (sm.is_border(e) || std::binary_search(assembly.constrained.begin(), assembly.constrained.end(), key)) {
      ecm[e] = true;
      constrained_edges.push_back(e);
    }
  }
  // Corners: seam ends and junctions (constrained degree other than 2), and sharp turns.
  const double cos_corner = std::cos(options.corner_angle_deg * std::numbers::pi / 180.0);
  for (VertexIndex v : sm.vertices()) {
    std::vector<VertexIndex> ends;
    for (auto h : CGAL::halfedges_around_target(sm.halfedge(v), sm))
      if (ecm[sm.edge(h)]) ends.push_back(sm.source(h));
    if (ends.empty()) continue;
    bool fixed = ends.size() != 2;
    if (!fixed) {
      const Vec3 p = to_vec(sm.point(v));
      const Vec3 d1 = (p - to_vec(sm.point(ends[0]))).normalized();
      const Vec3 d2 = (to_vec(sm.point(ends[1])) - p).normalized();
      fixed = d1.dot(d2) < cos_corner;
    }
    if (fixed) {
      vcm[v] = true;
      ++result.fixed_vertices;
    }
  }

  if (options.protect_constraints) {
    PMP::split_long_edges(constrained_edges, target, sm, CGAL::parameters::edge_is_constrained_map(ecm));
    // split_long_edges does not know our patch map: the faces it creates have none. Each is a
    // part of a split face, across a free edge from another part.
    for (bool changed = true; changed;) {
      changed = false;
      for (FaceIndex f : sm.faces()) {
        if (fpm[f] >= 0) continue;
        for (auto h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
          const FaceIndex g = sm.face(sm.opposite(h));
          if (g != SurfaceMesh::null_face() && fpm[g] >= 0 && !ecm[sm.edge(h)]) {
            fpm[f] = fpm[g];
            changed = true;
            break;
          }
        }
      }
    }
  }

  auto remesh_rounds = [&](int iterations) {
    PMP::isotropic_remeshing(faces(sm), target, sm,
                             CGAL::parameters::number_of_iterations(iterations)
                                 .number_of_relaxation_steps(options.relaxation_steps)
                                 .edge_is_constrained_map(ecm)
                                 .vertex_is_constrained_map(vcm)
                                 .face_patch_map(fpm)
                                 .protect_constraints(options.protect_constraints)
                                 .collapse_constraints(!options.protect_constraints)
                                 .relax_constraints(options.relax_constraints && !options.protect_constraints));
  };
  remesh_rounds(options.iterations);
  // Clean-up: short edges CGAL would not collapse, then obtuse triangles it would not flip; the
  // last pass ends without relaxation, which could undo it.
  for (int pass = 0; pass < 3; ++pass) {
    const int collapsed = options.protect_constraints ? 0 : collapse_short_edges(sm, ecm, vcm, 0.5 * target);
    const int flipped = delaunay_flips(sm, ecm);
    result.forced_collapses += collapsed;
    result.flips += flipped;
    if (collapsed == 0 && flipped == 0) break;
    if (pass < 2) remesh_rounds(1);
  }
  sm.collect_garbage();

  // Back to flat arrays, then split along every constraint and by piece.
  TriangleMesh remeshed;
  remeshed.positions.reserve(sm.number_of_vertices());
  for (VertexIndex v : sm.vertices()) {
    const Vec3 p = to_vec(sm.point(v));
    if (!p.allFinite())
      throw Error(ErrorCode::internal, "remesh: CGAL produced a non-finite vertex position",
                  "report this with the scene; try a larger target_edge_length");
    remeshed.positions.push_back(p);
  }
  std::vector<int> face_piece;
  for (FaceIndex f : sm.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = static_cast<int>(v);
    remeshed.triangles.push_back(t);
    face_piece.push_back(fpm[f]);
  }
  std::vector<std::array<int, 2>> cuts;
  for (EdgeIndex e : sm.edges()) {
    const int a = static_cast<int>(sm.vertex(e, 0)), b = static_cast<int>(sm.vertex(e, 1));
    const bool patch_border =
        !sm.is_border(e) && fpm[sm.face(sm.halfedge(e, 0))] != fpm[sm.face(sm.halfedge(e, 1))];
    if (ecm[e] || patch_border) cuts.push_back({a, b});
  }
  result.constrained_edges = static_cast<int>(cuts.size());
  const SplitMesh split = split_along_edges(remeshed, cuts);

  std::vector<std::vector<int>> piece_faces(pieces.size());
  for (int f = 0; f < static_cast<int>(face_piece.size()); ++f) piece_faces[face_piece[f]].push_back(f);
  result.meets_target = true;
  for (size_t p = 0; p < pieces.size(); ++p) {
    SplitMesh piece = extract_faces(split.mesh, piece_faces[p]);
    const Topology topo = build_topology(piece.mesh, names[p] + " (remeshed)");
    if (topo.boundary_loops.size() != topos[p].boundary_loops.size() ||
        topo.component_count != topos[p].component_count)
      result.warnings.push_back("piece '" + names[p] + "': remeshing changed its topology (" +
                                std::to_string(topos[p].boundary_loops.size()) + " boundary loops and " +
                                std::to_string(topos[p].component_count) + " components before, " +
                                std::to_string(topo.boundary_loops.size()) + " and " +
                                std::to_string(topo.component_count) + " after); try a smaller target_edge_length");
    result.after.push_back(measure_quality(piece.mesh, topo, options.target));
    result.meets_target = result.meets_target && result.after.back().meets_target;
    result.meshes.push_back(std::move(piece.mesh));
  }
  return result;
}

}  // namespace pattern
