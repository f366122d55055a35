#include "pattern/flatten/layout_from_lengths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "flatten/spd_solver.h"
#include "pattern/error.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/mesh/geometry.h"

namespace pattern {

double flat_signed_area(const std::vector<Vec2>& flat, const std::array<int, 3>& t) {
  const Vec2 u = flat[t[1]] - flat[t[0]], w = flat[t[2]] - flat[t[0]];
  return 0.5 * (u.x() * w.y() - u.y() * w.x());
}

namespace {

using flatten_detail::SparseMatrix;
using Triplet = Eigen::Triplet<double>;

void check_lengths(const Topology& topo, const std::vector<double>& rest_lengths) {
  if (rest_lengths.size() != topo.edges.size())
    throw Error(ErrorCode::internal,
                "flatten: " + std::to_string(rest_lengths.size()) + " rest lengths for " +
                    std::to_string(topo.edges.size()) + " edges",
                "rebuild the rest lengths after changing the mesh");
  for (size_t e = 0; e < rest_lengths.size(); ++e)
    if (!(rest_lengths[e] > 0) || !std::isfinite(rest_lengths[e]))
      throw Error(ErrorCode::bad_mesh,
                  "flatten: edge " + std::to_string(e) + " (" + std::to_string(topo.edges[e][0]) + ", " +
                      std::to_string(topo.edges[e][1]) + ") has rest length " + std::to_string(rest_lengths[e]),
                  "every rest length must be positive and finite; check the solver's result");
}

// Lays out the faces of one component. `local` maps mesh vertices to unknown indices.
void layout_component(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                      const std::vector<std::array<double, 3>>& angles, const std::vector<int>& faces,
                      std::vector<Vec2>& positions, std::array<int, 2>& fixed) {
  // The longest edge of the component, ties to the lowest edge id.
  int longest = -1;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int e = topo.face_edges[f][k];
      if (longest < 0 || rest_lengths[e] > rest_lengths[longest] ||
          (rest_lengths[e] == rest_lengths[longest] && e < longest))
        longest = e;
    }
  fixed = topo.edges[longest];
  positions[fixed[0]] = Vec2(0.0, 0.0);
  positions[fixed[1]] = Vec2(rest_lengths[longest], 0.0);

  // Unknowns: the component's vertices other than the two fixed ones, in ascending id.
  std::vector<int> vertices;
  for (int f : faces)
    for (int v : mesh.triangles[f]) vertices.push_back(v);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::vector<int> unknown(mesh.positions.size(), -1);
  int n = 0;
  for (int v : vertices)
    if (v != fixed[0] && v != fixed[1]) unknown[v] = n++;
  if (n == 0) return;

  // For each corner k of a counter-clockwise face with angles a_k, the law of sines and a
  // rotation by a_k give  sin(a_{k+2}) (p_{k+2} - p_k) - sin(a_{k+1}) R(a_k) (p_{k+1} - p_k) = 0,
  // two linear rows per corner. All three corners are used so that no corner is favoured.
  std::vector<Triplet> rows;
  std::vector<double> rhs;
  rows.reserve(faces.size() * 3 * 2 * 6);
  int row = 0;
  auto add = [&](int r, int v, int coord, double value) {
    if (unknown[v] >= 0) {
      rows.emplace_back(r, 2 * unknown[v] + coord, value);
    } else {
      rhs[r] -= value * positions[v][coord];
    }
  };
  for (int f : faces) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int v0 = t[k], v1 = t[(k + 1) % 3], v2 = t[(k + 2) % 3];
      const double s1 = std::sin(angles[f][(k + 1) % 3]), s2 = std::sin(angles[f][(k + 2) % 3]);
      const double c = std::cos(angles[f][k]), s = std::sin(angles[f][k]);
      // x row: s2 (x2 - x0) - s1 (c (x1 - x0) - s (y1 - y0)) = 0
      // y row: s2 (y2 - y0) - s1 (s (x1 - x0) + c (y1 - y0)) = 0
      rhs.push_back(0.0);
      rhs.push_back(0.0);
      const int rx = row, ry = row + 1;
      add(rx, v2, 0, s2);
      add(rx, v0, 0, -s2 + s1 * c);
      add(rx, v1, 0, -s1 * c);
      add(rx, v1, 1, s1 * s);
      add(rx, v0, 1, -s1 * s);
      add(ry, v2, 1, s2);
      add(ry, v0, 1, -s2 + s1 * c);
      add(ry, v1, 1, -s1 * c);
      add(ry, v1, 0, -s1 * s);
      add(ry, v0, 0, s1 * s);
      row += 2;
    }
  }
  SparseMatrix a(row, 2 * n);
  a.setFromTriplets(rows.begin(), rows.end());
  const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), row);
  const SparseMatrix normal = SparseMatrix(a.transpose()) * a;
  const Eigen::VectorXd atb = a.transpose() * b;
  flatten_detail::SpdSolver solver;
  if (!solver.factorize(normal))
    throw Error(ErrorCode::solver_failed,
                "flatten: the angle-based least-squares system of the component with face " +
                    std::to_string(faces.front()) + " is singular",
                "the piece has degenerate triangles (zero angles); remesh it or check the rest lengths");
  const Eigen::VectorXd x = solver.solve(atb);
  for (int v : vertices)
    if (unknown[v] >= 0) positions[v] = Vec2(x[2 * unknown[v]], x[2 * unknown[v] + 1]);
}

}  // namespace

int tutte_layout(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                 std::vector<Vec2>& positions) {
  const std::vector<std::vector<int>> loops_of = topo.component_loops();
  std::vector<int> component_of(mesh.positions.size(), -1);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int v : mesh.triangles[f]) component_of[v] = topo.face_component[f];
  int done = 0;
  std::vector<char> fixed(mesh.positions.size(), 0);
  std::vector<int> unknown(mesh.positions.size(), -1);
  for (int c = 0; c < topo.component_count; ++c) {
    if (loops_of[c].size() != 1) continue;
    const auto& loop = topo.boundary_loops[loops_of[c][0]];
    const int n = static_cast<int>(loop.size());
    std::vector<double> run(n + 1, 0.0);
    for (int k = 0; k < n; ++k) {
      const int e = topo.edge_between(loop[k], loop[(k + 1) % n]);
      run[k + 1] = run[k] + (e >= 0 ? rest_lengths[e] : 1.0);
    }
    const double radius = run[n] / (2.0 * std::acos(-1.0));
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * std::acos(-1.0) * run[k] / run[n];
      positions[loop[k]] = radius * Vec2(std::cos(angle), std::sin(angle));
      fixed[loop[k]] = 1;
    }
    int count = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v)
      if (component_of[v] == c && !fixed[v]) unknown[v] = count++;
    if (count > 0) {
      // Uniform Laplacian: each interior vertex at the mean of its neighbours.
      std::vector<Triplet> triplets;
      Eigen::VectorXd bx = Eigen::VectorXd::Zero(count), by = Eigen::VectorXd::Zero(count);
      for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (unknown[v] < 0) continue;
        const int i = unknown[v];
        triplets.emplace_back(i, i, static_cast<double>(topo.vertex_edges.size(v)));
        for (const int* e = topo.vertex_edges.begin(v); e != topo.vertex_edges.end(v); ++e) {
          const int w = topo.other_vertex(*e, v);
          if (unknown[w] >= 0) {
            if (unknown[w] < i) triplets.emplace_back(i, unknown[w], -1.0);
          } else {
            bx[i] += positions[w].x();
            by[i] += positions[w].y();
          }
        }
      }
      SparseMatrix a(count, count);
      a.setFromTriplets(triplets.begin(), triplets.end());
      flatten_detail::SpdSolver solver;
      if (!solver.factorize(a))
        throw Error(ErrorCode::solver_failed, "flatten: the Tutte embedding of the component with vertex " +
                                                  std::to_string(loop[0]) + " is singular",
                    "remesh the piece");
      const Eigen::VectorXd x = solver.solve(bx), y = solver.solve(by);
      for (int v = 0; v < mesh.vertex_count(); ++v)
        if (unknown[v] >= 0) positions[v] = Vec2(x[unknown[v]], y[unknown[v]]);
    }
    ++done;
  }
  return done;
}

LayoutResult layout_from_lengths(const TriangleMesh& mesh, const Topology& topo,
                                 const std::vector<double>& rest_lengths, const LayoutOptions& options) {
  check_lengths(topo, rest_lengths);
  LayoutResult result;
  result.positions.assign(mesh.positions.size(), Vec2::Zero());
  const auto angles = corner_angles(topo, rest_lengths);

  std::vector<std::vector<int>> component_faces(topo.component_count);
  for (int f = 0; f < mesh.face_count(); ++f) component_faces[topo.face_component[f]].push_back(f);
  result.fixed_vertices.resize(topo.component_count);

  double next_x = 0.0;
  for (int c = 0; c < topo.component_count; ++c) {
    const auto& faces = component_faces[c];
    if (faces.empty()) continue;
    layout_component(mesh, topo, rest_lengths, angles, faces, result.positions, result.fixed_vertices[c]);
    if (topo.component_count == 1) break;
    // Side by side: shift this component so its box starts at next_x.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::vector<int> vertices;
    for (int f : faces)
      for (int v : mesh.triangles[f]) vertices.push_back(v);
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    for (int v : vertices) {
      lo = std::min(lo, result.positions[v].x());
      hi = std::max(hi, result.positions[v].x());
    }
    for (int v : vertices) result.positions[v].x() += next_x - lo;
    next_x += hi - lo + options.component_gap;
  }
  for (const auto& p : result.positions)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw Error(ErrorCode::solver_failed, "flatten: the first layout has a non-finite position",
                  "the piece has degenerate triangles; remesh it or check the rest lengths");
  result.length_error = length_error(topo, result.positions, rest_lengths);
  for (const auto& t : mesh.triangles)
    if (flat_signed_area(result.positions, t) <= 0) ++result.flipped_triangles;
  return result;
}

}  // namespace pattern
