#include "pattern/solve/cetm.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>

#include "pattern/format.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/sparse_cholesky.h"

namespace pattern {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr double two_pi = 2.0 * std::numbers::pi;

}  // namespace

CetmResult conformal_flatten(const RelaxModel& model, const std::vector<double>& base, int max_iterations,
                             double tolerance) {
  const Garment& g = *model.garment;
  const int np = static_cast<int>(g.pieces.size());
  // Unknowns: the interior vertices (angle rows that are interior), in row order.
  std::vector<int> unknown_of_row(model.angle_rows.size(), -1);
  std::vector<std::vector<int>> unknown_of_vertex(np);
  for (int p = 0; p < np; ++p) unknown_of_vertex[p].assign(g.pieces[p].mesh.vertex_count(), -1);
  int n = 0;
  for (size_t r = 0; r < model.angle_rows.size(); ++r)
    if (model.angle_rows[r].interior) {
      unknown_of_row[r] = n;
      unknown_of_vertex[model.angle_rows[r].piece][model.angle_rows[r].vertex] = n;
      ++n;
    }
  // The two ends of every bar, as unknowns (-1 for boundary vertices).
  std::vector<std::array<int, 2>> bar_ends(model.bar_count);
  for (int p = 0; p < np; ++p) {
    const Topology& t = g.pieces[p].topology;
    for (int e = 0; e < t.edge_count(); ++e)
      bar_ends[model.bar_offset[p] + e] = {unknown_of_vertex[p][t.edges[e][0]], unknown_of_vertex[p][t.edges[e][1]]};
  }
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  auto lengths_of = [&](const Eigen::VectorXd& uu) {
    std::vector<double> l(model.bar_count);
    for (int b = 0; b < model.bar_count; ++b) {
      double s = 0;
      for (int k = 0; k < 2; ++k)
        if (bar_ends[b][k] >= 0) s += uu[bar_ends[b][k]];
      l[b] = std::exp(0.5 * s) * base[b];
    }
    return l;
  };
  auto defects = [&](const std::vector<double>& l) {
    const auto sums = relaxed_angle_sums(model, l);
    Eigen::VectorXd f(n);
    for (size_t r = 0; r < model.angle_rows.size(); ++r)
      if (unknown_of_row[r] >= 0) f[unknown_of_row[r]] = sums[r] - two_pi;
    return f;
  };
  CetmResult out;
  std::vector<double> l = lengths_of(u);
  Eigen::VectorXd f = defects(l);
  SparseCholesky chol;
  for (int it = 0; it < max_iterations && n > 0; ++it) {
    out.iterations = it;
    if (f.lpNorm<Eigen::Infinity>() <= tolerance) break;
    // d(angle sum_i)/d u_j = -1/2 L_ij (cotan Laplacian of the current lengths): assemble
    // 1/2 L = sum over faces of the cot weights.
    std::vector<Eigen::Triplet<double>> t;
    for (size_t face = 0; face < model.face_bars.size(); ++face) {
      const auto& fb = model.face_bars[face];
      // The vertex opposite bar fb[k] is corner k; bar fb[k] joins the other two corners.
      int piece = 0;
      while (model.face_offset[piece + 1] <= static_cast<int>(face)) ++piece;
      const auto& tri = g.pieces[piece].mesh.triangles[face - model.face_offset[piece]];
      for (int k = 0; k < 3; ++k) {
        const double a = l[fb[k]], b = l[fb[(k + 1) % 3]], c = l[fb[(k + 2) % 3]];
        const double angle = angle_from_lengths(a, b, c);
        const double w = 0.5 / std::tan(std::max(angle, 1e-8));  // half cot of the corner opposite bar k
        const int i = unknown_of_vertex[piece][tri[(k + 1) % 3]], j = unknown_of_vertex[piece][tri[(k + 2) % 3]];
        if (i >= 0) t.emplace_back(i, i, 0.5 * w);
        if (j >= 0) t.emplace_back(j, j, 0.5 * w);
        if (i >= 0 && j >= 0) {
          t.emplace_back(i, j, -0.5 * w);
          t.emplace_back(j, i, -0.5 * w);
        }
      }
    }
    SpMat lap(n, n);
    lap.setFromTriplets(t.begin(), t.end());
    for (int i = 0; i < n; ++i) lap.coeffRef(i, i) += 1e-12;
    lap.makeCompressed();
    if (!chol.try_factorize(lap)) break;
    // f(u + d) ~ f - (1/2 L) d = 0.
    const Eigen::VectorXd d = chol.solve(f);
    double alpha = 1.0;
    const double f0 = f.squaredNorm();
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      const Eigen::VectorXd trial = u + alpha * d;
      const std::vector<double> lt = lengths_of(trial);
      const Eigen::VectorXd ft = defects(lt);
      if (ft.allFinite() && ft.squaredNorm() < f0) {
        u = trial;
        l = lt;
        f = ft;
        break;
      }
    }
  }
  out.lengths = l;
  out.max_defect = n > 0 ? f.lpNorm<Eigen::Infinity>() : 0.0;
  out.converged = out.max_defect <= tolerance * 10;
  return out;
}

TensileFlatResult tensile_conformal_flatten(const RelaxModel& model, const std::vector<double>& strains) {
  TensileFlatResult out;
  const int nb = model.bar_count;
  std::vector<double> rest(nb);
  for (int b = 0; b < nb; ++b) rest[b] = model.lengths[b] / (1.0 + strains[b]);
  const CetmResult flat = conformal_flatten(model, rest, 100);
  if (!flat.converged) {
    out.failure = "the conformal flattening did not converge (largest angle defect " + format_number(flat.max_defect) +
                  " rad)";
    return out;
  }
  std::vector<double> l0 = flat.lengths;
  const int np = static_cast<int>(model.bar_offset.size()) - 1;
  for (int p = 0; p < np; ++p) {
    double shrink = 1.0;
    bool has_sewn = false;
    for (int b = model.bar_offset[p]; b < model.bar_offset[p + 1]; ++b) {
      if (!std::isfinite(l0[b]) || !(l0[b] > 0)) {
        out.failure = "the conformal flattening gave bar " + std::to_string(b) + " a length of " + format_number(l0[b]);
        return out;
      }
      shrink = std::min(shrink, model.lengths[b] / l0[b]);
      has_sewn |= model.sewn[b] != 0;
    }
    // A compression within round-off is clamped; a real one can only be undone by shrinking.
    if (shrink >= 1.0 - 1e-12) continue;
    if (has_sewn) {
      out.failure = "piece '" + model.garment->pieces[p].name + "' has sewn bars and its flattening lengthens bars by up to " +
                    format_number(1.0 / shrink - 1.0) + " of their 3D length";
      return out;
    }
    for (int b = model.bar_offset[p]; b < model.bar_offset[p + 1]; ++b) l0[b] *= shrink;
    ++out.scaled_pieces;
  }
  for (const auto& fb : model.face_bars) {
    const double a = l0[fb[0]], b = l0[fb[1]], c = l0[fb[2]];
    if (!(a < b + c && b < a + c && c < a + b)) {
      out.failure = "the conformal flattening broke the triangle inequality";
      return out;
    }
  }
  out.strains.resize(nb);
  for (int b = 0; b < nb; ++b) out.strains[b] = std::max(0.0, model.lengths[b] / l0[b] - 1.0);
  return out;
}

}  // namespace pattern
