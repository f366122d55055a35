#include "pattern/io/export_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "pattern/error.h"
#include "pattern/io/output_dir.h"
#include "pattern/mesh/geometry.h"
#include "pattern/units.h"

namespace pattern {
namespace {


void append_faces(std::string& out, const TriangleMesh& mesh, bool with_uv) {
  for (const auto& t : mesh.triangles) {
    out += 'f';
    for (int v : t) {
      const std::string i = std::to_string(v + 1);
      out += ' ';
      out += i;
      if (with_uv) {
        out += '/';
        out += i;
      }
    }
    out += '\n';
  }
}

void append_comment(std::string& out, const std::string& comment) {
  if (comment.empty()) return;
  size_t start = 0;
  while (start <= comment.size()) {
    const size_t end = comment.find('\n', start);
    out += "# " + comment.substr(start, end == std::string::npos ? std::string::npos : end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

}  // namespace

std::string mesh_obj(const TriangleMesh& mesh, const std::string& comment) {
  std::string out;
  append_comment(out, comment);
  out += "# units: mm\n";
  for (const auto& p : mesh.positions)
    out += "v " + full_precision(p.x()) + " " + full_precision(p.y()) + " " + full_precision(p.z()) + "\n";
  append_faces(out, mesh, false);
  return out;
}

std::string pattern_obj(const TriangleMesh& mesh, const std::vector<Vec2>& flat, const std::string& comment) {
  std::string out;
  append_comment(out, comment);
  out += "# units: mm; the pattern lies in z = 0, vertices and faces as in mesh.obj\n";
  for (const auto& p : flat) out += "v " + full_precision(p.x()) + " " + full_precision(p.y()) + " 0\n";
  append_faces(out, mesh, false);
  return out;
}

std::string pattern_uv_obj(const TriangleMesh& mesh, const std::vector<Vec2>& flat) {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& t : mesh.triangles)
    for (int v : t) {
      lo = lo.cwiseMin(flat[v]);
      hi = hi.cwiseMax(flat[v]);
    }
  double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (!(side > 0) || !std::isfinite(side)) {
    side = 1.0;
    lo = Vec2::Zero();
  }
  std::string out = "# units: mm; texture coordinates = (pattern - (" + full_precision(lo.x()) + ", " +
                    full_precision(lo.y()) + ")) / " + full_precision(side) + " mm\n";
  for (const auto& p : mesh.positions)
    out += "v " + full_precision(p.x()) + " " + full_precision(p.y()) + " " + full_precision(p.z()) + "\n";
  for (const auto& p : flat) {
    const Vec2 uv = (p - lo) / side;
    out += "vt " + full_precision(uv.x()) + " " + full_precision(uv.y()) + "\n";
  }
  append_faces(out, mesh, true);
  return out;
}

std::string edges_csv(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                      const std::vector<double>& strains, const std::vector<EdgeKind>& kinds) {
  const auto lengths = edge_lengths(mesh, topo);
  std::string out = "v0,v1,length,rest_length,strain,kind\n";
  for (int e = 0; e < topo.edge_count(); ++e) {
    out += std::to_string(topo.edges[e][0]) + "," + std::to_string(topo.edges[e][1]) + "," + full_precision(lengths[e]) +
           "," + full_precision(rest_lengths[e]) + "," + full_precision(strains[e]) + "," +
           std::string(to_string(kinds[e])) + "\n";
  }
  return out;
}

std::vector<double> vertex_strains(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& strains) {
  std::vector<double> out(mesh.positions.size(), 0.0);
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const int n = topo.vertex_edges.size(v);
    if (n == 0) continue;
    double sum = 0.0;
    for (const int* e = topo.vertex_edges.begin(v); e != topo.vertex_edges.end(v); ++e) sum += strains[*e];
    out[v] = sum / n;
  }
  return out;
}

Rgb strain_colour(double t) {
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  // Blue (slack) through cyan, green and yellow to red (most stretched).
  static constexpr std::array<std::array<double, 3>, 5> stops = {
      {{49, 54, 149}, {69, 171, 207}, {116, 196, 118}, {254, 224, 80}, {215, 48, 39}}};
  const double x = t * (stops.size() - 1);
  const int i = std::min(static_cast<int>(x), static_cast<int>(stops.size()) - 2);
  const double f = x - i;
  auto mix = [&](int c) { return static_cast<int>(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c]))); };
  return {mix(0), mix(1), mix(2)};
}

namespace {

// An ASCII PLY of `mesh`, per vertex x y z, red green blue and then `extra_properties` (their
// header lines); row(v) gives the vertex's colour and the text of its extra values.
template <class Row>
std::string coloured_ply(const TriangleMesh& mesh, const std::string& comment, const std::string& extra_properties,
                         Row row) {
  std::string out = "ply\nformat ascii 1.0\ncomment " + comment + "\n";
  out += "element vertex " + std::to_string(mesh.vertex_count()) +
         "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\n" +
         extra_properties;
  out += "element face " + std::to_string(mesh.face_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const auto& x = mesh.positions[v];
    const auto [c, values] = row(v);
    out += full_precision(x.x()) + " " + full_precision(x.y()) + " " + full_precision(x.z()) + " " +
           std::to_string(c.r) + " " + std::to_string(c.g) + " " + std::to_string(c.b) + " " + values + "\n";
  }
  for (const auto& t : mesh.triangles)
    out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return out;
}

}  // namespace

std::string strain_ply(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& strains, double lo,
                       double hi) {
  const auto per_vertex = vertex_strains(mesh, topo, strains);
  const double span = hi - lo;
  return coloured_ply(mesh,
                      "units mm; colour ramp from strain " + full_precision(lo) + " (blue) to " + full_precision(hi) +
                          " (red)",
                      "property double strain\n", [&](int v) {
                        return std::pair(strain_colour(span > 0 ? (per_vertex[v] - lo) / span : 0.5),
                                         full_precision(per_vertex[v]));
                      });
}

std::string pressure_ply(const TriangleMesh& mesh, const std::vector<std::optional<double>>& pressures, double lo_pa,
                         double hi_pa) {
  if (static_cast<int>(pressures.size()) != mesh.vertex_count())
    throw Error(ErrorCode::internal, "pressure_ply: one pressure per vertex expected", "report this as a bug");
  const double span = hi_pa - lo_pa;
  return coloured_ply(
      mesh,
      "units mm, Pa and mmHg (1 mmHg = " + full_precision(pascal_per_mmhg) + " Pa); colour ramp from " +
          full_precision(lo_pa) + " Pa (blue) to " + full_precision(hi_pa) + " Pa (red), grey where the pressure is undefined",
      "property double pressure_pa\nproperty double pressure_mmhg\nproperty uchar pressure_defined\n", [&](int v) {
        const std::optional<double>& p = pressures[v];
        const bool defined = p && std::isfinite(*p);
        const double pa = defined ? *p : 0.0;
        return std::pair(defined ? strain_colour(span > 0 ? (pa - lo_pa) / span : 0.5) : Rgb{160, 160, 160},
                         full_precision(pa) + " " + full_precision(pa / pascal_per_mmhg) + " " + (defined ? "1" : "0"));
      });
}

}  // namespace pattern
