#include "pattern/flatten/refine.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <string>

#include "flatten/spd_solver.h"
#include "pattern/error.h"
#include "pattern/flatten/layout_from_lengths.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/flatten/pattern_validity.h"

namespace pattern {
namespace {

using flatten_detail::SparseMatrix;
using Triplet = Eigen::Triplet<double>;

double max_residual(const Topology& topo, const std::vector<Vec2>& p, const std::vector<double>& l0) {
  double worst = 0.0;
  for (size_t e = 0; e < topo.edges.size(); ++e)
    worst = std::max(worst, std::abs((p[topo.edges[e][0]] - p[topo.edges[e][1]]).norm() - l0[e]) / l0[e]);
  return worst;
}

int count_flipped(const TriangleMesh& mesh, const std::vector<Vec2>& p) {
  int n = 0;
  for (const auto& t : mesh.triangles)
    if (flat_signed_area(p, t) <= 0) ++n;
  return n;
}

}  // namespace

RefineResult refine_layout(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                           const std::vector<Vec2>& initial, const RefineOptions& options) {
  if (initial.size() != mesh.positions.size() || rest_lengths.size() != topo.edges.size())
    throw Error(ErrorCode::internal, "refine: " + std::to_string(initial.size()) + " positions and " +
                                         std::to_string(rest_lengths.size()) + " lengths for a mesh of " +
                                         std::to_string(mesh.positions.size()) + " vertices and " +
                                         std::to_string(topo.edges.size()) + " edges");
  RefineResult result;
  result.positions = initial;
  auto& p = result.positions;
  const int nv = mesh.vertex_count();
  const int ne = topo.edge_count();

  result.energy_before = length_energy(topo, p, rest_lengths);
  result.length_error_before = length_error(topo, p, rest_lengths);
  result.flipped_before = count_flipped(mesh, p);
  // A face that starts unflipped must keep an area above a floor: a small fraction of its
  // rest-length scale squared, or half its starting area if that is smaller, so that no face
  // is squeezed down to where round-off (a later rotation) could flip it.
  std::vector<char> keep_unflipped(mesh.triangles.size());
  std::vector<double> area_floor(mesh.triangles.size(), 0.0);
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const double area = flat_signed_area(p, mesh.triangles[f]);
    keep_unflipped[f] = area > 0;
    const auto& fe = topo.face_edges[f];
    const double scale = (rest_lengths[fe[0]] + rest_lengths[fe[1]] + rest_lengths[fe[2]]) / 3.0;
    area_floor[f] = std::min(1e-8 * scale * scale, 0.5 * area);
  }
  const int crossings_before = options.keep_boundary_simple ? check_pattern(mesh, topo, p).boundary_crossings : 0;
  auto flips_any = [&](const std::vector<Vec2>& q) {
    for (size_t f = 0; f < mesh.triangles.size(); ++f)
      if (keep_unflipped[f] && flat_signed_area(q, mesh.triangles[f]) <= area_floor[f]) return true;
    return options.keep_boundary_simple && check_pattern(mesh, topo, q).boundary_crossings > crossings_before;
  };

  double energy = result.energy_before;
  flatten_detail::SpdSolver solver;
  // Damping relative to the Gauss-Newton matrix's diagonal scale (1 / l0^2 per edge): enough to
  // remove the three rigid motions from the null space, far too small to slow the convergence.
  double max_inv_l2 = 0.0;
  for (double l : rest_lengths) max_inv_l2 = std::max(max_inv_l2, 1.0 / (l * l));
  const double base_damping = 1e-10 * max_inv_l2;
  double damping = base_damping;
  std::vector<Triplet> triplets;
  Eigen::VectorXd gradient(2 * nv);
  std::vector<Vec2> trial(p.size());

  result.stop_reason = "max_iterations reached";
  while (true) {
    if (max_residual(topo, p, rest_lengths) <= options.residual_tolerance) {
      result.converged = true;
      result.stop_reason = "every length residual below tolerance";
      break;
    }
    if (result.iterations >= options.max_iterations) break;

    // J^T J and J^T r, J the Jacobian of r_e = (|p_i - p_j| - l0) / l0.
    triplets.clear();
    triplets.reserve(static_cast<size_t>(ne) * 16 + 2 * nv);
    gradient.setZero();
    for (int e = 0; e < ne; ++e) {
      const int i = topo.edges[e][0], j = topo.edges[e][1];
      const Vec2 d = p[i] - p[j];
      const double len = d.norm();
      // A zero-length edge still enters the matrix (as zeros) so that its pattern never changes.
      const Vec2 u = len > 0 ? Vec2(d / (len * rest_lengths[e])) : Vec2::Zero();  // d r_e / d p_i
      const double r = (len - rest_lengths[e]) / rest_lengths[e];
      for (int a = 0; a < 2; ++a) {
        gradient[2 * i + a] += u[a] * r;
        gradient[2 * j + a] -= u[a] * r;
        for (int b = 0; b < 2; ++b) {
          const double h = u[a] * u[b];
          // Lower triangle only (the solver reads Lower).
          if (2 * i + a >= 2 * i + b) triplets.emplace_back(2 * i + a, 2 * i + b, h);
          if (2 * j + a >= 2 * j + b) triplets.emplace_back(2 * j + a, 2 * j + b, h);
          if (2 * i + a >= 2 * j + b) triplets.emplace_back(2 * i + a, 2 * j + b, -h);
          if (2 * j + a >= 2 * i + b) triplets.emplace_back(2 * j + a, 2 * i + b, -h);
        }
      }
    }
    for (int k = 0; k < 2 * nv; ++k) triplets.emplace_back(k, k, damping);
    SparseMatrix h(2 * nv, 2 * nv);
    h.setFromTriplets(triplets.begin(), triplets.end());
    if (!solver.factorize(h)) {
      damping *= 100.0;
      if (damping > 1e6 * max_inv_l2) {
        result.stop_reason = "Gauss-Newton matrix not positive definite";
        break;
      }
      continue;
    }
    const Eigen::VectorXd step = solver.solve(-gradient);

    // The largest step before a kept face reaches its area floor (Smith and Schaefer 2015): each
    // face's area along the step is a quadratic in t; start from 0.9 of its first root, so the
    // halvings below are rarely needed for flips, only for the energy.
    double t_max = 1.0 / 0.9;
    for (size_t f = 0; f < mesh.triangles.size(); ++f) {
      if (!keep_unflipped[f]) continue;
      const auto& t = mesh.triangles[f];
      const Vec2 u = p[t[1]] - p[t[0]], w = p[t[2]] - p[t[0]];
      const Vec2 du = Vec2(step[2 * t[1]] - step[2 * t[0]], step[2 * t[1] + 1] - step[2 * t[0] + 1]);
      const Vec2 dw = Vec2(step[2 * t[2]] - step[2 * t[0]], step[2 * t[2] + 1] - step[2 * t[0] + 1]);
      auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
      // 2 A(t) = c0 + c1 t + c2 t^2, to stay above 2 * floor.
      const double c0 = cross(u, w) - 2.0 * area_floor[f], c1 = cross(u, dw) + cross(du, w), c2 = cross(du, dw);
      double root = std::numeric_limits<double>::infinity();
      if (std::abs(c2) < 1e-300) {
        if (c1 < 0) root = -c0 / c1;
      } else {
        const double disc = c1 * c1 - 4.0 * c2 * c0;
        if (disc >= 0) {
          const double sq = std::sqrt(disc);
          // Numerically stable roots of c2 t^2 + c1 t + c0.
          const double q = -0.5 * (c1 + (c1 >= 0 ? sq : -sq));
          for (double r : {q / c2, q != 0 ? c0 / q : std::numeric_limits<double>::infinity()})
            if (r > 0) root = std::min(root, r);
        }
      }
      t_max = std::min(t_max, root);
    }
    // Back off: halve until E decreases and no kept face flips.
    double scale = std::min(1.0, 0.9 * t_max);
    bool accepted = false;
    double trial_energy = energy;
    for (int b = 0; b <= options.max_backoffs; ++b) {
      for (int v = 0; v < nv; ++v) trial[v] = p[v] + scale * Vec2(step[2 * v], step[2 * v + 1]);
      trial_energy = length_energy(topo, trial, rest_lengths);
      if (std::isfinite(trial_energy) && trial_energy < energy && !flips_any(trial)) {
        accepted = true;
        break;
      }
      ++result.backoffs;
      scale *= 0.5;
    }
    if (!accepted) {
      // The Gauss-Newton direction folds a triangle however short the step: turn towards the
      // gradient by damping more, and try again, until the damping dwarfs the matrix.
      damping *= 100.0;
      if (damping <= 1e4 * max_inv_l2) continue;
      result.converged = true;  // a local minimum under the no-flip constraint
      result.stop_reason = "no step lowers the energy without flipping a triangle";
      break;
    }
    damping = std::max(base_damping, damping / 10.0);
    const double decrease = energy - trial_energy;
    p.swap(trial);
    energy = trial_energy;
    ++result.iterations;
    if (decrease <= options.relative_decrease * (energy + decrease)) {
      result.converged = true;
      result.stop_reason = "the energy stopped decreasing";
      break;
    }
  }
  result.energy_after = energy;
  result.length_error_after = length_error(topo, p, rest_lengths);
  result.max_residual_after = max_residual(topo, p, rest_lengths);
  result.flipped_after = count_flipped(mesh, p);
  return result;
}

}  // namespace pattern
