#include "pattern/flatten/wear.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <utility>

#include "pattern/error.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure.h"
#include "pattern/solve/pressure_regions.h"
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

// The map's samples of one piece, (pressure, area), over the vertices the map counts (and
// `mask` holds, where given); `undefined` counts those without a finite pressure.
void collect_pressure_samples(const Piece& piece, const std::vector<std::optional<double>>& pressures,
                              const std::vector<double>& areas, std::vector<std::pair<double, double>>& samples,
                              int& undefined, const std::vector<std::uint8_t>* mask = nullptr) {
  const int nv = piece.mesh.vertex_count();
  if (static_cast<int>(pressures.size()) != nv || static_cast<int>(areas.size()) != nv)
    throw Error(ErrorCode::internal,
                piece.name + ": summarize_pressure_map: one pressure and one area per vertex expected",
                "report this as a bug");
  const std::vector<std::uint8_t> counted = pressure_map_vertices(piece);
  for (int v = 0; v < nv; ++v) {
    if (!counted[v] || (mask && !(*mask)[v])) continue;
    if (!pressures[v] || !std::isfinite(*pressures[v])) {
      ++undefined;
      continue;
    }
    samples.emplace_back(*pressures[v], std::isfinite(areas[v]) ? std::max(areas[v], 0.0) : 0.0);
  }
}

PressureMapSummary summarize_samples(std::vector<std::pair<double, double>> samples, int undefined) {
  PressureMapSummary out;
  out.undefined = undefined;
  out.vertices = static_cast<int>(samples.size());
  if (samples.empty()) return out;
  std::sort(samples.begin(), samples.end());
  out.min = samples.front().first;
  out.max = samples.back().first;
  double area = 0.0, largest = 0.0;
  for (const auto& [p, a] : samples) {
    area += a;
    largest = std::max(largest, std::abs(p));
  }
  if (!(area > 0)) {  // degenerate faces only: every vertex weighs alike
    for (auto& sample : samples) sample.second = 1.0;
    area = static_cast<double>(samples.size());
  }
  double weighted = 0.0, negative = 0.0;
  const double lifting_below = -std::max(lifting_floor_pa, 1e-9 * largest);
  for (const auto& [p, a] : samples) {
    weighted += a * p;
    if (p < lifting_below) negative += a;
  }
  out.mean = weighted / area;
  out.negative_area_fraction = negative / area;
  // The first sample whose cumulative area reaches the share.
  const auto quantile = [&](double share) {
    double below = 0.0;
    for (const auto& [p, a] : samples) {
      below += a;
      if (below >= share * area) return p;
    }
    return samples.back().first;
  };
  out.p05 = quantile(0.05);
  out.median = quantile(0.5);
  out.p95 = quantile(0.95);
  return out;
}

// The friction needed over the pressing vertices of some pieces, gathered before it is summarized.
struct FrictionSamples {
  double mu = 0.0;
  std::vector<std::pair<double, double>> ratios;  // (tau / p, area)
  double traction = 0.0;                          // sum of area * |tau|
  double excess = 0.0;                            // sum of area * (|tau| - mu p)_+
  double area = 0.0;
};

// The piece's map vertices that press.
void collect_friction_samples(const Piece& piece, const WearFigures& w, FrictionSamples& out) {
  const std::vector<std::optional<double>> needed = friction_needed_at_vertices(piece, w);
  for (size_t v = 0; v < needed.size(); ++v) {
    if (!needed[v]) continue;
    const double p = *w.vertex_pressures[v], tau = *w.vertex_tractions[v];
    const double a = std::isfinite(w.vertex_areas[v]) ? std::max(w.vertex_areas[v], 0.0) : 0.0;
    out.ratios.emplace_back(*needed[v], a);
    out.traction += a * tau;
    out.excess += a * std::max(0.0, tau - out.mu * p);
    out.area += a;
  }
}

FrictionSummary summarize_friction_samples(FrictionSamples samples) {
  FrictionSummary out;
  out.vertices = static_cast<int>(samples.ratios.size());
  out.friction = samples.mu;
  if (samples.ratios.empty()) return out;
  const double area = samples.area;
  out.mean_traction = area > 0 ? samples.traction / area : 0.0;
  if (samples.mu > 0 && area > 0) {
    double beyond = 0.0;
    for (const auto& [ratio, a] : samples.ratios)
      if (ratio > samples.mu) beyond += a;
    out.beyond_friction = beyond / area;
    out.mean_excess = samples.excess / area;
  }
  const PressureMapSummary ratio = summarize_samples(std::move(samples.ratios), 0);
  out.median = ratio.median;
  out.p95 = ratio.p95;
  out.max = ratio.max;
  return out;
}

}  // namespace

std::vector<std::optional<double>> friction_needed_at_vertices(const Piece& piece, const WearFigures& w) {
  if (w.vertex_tractions.size() != w.vertex_pressures.size()) return {};
  const std::vector<std::uint8_t> counted = pressure_map_vertices(piece);
  std::vector<std::optional<double>> out(w.vertex_pressures.size());
  for (size_t v = 0; v < counted.size() && v < out.size(); ++v) {
    const auto& p = w.vertex_pressures[v];
    const auto& tau = w.vertex_tractions[v];
    if (counted[v] && p && tau && *p > lifting_floor_pa && std::isfinite(*tau)) out[v] = *tau / *p;
  }
  return out;
}

FrictionSummary summarize_garment_friction(const Garment& garment, const std::vector<std::optional<WearFigures>>& wear) {
  if (wear.size() != garment.pieces.size())
    throw Error(ErrorCode::internal, "summarize_garment_friction: one figure per piece expected", "report this as a bug");
  FrictionSamples samples;
  samples.mu = garment.material.friction;
  for (size_t p = 0; p < wear.size(); ++p)
    if (wear[p]) collect_friction_samples(garment.pieces[p], *wear[p], samples);
  return summarize_friction_samples(std::move(samples));
}

PressureMapSummary summarize_pressure_map(const Piece& piece, const std::vector<std::optional<double>>& pressures,
                                          const std::vector<double>& areas) {
  std::vector<std::pair<double, double>> samples;
  int undefined = 0;
  collect_pressure_samples(piece, pressures, areas, samples, undefined);
  return summarize_samples(std::move(samples), undefined);
}

PressureMapSummary summarize_garment_pressure_map(const Garment& garment,
                                                  const std::vector<std::optional<WearFigures>>& wear) {
  if (wear.size() != garment.pieces.size())
    throw Error(ErrorCode::internal, "summarize_garment_pressure_map: one figure per piece expected", "report this as a bug");
  std::vector<std::pair<double, double>> samples;
  int undefined = 0;
  for (size_t p = 0; p < wear.size(); ++p) {
    if (wear[p]) collect_pressure_samples(garment.pieces[p], wear[p]->vertex_pressures, wear[p]->vertex_areas, samples, undefined);
  }
  return summarize_samples(std::move(samples), undefined);
}

PressureMapSummary summarize_region_pressure_map(const Garment& garment,
                                                 const std::vector<std::optional<WearFigures>>& wear,
                                                 const PressureRegion& region) {
  if (wear.size() != garment.pieces.size())
    throw Error(ErrorCode::internal, "summarize_region_pressure_map: one figure per piece expected", "report this as a bug");
  const auto in_region = region_vertices(garment, region);
  std::vector<std::pair<double, double>> samples;
  int undefined = 0;
  for (size_t p = 0; p < wear.size(); ++p) {
    if (wear[p])
      collect_pressure_samples(garment.pieces[p], wear[p]->vertex_pressures, wear[p]->vertex_areas, samples, undefined,
                               &in_region[p]);
    else
      for (std::uint8_t in : in_region[p]) undefined += in;
  }
  return summarize_samples(std::move(samples), undefined);
}

WearFigures wear_figures(const Piece& piece, const Material& material, const std::vector<Vec2>& layout) {
  WearFigures w;
  const Topology& topo = piece.topology;
  w.strains = wear_strains(piece.mesh, topo, layout);
  w.strain = summarize_strains(w.strains);
  w.against_rest_lengths = piece.rest_lengths.size() == topo.edges.size();
  w.length_error = length_error(topo, layout, w.against_rest_lengths ? piece.rest_lengths : edge_lengths(piece.mesh, topo));
  w.validity = check_pattern(piece.mesh, topo, layout);
  w.pressure_model = material.pressure_model;

  std::vector<std::optional<double>>& pressures = w.vertex_pressures;
  PressureGeometry geometry = pressure_geometry(piece.mesh, topo);
  switch (material.pressure_model) {
    case PressureModel::membrane:
      for (double p : membrane_pressures(piece.mesh, topo, geometry, w.strains, material.stiffness))
        pressures.emplace_back(p);
      break;
    case PressureModel::paper:
      pressures = paper_pressures(piece.mesh, topo, geometry, w.strains, material.s);
      break;
  }
  // A vertex without area (only degenerate faces around it) has no pressure to speak of, and
  // an infinite strain (a layout edge of length 0) none that is finite.
  w.vertex_areas = std::move(geometry.vertex_areas);
  for (int v = 0; v < piece.mesh.vertex_count(); ++v)
    if (!(w.vertex_areas[v] > 0) || (pressures[v] && !std::isfinite(*pressures[v]))) pressures[v].reset();
  w.pressure_map = summarize_pressure_map(piece, pressures, w.vertex_areas);
  for (int i = 0; i < static_cast<int>(piece.anchors.size()); ++i) {
    const Anchor& a = piece.anchors[i];
    if (a.target != AnchorTarget::pressure || a.vertex < 0 || a.vertex >= piece.mesh.vertex_count()) continue;
    w.anchors.push_back(AnchorPressure{a.vertex, a.value, pressures[a.vertex], i});
  }
  w.pressure_error = pressure_error(w.anchors);
  return w;
}

std::unique_ptr<RelaxModel> wear_model(const Garment& garment) {
  bool sewn = false;
  for (const auto& node : garment.sewn_nodes) sewn |= node.size() > 1;
  if (!sewn && garment.material.pressure_model != PressureModel::membrane) return nullptr;
  try {
    RelaxModelOptions options;
    options.node_pressures = true;
    return std::make_unique<RelaxModel>(build_relax_model(garment, options));
  } catch (const Error&) {
    return nullptr;
  }
}

std::vector<std::optional<WearFigures>> garment_wear_figures(const Garment& garment,
                                                             const std::vector<const std::vector<Vec2>*>& layouts) {
  return garment_wear_figures(garment, layouts, wear_model(garment).get());
}

std::vector<std::optional<WearFigures>> garment_wear_figures(const Garment& garment,
                                                             const std::vector<const std::vector<Vec2>*>& layouts,
                                                             const RelaxModel* built) {
  const int np = static_cast<int>(garment.pieces.size());
  if (static_cast<int>(layouts.size()) != np)
    throw Error(ErrorCode::internal, "garment_wear_figures: one layout per piece expected", "report this as a bug");
  if (built && (built->garment != &garment || static_cast<int>(built->bar_offset.size()) != np + 1))
    throw Error(ErrorCode::internal, "garment_wear_figures: the model is of another garment", "report this as a bug");
  std::vector<std::optional<WearFigures>> out(np);
  for (int p = 0; p < np; ++p)
    if (layouts[p]) out[p] = wear_figures(garment.pieces[p], garment.material, *layouts[p]);

  // Only a sewn vertex (a pressure anchor there, and the map) differs from its piece's own figure.
  std::map<std::pair<int, int>, int> sewn_vertices;
  for (const auto& node : garment.sewn_nodes)
    for (const VertexRef& r : node) sewn_vertices[{r.piece, r.vertex}] = static_cast<int>(node.size());
  std::set<int> changed;
  for (const auto& [ref, members] : sewn_vertices)
    if (members > 1 && ref.first >= 0 && ref.first < np && out[ref.first] && ref.second >= 0 &&
        ref.second < static_cast<int>(out[ref.first]->vertex_pressures.size())) {
      // Unknown until the sewn node's pressure replaces the one-sided value below.
      out[ref.first]->vertex_pressures[ref.second].reset();
      changed.insert(ref.first);
    }
  for (int p = 0; p < np; ++p) {
    if (!out[p]) continue;
    for (AnchorPressure& ap : out[p]->anchors)
      if (const auto it = sewn_vertices.find({p, ap.vertex}); it != sewn_vertices.end() && it->second > 1) {
        ap.sewn_vertices = it->second;
        ap.pressure.reset();
      }
  }
  // Under the membrane model every vertex's traction comes from the model's balance rows.
  const bool membrane = garment.material.pressure_model == PressureModel::membrane;
  if (changed.empty() && !membrane) return out;
  const auto recompute_summaries = [&] {
    for (const int p : changed) {
      out[p]->pressure_error = pressure_error(out[p]->anchors);
      out[p]->pressure_map = summarize_pressure_map(garment.pieces[p], out[p]->vertex_pressures, out[p]->vertex_areas);
    }
    for (int p = 0; p < np; ++p)
      if (out[p] && !out[p]->vertex_tractions.empty()) {
        FrictionSamples samples;
        samples.mu = garment.material.friction;
        collect_friction_samples(garment.pieces[p], *out[p], samples);
        out[p]->friction = summarize_friction_samples(std::move(samples));
      }
  };

  // The solver's own node sums; without its model (wear_model) those vertices stay unknown
  // rather than one-sided.
  if (!built) {
    recompute_summaries();
    return out;
  }
  const RelaxModel& model = *built;
  std::vector<double> eps(model.bar_count, 0.0);
  for (int p = 0; p < np; ++p)
    if (out[p])
      for (size_t e = 0; e < out[p]->strains.size(); ++e) eps[model.bar_offset[p] + e] = out[p]->strains[e];
  const auto every_member_worn = [&](int node) {
    for (const VertexRef& r : model.nodes[node])
      if (!out[r.piece]) return false;
    return true;
  };
  const auto node_pressure = [&](int node, const std::vector<std::pair<int, double>>& coeffs) -> std::optional<double> {
    if (!every_member_worn(node)) return std::nullopt;
    const double p = linear_value(coeffs, eps);
    if (!std::isfinite(p)) return std::nullopt;
    return p;
  };
  for (int node = 0; node < static_cast<int>(model.nodes.size()); ++node) {
    const auto& members = model.nodes[node];
    if (members.size() < 2 || !model.node_pressure_coeffs[node]) continue;
    if (const std::optional<double> p = node_pressure(node, *model.node_pressure_coeffs[node]))
      for (const VertexRef& r : members) out[r.piece]->vertex_pressures[r.vertex] = p;
  }
  // An anchor on a seam has its node's pressure, as the map there (its row's coefficients are
  // the node's, RelaxModel::anchors[i].pressure_coeffs).
  for (int p = 0; p < np; ++p)
    if (out[p])
      for (AnchorPressure& ap : out[p]->anchors)
        if (ap.sewn_vertices > 1) ap.pressure = out[p]->vertex_pressures[ap.vertex];
  // The tangential traction: the node's two balance rows (tangent force over area, Pa), where
  // its pressure is known.
  if (membrane) {
    for (int p = 0; p < np; ++p)
      if (out[p]) out[p]->vertex_tractions.assign(out[p]->vertex_pressures.size(), std::nullopt);
    for (int node = 0; node < static_cast<int>(model.nodes.size()); ++node) {
      if (!every_member_worn(node)) continue;
      const auto [t0, t1] = model.traction(node, eps);
      const double tau = std::hypot(t0, t1);
      if (!std::isfinite(tau)) continue;
      for (const VertexRef& r : model.nodes[node])
        if (out[r.piece]->vertex_pressures[r.vertex]) out[r.piece]->vertex_tractions[r.vertex] = tau;
    }
  }
  recompute_summaries();
  return out;
}

}  // namespace pattern
