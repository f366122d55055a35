#include "pattern/flatten/wear.h"

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "pattern/error.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure.h"
#include "pattern/solve/relax_model.h"

namespace pattern {
namespace {

// E_P (paper eq. 21) over the anchors where the pressure is defined; nullopt where it is nowhere.
std::optional<double> pressure_error(const std::vector<AnchorPressure>& anchors) {
  double sum = 0.0;
  int counted = 0;
  for (const AnchorPressure& a : anchors)
    if (a.pressure) {
      sum += std::abs(*a.pressure - a.target);
      ++counted;
    }
  if (counted == 0) return std::nullopt;
  return sum / counted;
}

}  // namespace

WearFigures wear_figures(const Piece& piece, const Material& material, const std::vector<Vec2>& layout) {
  WearFigures w;
  const Topology& topo = piece.topology;
  w.strains = wear_strains(piece.mesh, topo, layout);
  w.strain = summarize_strains(w.strains);
  w.against_rest_lengths = piece.rest_lengths.size() == topo.edges.size();
  w.length_error = length_error(topo, layout, w.against_rest_lengths ? piece.rest_lengths : edge_lengths(piece.mesh, topo));
  w.validity = check_pattern(piece.mesh, topo, layout);
  w.pressure_model = material.pressure_model;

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
  for (int i = 0; i < static_cast<int>(piece.anchors.size()); ++i) {
    const Anchor& a = piece.anchors[i];
    if (a.target != AnchorTarget::pressure || a.vertex < 0 || a.vertex >= piece.mesh.vertex_count()) continue;
    AnchorPressure ap{a.vertex, a.value, pressures[a.vertex], i};
    if (ap.pressure && !std::isfinite(*ap.pressure)) ap.pressure.reset();
    w.anchors.push_back(ap);
  }
  w.pressure_error = pressure_error(w.anchors);
  return w;
}

std::vector<std::optional<WearFigures>> garment_wear_figures(const Garment& garment,
                                                             const std::vector<const std::vector<Vec2>*>& layouts) {
  const int np = static_cast<int>(garment.pieces.size());
  if (static_cast<int>(layouts.size()) != np)
    throw Error(ErrorCode::internal, "garment_wear_figures: one layout per piece expected", "report this as a bug");
  std::vector<std::optional<WearFigures>> out(np);
  for (int p = 0; p < np; ++p)
    if (layouts[p]) out[p] = wear_figures(garment.pieces[p], garment.material, *layouts[p]);

  // Only a pressure anchor on a sewn node differs from its piece's own figure.
  std::map<std::pair<int, int>, int> sewn_vertices;
  for (const auto& node : garment.sewn_nodes)
    for (const VertexRef& r : node) sewn_vertices[{r.piece, r.vertex}] = static_cast<int>(node.size());
  std::set<int> changed;
  for (int p = 0; p < np; ++p) {
    if (!out[p]) continue;
    for (AnchorPressure& ap : out[p]->anchors)
      if (const auto it = sewn_vertices.find({p, ap.vertex}); it != sewn_vertices.end() && it->second > 1) {
        // Unknown until the sewn node's pressure replaces the one-sided value below.
        ap.sewn_vertices = it->second;
        ap.pressure.reset();
        changed.insert(p);
      }
  }
  if (changed.empty()) return out;
  const auto recompute_errors = [&] {
    for (const int p : changed) out[p]->pressure_error = pressure_error(out[p]->anchors);
  };

  // The solver's own node sums. A garment it cannot take (a stale topology, an unsnapped
  // anchor: nothing the pipeline hands over) leaves those anchors unknown rather than one-sided.
  std::optional<RelaxModel> built;
  try {
    built = build_relax_model(garment, RelaxModelOptions{});
  } catch (const Error&) {
    recompute_errors();
    return out;
  }
  const RelaxModel& model = *built;
  std::vector<double> eps(model.bar_count, 0.0);
  for (int p = 0; p < np; ++p)
    if (out[p])
      for (size_t e = 0; e < out[p]->strains.size(); ++e) eps[model.bar_offset[p] + e] = out[p]->strains[e];
  for (const RelaxModel::AnchorInfo& info : model.anchors) {
    const auto& members = model.nodes[info.node];
    if (info.target != AnchorTarget::pressure || members.size() < 2 || !out[info.piece]) continue;
    bool every_layout = info.has_row;
    for (const VertexRef& r : members) every_layout = every_layout && out[r.piece].has_value();
    if (!every_layout) continue;
    double p = 0.0;
    for (const auto& [bar, coeff] : info.pressure_coeffs) p += coeff * eps[bar];
    for (AnchorPressure& ap : out[info.piece]->anchors)
      if (ap.anchor == info.index && std::isfinite(p)) ap.pressure = p;
  }
  recompute_errors();
  return out;
}

}  // namespace pattern
