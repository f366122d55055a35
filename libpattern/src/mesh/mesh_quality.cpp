#include "pattern/mesh/mesh_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pattern/mesh/geometry.h"

namespace pattern {
namespace {

constexpr double degrees = 180.0 / std::numbers::pi;
// Large but finite, so that no figure of a degenerate mesh is infinite.
constexpr double degenerate_aspect = 1e12;

}  // namespace

double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double lmax = std::max({la, lb, lc});
  if (!(area > 0.0) || !(lmax > 0.0)) return degenerate_aspect;
  const double ratio = lmax * (la + lb + lc) / (4.0 * std::sqrt(3.0) * area);
  return std::min(ratio, degenerate_aspect);
}

MeshQuality measure_quality(const TriangleMesh& mesh, const Topology& topo, const QualityTarget& target) {
  MeshQuality q;
  q.aspect_bin_edges = {1.0, 1.1, 1.2, 1.3, 1.5, 2.0, 3.0};
  q.aspect_counts.assign(q.aspect_bin_edges.size(), 0);
  q.faces = mesh.face_count();
  q.edges = topo.edge_count();

  const std::vector<double> lengths = edge_lengths(mesh, topo);
  if (!lengths.empty()) {
    q.edge_min = *std::min_element(lengths.begin(), lengths.end());
    q.edge_max = *std::max_element(lengths.begin(), lengths.end());
    double sum = 0.0;
    for (double l : lengths) sum += l;
    q.edge_mean = sum / static_cast<double>(lengths.size());
    double var = 0.0;
    for (double l : lengths) var += (l - q.edge_mean) * (l - q.edge_mean);
    q.edge_stddev = std::sqrt(var / static_cast<double>(lengths.size()));
    q.edge_spread = q.edge_min > 0.0 ? q.edge_max / q.edge_min : degenerate_aspect;
  }
  if (q.faces == 0) return q;

  const auto angles = corner_angles(topo, lengths);
  q.min_angle_deg = 180.0;
  double sum_min = 0.0, sum_aspect = 0.0;
  int within = 0;
  for (int f = 0; f < q.faces; ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const double aspect = triangle_aspect_ratio(a, b, c);
    const bool degenerate = aspect >= degenerate_aspect;
    double fmin = degenerate ? 0.0 : std::min({angles[f][0], angles[f][1], angles[f][2]}) * degrees;
    double fmax = degenerate ? 180.0 : std::max({angles[f][0], angles[f][1], angles[f][2]}) * degrees;
    q.min_angle_deg = std::min(q.min_angle_deg, fmin);
    q.max_angle_deg = std::max(q.max_angle_deg, fmax);
    sum_min += fmin;
    if (fmin < target.min_angle_deg) ++q.faces_below_min_angle;
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, aspect);
    sum_aspect += aspect;
    if (aspect <= target.max_aspect_ratio) ++within;
    int bin = static_cast<int>(q.aspect_bin_edges.size()) - 1;
    while (bin > 0 && aspect < q.aspect_bin_edges[bin]) --bin;
    ++q.aspect_counts[bin];
  }
  q.mean_angle_deg = sum_min / q.faces;
  q.mean_aspect_ratio = sum_aspect / q.faces;
  q.fraction_within_aspect = static_cast<double>(within) / q.faces;
  q.meets_target = q.faces_below_min_angle == 0 && q.fraction_within_aspect >= target.aspect_fraction;
  return q;
}

}  // namespace pattern
