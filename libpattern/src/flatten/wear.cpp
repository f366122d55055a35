#include "pattern/flatten/wear.h"

#include <cmath>

#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure.h"

namespace pattern {

WearFigures wear_figures(const Piece& piece, const Material& material, const std::vector<Vec2>& layout) {
  WearFigures w;
  const Topology& topo = piece.topology;
  w.strains = wear_strains(piece.mesh, topo, layout);
  w.strain = summarize_strains(w.strains);
  w.against_rest_lengths = piece.rest_lengths.size() == topo.edges.size();
  w.length_error = length_error(topo, layout, w.against_rest_lengths ? piece.rest_lengths : edge_lengths(piece.mesh, topo));
  w.validity = check_pattern(piece.mesh, topo, layout);

  bool any_pressure_anchor = false;
  for (const auto& a : piece.anchors) any_pressure_anchor = any_pressure_anchor || a.target == AnchorTarget::pressure;
  if (!any_pressure_anchor) return w;
  std::vector<std::optional<double>> pressures;
  switch (material.pressure_model) {
    case PressureModel::membrane:
      for (double p : membrane_pressures(piece.mesh, topo, w.strains, material.stiffness)) pressures.emplace_back(p);
      break;
    case PressureModel::paper:
      pressures = paper_pressures(piece.mesh, topo, w.strains, material.s);
      break;
  }
  double sum = 0.0;
  int counted = 0;
  for (const auto& a : piece.anchors) {
    if (a.target != AnchorTarget::pressure || a.vertex < 0 || a.vertex >= piece.mesh.vertex_count()) continue;
    AnchorPressure ap{a.vertex, a.value, pressures[a.vertex]};
    if (ap.pressure && std::isfinite(*ap.pressure)) {
      sum += std::abs(*ap.pressure - a.value);
      ++counted;
    } else {
      ap.pressure.reset();
    }
    w.anchors.push_back(ap);
  }
  if (counted > 0) w.pressure_error = sum / counted;
  return w;
}

}  // namespace pattern
