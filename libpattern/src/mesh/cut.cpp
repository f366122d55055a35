// The cut: region, seam curves snapped to edges, split, named pieces.
#include "pattern/mesh/cut.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/mesh/geometry.h"

namespace pattern {
namespace {

double mean_edge_length(const TriangleMesh& mesh, const Topology& topo) {
  const auto lengths = edge_lengths(mesh, topo);
  double sum = 0.0;
  for (double l : lengths) sum += l;
  return lengths.empty() ? 0.0 : sum / static_cast<double>(lengths.size());
}

struct Nearest {
  int face = -1;
  Vec3 point = Vec3::Zero();
  double distance = std::numeric_limits<double>::infinity();
};

// Nearest point of the surface (brute force: seam curves have few points).
Nearest nearest_on_surface(const TriangleMesh& mesh, const Vec3& p) {
  Nearest best;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 q = closest_point_on_triangle(p, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
    const double d = (q - p).norm();
    if (d < best.distance) best = {f, q, d};
  }
  return best;
}

int nearest_vertex_of_face(const TriangleMesh& mesh, int face, const Vec3& p) {
  int best = mesh.triangles[face][0];
  for (int v : mesh.triangles[face])
    if ((mesh.positions[v] - p).squaredNorm() < (mesh.positions[best] - p).squaredNorm()) best = v;
  return best;
}

std::string point_label(const SeamCurve& curve, size_t i) {
  return "curve '" + curve.name + "' point " + std::to_string(i + 1) + " of " + std::to_string(curve.points.size()) +
         " " + format_point(curve.points[i]);
}

}  // namespace

CutResult cut_into_pieces(const TriangleMesh& mesh, const CutOptions& options, std::string_view what_view) {
  const std::string what(what_view);
  CutResult result;
  const Topology input_topo = build_topology(mesh, what);
  const double input_mean = mean_edge_length(mesh, input_topo);

  // 1. The region: clip by every plane, keep the part nearest the seed.
  TriangleMesh region = mesh;
  for (size_t i = 0; i < options.planes.size(); ++i) {
    const auto& plane = options.planes[i];
    try {
      region = clip_by_plane(region, plane, options.plane_snap_fraction * input_mean);
    } catch (const Error& e) {
      throw e.with_context("cut plane " + std::to_string(i + 1));
    }
    if (region.triangles.empty())
      throw Error(ErrorCode::bad_scene,
                  "the region is empty: cut plane " + std::to_string(i + 1) + " through " + format_point(plane.point) +
                      " (with the planes before it) keeps no face of " + what,
                  "a plane keeps the side its normal points to; check the normals point into the part to keep and "
                  "that the points are in the scene's units");
  }
  region = split_along_edges(region, {}).mesh;  // a plane through a vertex can pinch it
  Topology region_topo = build_topology(region, what + " (region)");
  if (options.seed && region_topo.component_count > 1) {
    const Nearest near = nearest_on_surface(region, *options.seed);
    const int keep = region_topo.face_component[near.face];
    std::vector<int> faces;
    for (int f = 0; f < region.face_count(); ++f)
      if (region_topo.face_component[f] == keep) faces.push_back(f);
    result.dropped_components = region_topo.component_count - 1;
    region = extract_faces(region, faces).mesh;
    region_topo = build_topology(region, what + " (region)");
  }
  if (region.triangles.empty())
    throw Error(ErrorCode::bad_scene, "the region is empty: " + what + " has no faces", "check the mesh and the region");
  result.region_faces = region.face_count();
  const double region_mean = mean_edge_length(region, region_topo);
  const double max_snap = options.max_snap_distance.value_or(2.0 * region_mean);
  const double reach = options.reach_distance.value_or(max_snap);

  // 2. Seam curves: snap every point, then join consecutive points by shortest edge paths.
  struct Snapped {
    std::vector<int> vertices;  // per given point
  };
  std::vector<Snapped> snapped(options.curves.size());
  for (size_t c = 0; c < options.curves.size(); ++c) {
    const auto& curve = options.curves[c];
    const size_t minimum = curve.closed ? 3 : 2;
    if (curve.points.size() < minimum)
      throw Error(ErrorCode::bad_scene,
                  "curve '" + curve.name + "' has " + std::to_string(curve.points.size()) + " points, needs at least " +
                      std::to_string(minimum),
                  curve.closed ? "a closed curve needs three points around the loop"
                               : "an open curve needs its two ends, on boundaries or on other curves");
    CurvePath path;
    path.name = curve.name;
    for (size_t i = 0; i < curve.points.size(); ++i) {
      const Vec3& p = curve.points[i];
      if (!p.allFinite()) throw Error(ErrorCode::bad_scene, point_label(curve, i) + " is not finite", "give numbers");
      const Nearest near = nearest_on_surface(region, p);
      if (near.distance > max_snap)
        throw Error(ErrorCode::bad_scene,
                    point_label(curve, i) + " is off the surface: " + format_mm(near.distance) + " from the region of " +
                        what + " (more than max_snap_distance " + format_mm(max_snap) + "); nearest surface point " +
                        format_point(near.point),
                    "put the curve's points on the body (in the scene's units), check that the region keeps that "
                    "part, or raise cut.max_snap_distance");
      const int v = nearest_vertex_of_face(region, near.face, p);
      snapped[c].vertices.push_back(v);
    }
  }
  auto join = [&](size_t c) {
    const auto& curve = options.curves[c];
    const auto& vs = snapped[c].vertices;
    std::vector<int> path{vs[0]};
    const size_t segments = curve.closed ? vs.size() : vs.size() - 1;
    for (size_t i = 0; i < segments; ++i) {
      const int from = vs[i], to = vs[(i + 1) % vs.size()];
      const auto piece = shortest_edge_path(region, region_topo, from, to);
      if (piece.empty())
        throw Error(ErrorCode::bad_scene,
                    point_label(curve, i) + " and the next point are not connected on the surface of the region",
                    "keep every point of a curve on one connected part of the region");
      path.insert(path.end(), piece.begin() + 1, piece.end());
    }
    return path;
  };
  std::vector<std::vector<int>> paths(options.curves.size());
  for (size_t c = 0; c < options.curves.size(); ++c) paths[c] = join(c);

  // Open curves must end on a boundary or on another curve; an end that misses by less than
  // `reach` is moved there.
  auto attached = [&](size_t c, int v) {
    if (region_topo.is_boundary_vertex[v]) return true;
    for (size_t o = 0; o < paths.size(); ++o)
      if (o != c && std::find(paths[o].begin(), paths[o].end(), v) != paths[o].end()) return true;
    return false;
  };
  for (size_t c = 0; c < options.curves.size(); ++c) {
    const auto& curve = options.curves[c];
    if (curve.closed) continue;
    bool moved = false;
    for (int end = 0; end < 2; ++end) {
      const size_t i = end == 0 ? 0 : curve.points.size() - 1;
      int& v = snapped[c].vertices[i];
      if (attached(c, v)) continue;
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int w = 0; w < region.vertex_count(); ++w) {
        if (!attached(c, w) || region_topo.vertex_faces.size(w) == 0) continue;
        const double d = (region.positions[w] - curve.points[i]).norm();
        if (d < best_d) best_d = d, best = w;
      }
      if (best < 0 || best_d > reach)
        throw Error(ErrorCode::bad_scene,
                    "curve '" + curve.name + "' does not reach a boundary: its " + (end == 0 ? "first" : "last") +
                        " point " + format_point(curve.points[i]) + " is " +
                        (best < 0 ? std::string("far") : format_mm(best_d)) +
                        " from the nearest boundary or other seam (more than reach_distance " + format_mm(reach) + ")",
                    "an open seam must run from an opening (or another seam) to an opening: move its ends onto the "
                    "region's boundary, make it a closed loop (\"closed\": true), or raise cut.reach_distance");
      v = best;
      moved = true;
    }
    if (moved) paths[c] = join(c);
  }

  // 3. Cut along every curve edge, then split into connected pieces.
  std::vector<std::array<int, 2>> cuts;
  for (size_t c = 0; c < paths.size(); ++c) {
    CurvePath info;
    info.name = options.curves[c].name;
    info.vertices = paths[c];
    for (size_t i = 0; i < options.curves[c].points.size(); ++i)
      info.max_snap_distance = std::max(
          info.max_snap_distance, (region.positions[snapped[c].vertices[i]] - options.curves[c].points[i]).norm());
    const size_t n = paths[c].size();
    for (size_t i = 0; i + 1 < n; ++i) {
      const int a = paths[c][i], b = paths[c][i + 1];
      info.length += (region.positions[a] - region.positions[b]).norm();
      const int e = region_topo.edge_between(a, b);
      if (e >= 0 && !region_topo.is_boundary_edge(e)) {
        ++info.cut_edges;
        cuts.push_back({a, b});
      }
    }
    if (info.cut_edges == 0)
      result.warnings.push_back("curve '" + info.name + "' runs along the boundary only and cuts nothing");
    result.curves.push_back(std::move(info));
  }
  const SplitMesh split = split_along_edges(region, cuts);
  const Topology split_topo = build_topology(split.mesh, what + " (cut)");

  std::vector<std::vector<int>> component_faces(split_topo.component_count);
  for (int f = 0; f < split.mesh.face_count(); ++f) component_faces[split_topo.face_component[f]].push_back(f);

  std::vector<std::string> names(component_faces.size());
  for (const auto& seed : options.names) {
    const Nearest near = nearest_on_surface(split.mesh, seed.point);
    const int comp = split_topo.face_component[near.face];
    if (!names[comp].empty())
      throw Error(ErrorCode::bad_scene,
                  "pieces '" + names[comp] + "' and '" + seed.name +
                      "' name the same piece: the seams do not separate their points",
                  "add or extend seam curves so that they cut the region apart between the two points, or drop one "
                  "of the names");
    if (near.distance > std::max(max_snap, 10 * region_mean))
      result.warnings.push_back("piece name '" + seed.name + "': its point is " + format_mm(near.distance) +
                                " from the surface");
    names[comp] = seed.name;
  }
  int unnamed = 0;
  for (auto& name : names)
    if (name.empty()) ++unnamed;
  int k = 0;
  for (auto& name : names)
    if (name.empty()) name = unnamed == 1 && options.names.empty() ? options.default_name
                                                                    : options.default_name + "_" + std::to_string(++k);

  for (size_t c = 0; c < component_faces.size(); ++c) {
    const SplitMesh part = extract_faces(split.mesh, component_faces[c]);
    CutPiece piece;
    piece.name = names[c];
    piece.mesh = part.mesh;
    piece.region_face = component_faces[c];
    for (int v : part.source_vertex) piece.region_vertex.push_back(split.source_vertex[v]);
    const Topology topo = build_topology(piece.mesh, what + " piece '" + piece.name + "'");
    for (int e = 0; e < topo.edge_count(); ++e) {
      if (!topo.is_boundary_edge(e)) continue;
      const int re = region_topo.edge_between(piece.region_vertex[topo.edges[e][0]],
                                  piece.region_vertex[topo.edges[e][1]]);
      if (re >= 0 && !region_topo.is_boundary_edge(re)) ++piece.cut_boundary_edges;
    }
    const int euler = topo.euler_characteristic(piece.mesh.vertex_count());
    if (euler != 1 || topo.boundary_loops.size() != 1)
      result.warnings.push_back("piece '" + piece.name + "' is not a disk (" +
                                std::to_string(topo.boundary_loops.size()) + " boundary loops, Euler characteristic " +
                                std::to_string(euler) +
                                "): flattening needs a disk; add a seam from one opening to another");
    result.pieces.push_back(std::move(piece));
  }
  result.region = std::move(region);
  return result;
}

}  // namespace pattern
