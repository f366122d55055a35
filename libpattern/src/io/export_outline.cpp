#include "pattern/io/export_outline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "pattern/flatten/layout_from_lengths.h"

namespace pattern {
namespace {

Vec2 left_of(const Vec2& t) { return Vec2(-t.y(), t.x()); }

Vec2 unit(const Vec2& v) {
  const double n = v.norm();
  return n > 0 ? Vec2(v / n) : Vec2(Vec2::Zero());
}

}  // namespace

double name_height(const PatternOutline& outline, const std::string& text) {
  const Vec2& c = outline.name_at;
  const double room_x = 2 * std::min(c.x() - outline.lo.x(), outline.hi.x() - c.x());
  const double room_y = 2 * std::min(c.y() - outline.lo.y(), outline.hi.y() - c.y());
  // Characters, not bytes: UTF-8 continuation bytes are 10xxxxxx.
  const auto chars = std::count_if(text.begin(), text.end(), [](char ch) { return (static_cast<unsigned char>(ch) & 0xC0) != 0x80; });
  const double fit = std::min(room_x / (0.6 * static_cast<double>(std::max<std::ptrdiff_t>(chars, 1))), room_y);
  return std::clamp(std::isfinite(fit) ? fit : 8.0, 2.0, 8.0);
}

PatternOutline pattern_outline(const Garment& garment, int piece_index, const std::vector<Vec2>& flat,
                               const OutlineOptions& options) {
  const Piece& piece = garment.pieces[piece_index];
  const Topology& topo = piece.topology;
  PatternOutline out;

  // Where each boundary vertex sits in its loop, for tangents.
  std::map<int, std::pair<int, int>> loop_position;
  for (size_t l = 0; l < topo.boundary_loops.size(); ++l)
    for (size_t k = 0; k < topo.boundary_loops[l].size(); ++k)
      loop_position[topo.boundary_loops[l][k]] = {static_cast<int>(l), static_cast<int>(k)};
  auto inward = [&](int v) {
    const auto it = loop_position.find(v);
    if (it == loop_position.end()) return Vec2(Vec2::Zero());
    const auto& loop = topo.boundary_loops[it->second.first];
    const int n = static_cast<int>(loop.size()), k = it->second.second;
    const Vec2 t = unit(flat[loop[(k + 1) % n]] - flat[loop[(k + n - 1) % n]]);
    return left_of(t);  // faces are counter-clockwise: the piece lies left of its boundary loops
  };

  for (const auto& loop : topo.boundary_loops) {
    Polyline2 sew{{}, true}, cut{{}, true};
    const int n = static_cast<int>(loop.size());
    for (int k = 0; k < n; ++k) {
      const Vec2& p = flat[loop[k]];
      sew.points.push_back(p);
      if (options.seam_allowance <= 0) {
        cut.points.push_back(p);
        continue;
      }
      // Mitred outward offset, the mitre limited to three times the allowance.
      const Vec2 n_prev = -left_of(unit(p - flat[loop[(k + n - 1) % n]]));
      const Vec2 n_next = -left_of(unit(flat[loop[(k + 1) % n]] - p));
      Vec2 m = unit(n_prev + n_next);
      if (m.isZero()) m = n_next;
      const double c = std::max(m.dot(n_next), 1.0 / 3.0);
      cut.points.push_back(p + (options.seam_allowance / c) * m);
    }
    out.sew_line.push_back(std::move(sew));
    out.cut_line.push_back(std::move(cut));
  }

  for (const auto& seam : garment.seams) {
    const Seam::Side* sides[2] = {&seam.side_a, &seam.side_b};
    // Matching points: indices along the seam where the 3D length of side a passes a multiple
    // of the spacing, and both ends; side_a.vertices[i] is sewn to side_b.vertices[i].
    std::vector<int> marks;
    {
      const Seam::Side& a = seam.side_a;
      if (a.piece >= 0 && !a.vertices.empty()) {
        const auto& mesh = garment.pieces[a.piece].mesh;
        const int count = static_cast<int>(a.vertices.size());
        marks.push_back(0);
        double run = 0.0, next = options.notch_spacing;
        for (int i = 1; i < count; ++i) {
          run += (mesh.positions[a.vertices[i]] - mesh.positions[a.vertices[i - 1]]).norm();
          if (options.notch_spacing > 0 && run >= next && i < count - 1) {
            marks.push_back(i);
            while (next <= run) next += options.notch_spacing;
          }
        }
        if (count > 1) marks.push_back(count - 1);
      }
    }
    for (int s = 0; s < 2; ++s) {
      const Seam::Side& side = *sides[s];
      if (side.piece != piece_index || side.vertices.empty()) continue;
      const Seam::Side& other = *sides[1 - s];
      SeamRun run;
      run.seam = seam.name;
      run.label = seam.name;
      if (other.piece >= 0 && other.piece != piece_index) run.label += " to " + garment.pieces[other.piece].name;
      for (int v : side.vertices) run.points.push_back(flat[v]);
      if (side.vertices.size() == side.edges.size() && !side.vertices.empty()) run.points.push_back(flat[side.vertices[0]]);
      // Label beside the middle of the run, along it, a little inside. "Inside" comes from the
      // boundary loop, since a side's vertex order may run against its loop.
      double total = 0.0;
      for (size_t i = 1; i < run.points.size(); ++i) total += (run.points[i] - run.points[i - 1]).norm();
      double walked = 0.0;
      for (size_t i = 1; i < run.points.size(); ++i) {
        const double step = (run.points[i] - run.points[i - 1]).norm();
        if (walked + step >= 0.5 * total && step > 0) {
          const double f = (0.5 * total - walked) / step;
          const Vec2 t = unit(run.points[i] - run.points[i - 1]);
          Vec2 in = left_of(t);
          const int v = side.vertices[std::min(i, side.vertices.size() - 1)];
          if (in.dot(inward(v)) < 0) in = -in;
          run.label_at = run.points[i - 1] + f * (run.points[i] - run.points[i - 1]) + (options.notch_length + 3.0) * in;
          run.label_angle = std::atan2(t.y(), t.x());
          break;
        }
        walked += step;
      }
      for (int i : marks) {
        if (i >= static_cast<int>(side.vertices.size())) continue;
        const int v = side.vertices[i];
        out.notches.push_back({flat[v], flat[v] + options.notch_length * inward(v)});
      }
      out.seams.push_back(std::move(run));
    }
  }

  // Name at the area centroid.
  double area = 0.0;
  Vec2 centroid = Vec2::Zero();
  for (const auto& t : piece.mesh.triangles) {
    const double a = std::abs(flat_signed_area(flat, t));
    area += a;
    centroid += a * (flat[t[0]] + flat[t[1]] + flat[t[2]]) / 3.0;
  }
  out.name_at = area > 0 ? Vec2(centroid / area) : Vec2(Vec2::Zero());

  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& loop : out.cut_line)
    for (const auto& p : loop.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  for (const auto& t : piece.mesh.triangles)
    for (int v : t) {
      lo = lo.cwiseMin(flat[v]);
      hi = hi.cwiseMax(flat[v]);
    }
  if (!std::isfinite(lo.x())) lo = hi = Vec2::Zero();
  out.lo = lo;
  out.hi = hi;
  return out;
}

}  // namespace pattern
