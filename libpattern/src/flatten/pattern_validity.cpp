#include "pattern/flatten/pattern_validity.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pattern/flatten/layout_from_lengths.h"

namespace pattern {
namespace {

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& c) {  // c collinear with ab
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd touch or cross.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

}  // namespace

std::vector<Vec3> pattern_points(const std::vector<Vec2>& flat) {
  std::vector<Vec3> points(flat.size());
  for (size_t v = 0; v < flat.size(); ++v) points[v] = Vec3(flat[v].x(), flat[v].y(), 0.0);
  return points;
}

PatternValidity check_pattern(const TriangleMesh& mesh, const Topology& topo, const std::vector<Vec2>& flat) {
  PatternValidity result;
  for (const auto& p : flat)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) ++result.non_finite_positions;
  for (const auto& p : pattern_points(flat)) result.max_abs_z = std::max(result.max_abs_z, std::abs(p.z()));
  for (const auto& t : mesh.triangles)
    if (!(flat_signed_area(flat, t) > 0)) ++result.flipped_triangles;
  if (result.non_finite_positions > 0) return result;
  result.boundary_crossings = static_cast<int>(boundary_crossing_pairs(topo, flat).size());
  return result;
}

std::vector<BoundaryCrossing> boundary_crossing_pairs(const Topology& topo, const std::vector<Vec2>& flat) {
  std::vector<BoundaryCrossing> crossings;
  for (const Vec2& p : flat)
    if (!p.allFinite()) return crossings;  // no order to sweep in (check_pattern counts them apart)
  // Sweep over x: segments sorted by their left end; only pairs whose x ranges overlap are tested.
  struct Segment {
    int a, b;
    double lo, hi;
  };
  std::vector<Segment> segments;
  for (const auto& loop : topo.boundary_loops)
    for (size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], b = loop[(k + 1) % loop.size()];
      segments.push_back({a, b, std::min(flat[a].x(), flat[b].x()), std::max(flat[a].x(), flat[b].x())});
    }
  std::vector<int> order(segments.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return segments[i].lo != segments[j].lo ? segments[i].lo < segments[j].lo : i < j;
  });
  for (size_t i = 0; i < order.size(); ++i) {
    const Segment& s = segments[order[i]];
    for (size_t j = i + 1; j < order.size() && segments[order[j]].lo <= s.hi; ++j) {
      const Segment& t = segments[order[j]];
      if (s.a == t.a || s.a == t.b || s.b == t.a || s.b == t.b) continue;
      if (segments_meet(flat[s.a], flat[s.b], flat[t.a], flat[t.b])) crossings.push_back({{{s.a, s.b}}, {{t.a, t.b}}});
    }
  }
  return crossings;
}

std::vector<SeamLengthCheck> check_seam_lengths(const Garment& garment, const std::vector<const std::vector<Vec2>*>& layouts,
                                                double tolerance) {
  std::vector<SeamLengthCheck> checks;
  auto side_length = [&](const Seam::Side& side) {
    const auto& flat = *layouts[side.piece];
    const auto& topo = garment.pieces[side.piece].topology;
    double sum = 0.0;
    for (int e : side.edges) sum += (flat[topo.edges[e][0]] - flat[topo.edges[e][1]]).norm();
    return sum;
  };
  for (const auto& seam : garment.seams) {
    const int pa = seam.side_a.piece, pb = seam.side_b.piece;
    if (pa < 0 || pb < 0 || pa >= static_cast<int>(layouts.size()) || pb >= static_cast<int>(layouts.size()) ||
        !layouts[pa] || !layouts[pb])
      continue;
    SeamLengthCheck c;
    c.seam = seam.name;
    c.length_a = side_length(seam.side_a);
    c.length_b = side_length(seam.side_b);
    const double scale = std::max(c.length_a, c.length_b);
    c.relative_difference = scale > 0 ? std::abs(c.length_a - c.length_b) / scale : 0.0;
    c.equal = c.relative_difference <= tolerance;
    checks.push_back(c);
  }
  return checks;
}

}  // namespace pattern
