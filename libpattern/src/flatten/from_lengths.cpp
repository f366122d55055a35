#include "pattern/flatten/from_lengths.h"

#include <Eigen/Dense>
#include <cmath>

#include "pattern/flatten/baseline.h"
#include "pattern/flatten/pattern_metrics.h"

namespace pattern {

void make_upright(const TriangleMesh& mesh, std::vector<Vec2>& flat, const Vec3& up) {
  std::vector<char> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  // The height up . x = a . p + c in least squares over the used vertices, centred for conditioning.
  Vec2 centre = Vec2::Zero();
  double z0 = 0.0;
  int n = 0;
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      centre += flat[v];
      z0 += up.dot(mesh.positions[v]);
      ++n;
    }
  if (n < 3) return;
  centre /= n;
  z0 /= n;
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      const Vec2 d = flat[v] - centre;
      m += d * d.transpose();
      r += d * (up.dot(mesh.positions[v]) - z0);
    }
  const Eigen::Vector2d a = m.ldlt().solve(r);
  if (a.allFinite() && a.norm() > 1e-9) {  // dz per mm of pattern
    const double angle = std::atan2(1.0, 0.0) - std::atan2(a.y(), a.x());
    const double c = std::cos(angle), s = std::sin(angle);
    for (auto& p : flat) p = Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  }
  move_to_origin(mesh, flat);
}

FlattenResult flatten_from_lengths(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                                   const FlattenOptions& options) {
  FlattenResult result;
  result.layout = layout_from_lengths(mesh, topo, rest_lengths, options.layout);
  const PatternValidity layout_validity = check_pattern(mesh, topo, result.layout.positions);
  if (options.refine_enabled) {
    std::vector<Vec2> start = result.layout.positions;
    if (options.tutte_fallback && topo.is_disk() && !layout_validity.valid())
      result.started_from_tutte = tutte_layout(mesh, topo, rest_lengths, start) == 1;
    result.refine = refine_layout(mesh, topo, rest_lengths, start, options.refine);
    result.positions = result.refine.positions;
  } else {
    result.positions = result.layout.positions;
  }
  if (options.upright) {
    // A rigid motion changes no length, but round-off could flip a sliver: keep it only if not.
    std::vector<Vec2> turned = result.positions;
    make_upright(mesh, turned, options.up);
    if (check_pattern(mesh, topo, turned).flipped_triangles <= check_pattern(mesh, topo, result.positions).flipped_triangles)
      result.positions.swap(turned);
  }
  result.validity = check_pattern(mesh, topo, result.positions);
  result.length_error = length_error(topo, result.positions, rest_lengths);
  // Only where the pattern misses its lengths: a layout whose boundary only touches itself
  // (1e-11 from valid) is refined into an exact valid one (three tights pieces at 16 mm).
  if (options.propose_cut && result.length_error > 1e-9 && result.layout.length_error <= 1e-9 && topo.is_disk() &&
      layout_validity.boundary_crossings > 0)
    result.overlap_cut = propose_overlap_cut(mesh, topo, rest_lengths, result.layout.positions);
  return result;
}

}  // namespace pattern
