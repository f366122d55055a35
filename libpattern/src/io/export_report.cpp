#include "pattern/io/export_report.h"

#include <string>
#include <utility>

#include "pattern/units.h"

namespace pattern {

nlohmann::json to_json(const PatternValidity& v) {
  return {{"valid", v.valid()},
          {"flipped_triangles", v.flipped_triangles},
          {"boundary_crossings", v.boundary_crossings},
          {"non_finite_positions", v.non_finite_positions},
          {"max_abs_z", v.max_abs_z}};
}

nlohmann::json to_json(const StrainSummary& s) {
  return {{"min", s.min}, {"mean", s.mean}, {"max", s.max}, {"compressed_fraction", s.compressed_fraction}};
}

nlohmann::json to_json(const SeamLengthCheck& c) {
  return {{"seam", c.seam},
          {"length_a", c.length_a},
          {"length_b", c.length_b},
          {"relative_difference", c.relative_difference},
          {"equal", c.equal}};
}

nlohmann::json to_json(const FlattenResult& r) {
  nlohmann::json fixed = nlohmann::json::array();
  for (const auto& f : r.layout.fixed_vertices) fixed.push_back({f[0], f[1]});
  return {{"E_L_layout", r.layout.length_error},
          {"E_L", r.length_error},
          {"flipped_in_layout", r.layout.flipped_triangles},
          {"refine_start", r.started_from_tutte ? "tutte" : "layout"},
          {"fixed_vertices", fixed},
          {"refine",
           {{"iterations", r.refine.iterations},
            {"backoffs", r.refine.backoffs},
            {"converged", r.refine.converged},
            {"stop_reason", r.refine.stop_reason},
            {"energy_before", r.refine.energy_before},
            {"energy_after", r.refine.energy_after},
            {"E_L_before", r.refine.length_error_before},
            {"E_L_after", r.refine.length_error_after},
            {"max_residual_after", r.refine.max_residual_after}}},
          {"validity", to_json(r.validity)}};
}

}  // namespace pattern

namespace pattern {

nlohmann::json to_json(const PressureMapSummary& m) {
  nlohmann::json j = {{"vertices", m.vertices}, {"undefined", m.undefined}};
  if (m.vertices == 0) return j;
  const std::pair<const char*, double> figures[] = {{"min", m.min},       {"p05", m.p05}, {"median", m.median},
                                                     {"mean", m.mean},     {"p95", m.p95}, {"max", m.max}};
  for (const auto& [name, pa] : figures) {
    j[std::string(name) + "_pa"] = pa;
    j[std::string(name) + "_mmhg"] = pa / pascal_per_mmhg;
  }
  j["negative_area_fraction"] = m.negative_area_fraction;
  return j;
}

nlohmann::json to_json(const FrictionSummary& f) {
  nlohmann::json j = {{"vertices", f.vertices}};
  if (f.vertices == 0) return j;
  j["median"] = f.median;
  j["p95"] = f.p95;
  j["max"] = f.max;
  j["mean_traction_pa"] = f.mean_traction;
  if (f.friction > 0) j["friction"] = f.friction;
  if (f.beyond_friction) j["beyond_friction_area_fraction"] = *f.beyond_friction;
  if (f.mean_excess) j["mean_excess_traction_pa"] = *f.mean_excess;
  return j;
}

nlohmann::json to_json(const WearFigures& w, double seconds) {
  nlohmann::json anchors = nlohmann::json::array();
  for (const auto& a : w.anchors)
    anchors.push_back({{"vertex", a.vertex},
                       {"target_pa", a.target},
                       {"pressure_pa", a.pressure ? nlohmann::json(*a.pressure) : nlohmann::json(nullptr)},
                       {"sewn_vertices", a.sewn_vertices}});
  nlohmann::json j = {{"strain", to_json(w.strain)},
                      {"E_L", w.length_error},
                      {"E_L_against", w.against_rest_lengths ? "rest_lengths" : "3d_lengths"},
                      {"E_P_pa", w.pressure_error ? nlohmann::json(*w.pressure_error) : nlohmann::json(nullptr)},
                      {"pressure_model", std::string(to_string(w.pressure_model))},
                      {"anchors", anchors},
                      {"pressure_map", to_json(w.pressure_map)},
                      {"validity", to_json(w.validity)}};
  if (!w.vertex_tractions.empty()) j["friction_needed"] = to_json(w.friction);
  if (seconds >= 0) j["seconds"] = seconds;
  return j;
}

}  // namespace pattern
