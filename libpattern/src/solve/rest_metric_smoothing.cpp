#include "pattern/solve/rest_metric_smoothing.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "pattern/error.h"

namespace pattern {
namespace {

// A triangle's map from l0_k^2 (k its corners' opposite bars) to its rest metric's
// components (G11, G12, G22), in the pair's unfolded frame: corner k at `corner_2d[k]`.
std::optional<Eigen::Matrix3d> metric_from_squared_lengths(const std::array<Eigen::Vector2d, 3>& corner_2d) {
  Eigen::Matrix3d m;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d d = corner_2d[(k + 2) % 3] - corner_2d[(k + 1) % 3];
    m.row(k) << d.x() * d.x(), 2.0 * d.x() * d.y(), d.y() * d.y();
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
  if (!lu.isInvertible()) return std::nullopt;
  return lu.inverse();
}

}  // namespace

RestMetricSmoothing build_rest_metric_smoothing(const RelaxModel& model, double weight) {
  if (!(weight >= 0) || !std::isfinite(weight))
    throw Error(ErrorCode::bad_usage, "rest metric smoothing weight " + std::to_string(weight) + " is not a non-negative number",
                "give a non-negative weight, e.g. 0.1, or 0 for none");
  RestMetricSmoothing out;
  if (weight == 0 || model.garment == nullptr) return out;
  const Garment& garment = *model.garment;
  const bool membrane = model.pressure_model == PressureModel::membrane;
  const double k = garment.material.stiffness;
  const double sqrt2 = std::sqrt(2.0);
  for (size_t p = 0; p < garment.pieces.size(); ++p) {
    const Piece& piece = garment.pieces[p];
    const Topology& topo = piece.topology;
    const auto& pos = piece.mesh.positions;
    for (int e = 0; e < topo.edge_count(); ++e) {
      if (topo.is_boundary_edge(e)) continue;
      const int va = topo.edges[e][0], vb = topo.edges[e][1];
      const Vec3 a = pos[va], along = pos[vb] - a;
      const double len = along.norm();
      if (!(len > 0)) continue;
      const Vec3 x = along / len;
      std::array<Eigen::Matrix3d, 2> inverse;
      std::array<std::array<int, 3>, 2> bars;
      double area = 0;
      bool ok = true;
      for (int s = 0; s < 2 && ok; ++s) {
        const int f = topo.edge_faces[e][s];
        const auto& tri = piece.mesh.triangles[f];
        const Vec3 c = pos[tri[topo.edge_opposite_corner[e][s]]] - a;
        const Vec3 across = c - c.dot(x) * x;
        const double height = across.norm();
        area += 0.5 * len * height;
        if (!(height > 1e-3 * len)) {
          ok = false;
          break;
        }
        // Unfolded: the first triangle above the bar, the second below it.
        const Eigen::Vector2d c2(c.dot(x), s == 0 ? height : -height);
        std::array<Eigen::Vector2d, 3> corner_2d;
        for (int q = 0; q < 3; ++q)
          corner_2d[q] = tri[q] == va ? Eigen::Vector2d(0, 0) : tri[q] == vb ? Eigen::Vector2d(len, 0) : c2;
        const auto inv = metric_from_squared_lengths(corner_2d);
        if (!inv) ok = false;
        else inverse[s] = *inv;
        bars[s] = model.face_bars[model.face_offset[p] + f];
      }
      if (!ok) continue;
      const double h = std::sqrt(area / 2.0);
      const double w = weight * (membrane ? 1000.0 * k / h : 1.0);
      RestMetricSmoothing::Pair pair;
      pair.bars[0] = model.bar_offset[p] + e;
      // The two triangles' other four bars: a bar in both (two triangles sharing two bars)
      // takes two slots, whose terms add up as they should.
      int next = 1;
      for (int s = 0; s < 2; ++s)
        for (int q = 0; q < 3; ++q) {
          const int bar = bars[s][q];
          int slot = 0;
          if (bar != pair.bars[0]) pair.bars[slot = next++] = bar;
          const double l2 = model.lengths[bar] * model.lengths[bar];
          const double sign = s == 0 ? 1.0 : -1.0;
          for (int c = 0; c < 3; ++c)
            pair.coeffs[slot][c] += sign * w * (c == 1 ? sqrt2 : 1.0) * inverse[s](c, q) * l2;
        }
      out.pairs.push_back(pair);
    }
  }
  return out;
}

NonlinearRows rest_metric_rows(const RestMetricSmoothing& smoothing, const Eigen::VectorXd& eps, int bar_count,
                               bool jacobian) {
  const int n = static_cast<int>(smoothing.pairs.size());
  NonlinearRows out;
  out.residual = Eigen::VectorXd::Zero(3 * n);
  std::vector<Eigen::Triplet<double>> triplets;
  if (jacobian) triplets.reserve(15 * static_cast<size_t>(n));
  // phi = l0^2 / l^2 = (1 + eps)^-2 of the pair's bars; a strain at or below -1 has no rest
  // length. The rows sum c (phi - 1), whose constant part sum c vanishes (both triangles' metric
  // is the identity at eps = 0) but not in rounding: a piece at eps = 0 must read a zero
  // objective and gradient exactly, or its stationarity is measured against rounding (1e211 on a
  // free, nearly developable cylinder, which then took 460 iterations).
  const auto phi_of = [&](int bar) {
    const double one_plus = 1.0 + eps[bar];
    return one_plus > 0 ? 1.0 / (one_plus * one_plus) : std::numeric_limits<double>::quiet_NaN();
  };
  for (int i = 0; i < n; ++i) {
    const RestMetricSmoothing::Pair& pair = smoothing.pairs[i];
    for (int j = 0; j < 5; ++j) {
      const double e = eps[pair.bars[j]];
      const double phi = phi_of(pair.bars[j]);
      const double phi_minus_one = -e * (2.0 + e) * phi;
      const double dphi = -2.0 * phi / (1.0 + e);
      for (int c = 0; c < 3; ++c) {
        out.residual[3 * i + c] += pair.coeffs[j][c] * phi_minus_one;
        if (jacobian) triplets.emplace_back(3 * i + c, pair.bars[j], pair.coeffs[j][c] * dphi);
      }
    }
  }
  out.value = 0.5 * out.residual.squaredNorm();
  if (jacobian) {
    out.jacobian = Eigen::SparseMatrix<double>(3 * n, bar_count);
    out.jacobian.setFromTriplets(triplets.begin(), triplets.end());
    // Each row is a sum of one-bar functions, so sum_i r_i Hess(r_i) is diagonal:
    // r_i c_ij phi''(eps_j), phi'' = 6 (1 + eps)^-4.
    out.curvature = Eigen::VectorXd::Zero(bar_count);
    for (int i = 0; i < n; ++i) {
      const RestMetricSmoothing::Pair& pair = smoothing.pairs[i];
      for (int j = 0; j < 5; ++j) {
        const double phi = phi_of(pair.bars[j]);
        const double ddphi = 6.0 * phi * phi;
        for (int c = 0; c < 3; ++c) out.curvature[pair.bars[j]] += out.residual[3 * i + c] * pair.coeffs[j][c] * ddphi;
      }
    }
  }
  return out;
}

}  // namespace pattern
