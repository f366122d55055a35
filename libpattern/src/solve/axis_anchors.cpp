#include "pattern/solve/axis_anchors.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "pattern/error.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure.h"

namespace pattern {

AxisAnchors axis_anchors(const Garment& garment, int count, PressureModel model, double strain_scale) {
  AxisAnchors out;
  if (count == 0 || garment.pieces.empty()) return out;
  if (count < 0 || count > 4)
    throw Error(ErrorCode::bad_usage, "axis anchors: " + std::to_string(count) + " asked",
                "ask for 0 to 4 (the paper's Fig. 6 has 1, 3 and 4)");
  if (!(strain_scale > 0) || !std::isfinite(strain_scale))
    throw Error(ErrorCode::bad_usage, "axis anchors: strain scale " + std::to_string(strain_scale),
                "give a positive, finite scale (1 asks the strains 0.10, 0.15, 0.08 and 0.12)");
  int pi = 0;
  for (int p = 1; p < static_cast<int>(garment.pieces.size()); ++p)
    if (garment.pieces[p].mesh.face_count() > garment.pieces[pi].mesh.face_count()) pi = p;
  out.piece = pi;
  const Piece& piece = garment.pieces[pi];
  const Box3 box = bounding_box(piece.mesh);
  const Vec3 ext = box.max - box.min;
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (ext[k] > ext[axis]) axis = k;
  const int other = (axis + 1) % 3;
  const std::vector<double> fractions = count == 1   ? std::vector<double>{0.5}
                                        : count == 3 ? std::vector<double>{0.3, 0.5, 0.7}
                                                     : std::vector<double>{0.25, 0.4, 0.55, 0.7};
  std::vector<double> strains = {0.10, 0.15, 0.08, 0.12};
  for (double& strain : strains) strain *= strain_scale;
  const Material& material = garment.material;
  for (int i = 0; i < count; ++i) {
    const std::vector<double> uniform(piece.topology.edge_count(), strains[i]);
    const std::vector<double> membrane = membrane_pressures(piece.mesh, piece.topology, uniform, material.stiffness);
    const std::vector<std::optional<double>> paper = paper_pressures(piece.mesh, piece.topology, uniform, material.s);
    const double level = box.min[axis] + fractions[i] * ext[axis];
    int best = -1;
    double best_d = 1e300;
    for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
      if (piece.topology.is_boundary_vertex[v] || piece.topology.vertex_edges.size(v) == 0) continue;
      if (!(membrane[v] > 0) || !paper[v] || !(*paper[v] > 0)) continue;
      const bool used = std::any_of(out.anchors.begin(), out.anchors.end(), [&](const AxisAnchor& a) { return a.vertex == v; });
      if (used) continue;
      const Vec3& p = piece.mesh.positions[v];
      const double d = std::abs(p[axis] - level) * 10 - p[other];
      if (d < best_d) best_d = d, best = v;
    }
    if (best < 0)
      throw Error(ErrorCode::bad_mesh, "piece '" + piece.name + "': no interior vertex with a positive pressure for anchor " +
                                           std::to_string(i), "the piece is flat or concave everywhere");
    AxisAnchor a;
    a.vertex = best;
    a.point = piece.mesh.positions[best];
    a.pressure = model == PressureModel::membrane ? membrane[best] : *paper[best];
    a.uniform_strain = strains[i];
    out.anchors.push_back(a);
  }
  return out;
}

AxisAnchors add_axis_anchors(Garment& garment, int count, PressureModel model, double strain_scale) {
  AxisAnchors placed = axis_anchors(garment, count, model, strain_scale);
  for (const AxisAnchor& a : placed.anchors) {
    Anchor anchor;
    anchor.target = AnchorTarget::pressure;
    anchor.vertex = a.vertex;
    anchor.point = a.point;
    anchor.value = a.pressure;
    garment.pieces[placed.piece].anchors.push_back(anchor);
  }
  return placed;
}

}  // namespace pattern
