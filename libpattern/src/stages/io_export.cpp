// io.export: writes what exists for every piece (docs/export.md):
//   DIR/<piece>/mesh.obj, edges.csv                    always
//   DIR/<piece>/pattern.obj, pattern.svg, pattern_uv.obj, strain.ply   when the piece is flat
//   DIR/<piece>/overlay.svg, DIR/compare.md            when baselines ran
//   DIR/pattern.dxf                                    one block per flat piece
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <utility>

#include "pattern/error.h"

#include "pattern/flatten/wear.h"
#include "pattern/solve/relax_model.h"
#include "pattern/format.h"
#include "pattern/io/export_compare.h"
#include "pattern/io/export_dxf.h"
#include "pattern/io/export_map_svg.h"
#include "pattern/io/export_mesh.h"
#include "pattern/io/export_report.h"
#include "pattern/io/export_svg.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure_regions.h"
#include "pattern/units.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

// The garment as worn, from four sides (export_map_svg.h): the pressure map and the strain
// (per vertex, the mean of its bars'), for every piece with a pattern. `regions`: each pressure
// region's map as our patterns give it (the first of its methods).
template <class Write>
void write_garment_maps(StageContext& ctx, const std::vector<std::optional<WearFigures>>& wear,
                        const std::vector<CompareRegion>& regions,
                        const std::pair<double, double>& pressure_range, Write& write) {
  const Garment& garment = ctx.garment;
  const int np = static_cast<int>(garment.pieces.size());
  std::vector<const std::vector<std::optional<double>>*> pressures(np, nullptr), strains(np, nullptr);
  std::vector<std::vector<std::optional<double>>> strain_values(np);
  std::vector<double> all_strains;
  for (int p = 0; p < np; ++p) {
    if (!wear[p]) continue;
    const Piece& piece = garment.pieces[p];
    pressures[p] = &wear[p]->vertex_pressures;
    for (const double s : vertex_strains(piece.mesh, piece.topology, wear[p]->strains)) {
      strain_values[p].emplace_back(100.0 * s);
      all_strains.push_back(100.0 * s);
    }
    strains[p] = &strain_values[p];
  }
  if (all_strains.empty()) return;
  // From 0 (or the lowest 5 %) to the highest 95 % of all the garment's vertices, by count.
  std::sort(all_strains.begin(), all_strains.end());
  const auto at = [&](double share) { return all_strains[static_cast<size_t>(share * (all_strains.size() - 1))]; };
  const std::pair<double, double> strain_range{std::min(0.0, at(0.05)), std::max(0.0, at(0.95))};
  MapSvgOptions options;
  options.up = ctx.scene.up;
  // The pressure anchors, where each asked and what the patterns give.
  for (int p = 0; p < np; ++p) {
    if (!wear[p] || wear[p]->anchors.empty()) continue;
    const Piece& piece = garment.pieces[p];
    const std::vector<Vec3> normals = vertex_normals(piece.mesh, piece.topology);
    for (const AnchorPressure& a : wear[p]->anchors) {
      // Built whole, as the regions' labels: a fixed buffer cut long piece names.
      std::string text = piece.name + ", vertex " + std::to_string(a.vertex) + ": asked " +
                         format_significant(a.target, 4) + " Pa";
      if (a.pressure)
        text += ", the patterns give " + format_significant(*a.pressure, 4) + " Pa (" +
                format_significant(*a.pressure / pascal_per_mmhg, 3) + " mmHg)";
      options.markers.push_back({piece.mesh.positions[a.vertex], normals[a.vertex], std::move(text)});
    }
  }
  // Each pressure region's edge, with what it asked and what the patterns give over it.
  for (size_t r = 0; r < garment.pressure_regions.size(); ++r) {
    const PressureRegion& region = garment.pressure_regions[r];
    const PressureMapSummary& map = regions[r].methods.front().second;
    std::string text = "region " + region.name + ": asked a mean of " + format_significant(region.value, 4) + " Pa";
    if (map.vertices > 0)
      text += ", the patterns give " + format_significant(map.mean, 4) + " Pa (" + format_significant(map.p05, 4) + " to " +
              format_significant(map.p95, 4) + " Pa over 90 % of it)";
    MapOutline outline{{}, text};
    for (int p = 0; p < np; ++p) {
      if (!wear[p]) continue;
      const TriangleMesh& mesh = garment.pieces[p].mesh;
      std::vector<double> field(mesh.vertex_count());
      if (region.shape == RegionShape::band) {
        for (int v = 0; v < mesh.vertex_count(); ++v) field[v] = mesh.positions[v].dot(region.up);
        for (const double level : {region.from, region.to})
          for (const auto& seg : level_segments(mesh, field, level)) outline.segments.push_back(seg);
      } else {
        for (int v = 0; v < mesh.vertex_count(); ++v) field[v] = (mesh.positions[v] - region.center).norm();
        for (const auto& seg : level_segments(mesh, field, region.radius)) outline.segments.push_back(seg);
      }
    }
    options.outlines.push_back(std::move(outline));
  }
  options.title = "Pressure on the body under the patterns as cut (" +
                  std::string(garment.material.pressure_model == PressureModel::membrane ? "membrane model" : "eq. 5") +
                  ")";
  options.quantity = "pressure, Pa";
  options.lo = pressure_range.first;
  options.hi = pressure_range.second;
  options.also_unit = "mmHg";
  options.also_per = pascal_per_mmhg;
  write("pressure_map.svg", garment_map_svg(garment, pressures, options));
  options.title = "Strain of the patterns as cut, worn";
  options.quantity = "strain, % (a vertex's bars' mean)";
  options.lo = strain_range.first;
  options.hi = strain_range.second;
  options.also_unit.clear();
  options.markers.clear();
  options.outlines.clear();
  write("strain_map.svg", garment_map_svg(garment, strains, options));

  // The friction needed (wear.h, FrictionSummary) on one fixed ramp, 0 to 1, so that runs compare:
  // a fabric's friction on skin is below 1; grey where the fabric does not press.
  if (garment.material.pressure_model != PressureModel::membrane) return;
  // Over the vertices friction_needed counts: off the openings, where a ring open on one side
  // cannot balance and the summary leaves them out.
  std::vector<std::vector<std::optional<double>>> friction_values(np);
  std::vector<const std::vector<std::optional<double>>*> friction(np, nullptr);
  bool any = false;
  for (int p = 0; p < np; ++p) {
    if (!wear[p] || wear[p]->vertex_tractions.size() != wear[p]->vertex_pressures.size()) continue;
    friction_values[p] = friction_needed_at_vertices(garment.pieces[p], *wear[p]);
    friction[p] = &friction_values[p];
    any = true;
  }
  if (!any) return;
  options.title = "Friction the skin must supply under the patterns as cut (tangential traction / pressure)";
  // What it is to be read against: the friction the solve was told the skin holds.
  if (garment.material.friction > 0)
    options.title += "; the skin holds " + format_number(garment.material.friction) + " (material.friction)";
  options.quantity = "friction needed, tangential traction / pressure, undefined where the fabric does not press and at the openings";
  options.lo = 0.0;
  options.hi = 1.0;
  options.decimals = 2;
  write("friction_map.svg", garment_map_svg(garment, friction, options));
}

class IoExportStage final : public Stage {
 public:
  IoExportStage() {
    info_.name = "io.export";
    info_.summary = "write meshes, patterns, edges.csv, SVG, DXF and strain maps";
    info_.section = "export";
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::files)};
    info_.options = {
        {"seam_allowance", OptionType::number, 0.0, 0.0, 100.0, {}, "mm",
         "width of the seam allowance added outside the sew line in pattern.svg and pattern.dxf (0: cut on the sew line)"},
        {"notch_spacing", OptionType::number, 50.0, 0.0, 10000.0, {}, "mm",
         "3D seam length between notches at matching points of a seam's two sides (0: only at the ends)"},
        {"notch_length", OptionType::number, 5.0, 0.0, 100.0, {}, "mm", "length of a notch, inward from the sew line"},
    };
  }
  const StageInfo& info() const override { return info_; }

  void run(StageContext& ctx) const override {
    OutlineOptions outline;
    outline.seam_allowance = ctx.options.number("seam_allowance");
    outline.notch_spacing = ctx.options.number("notch_spacing");
    outline.notch_length = ctx.options.number("notch_length");
    Garment& garment = ctx.garment;
    std::vector<DxfPiece> dxf_pieces;
    std::vector<ComparePiece> comparisons;
    nlohmann::json written = nlohmann::json::array();
    auto write = [&](const std::string& relative, const std::string& text) {
      write_text_file(ctx.output.file(relative), text);
      written.push_back(relative);
    };

    // Worn, per method at once: an anchor on a seam feels the bars of every piece sewn there.
    const int np = static_cast<int>(garment.pieces.size());
    std::vector<const std::vector<Vec2>*> our_layouts(np, nullptr);
    std::map<std::string, std::vector<const std::vector<Vec2>*>> baseline_layouts;
    for (int p = 0; p < np; ++p) {
      const Piece& piece = garment.pieces[p];
      if (piece.flat_positions.size() == piece.mesh.positions.size()) our_layouts[p] = &piece.flat_positions;
      for (const auto& b : piece.baselines) {
        auto& layouts = baseline_layouts[b.name];
        layouts.resize(np, nullptr);
        layouts[p] = &b.flat_positions;
      }
    }
    // One model of the garment for every method's layouts.
    const std::unique_ptr<RelaxModel> model = wear_model(garment);
    const RelaxModel* model_ptr = model.get();
    const auto our_wear = garment_wear_figures(garment, our_layouts, model_ptr);
    std::map<std::string, std::vector<std::optional<WearFigures>>> baseline_wear;
    for (const auto& [name, layouts] : baseline_layouts)
      baseline_wear[name] = garment_wear_figures(garment, layouts, model_ptr);
    // One colour ramp for every piece's pressure map, so that the pieces compare: from 0 Pa (or
    // the garment's 5 % quantile, where the fabric pulls away) to its 95 % quantile, by area off
    // the openings; beyond, the ramp's end colours. From 0, so that a pressure uniform to
    // rounding is one colour, not the ramp's noise; to the garment's quantiles, so that a few
    // vertices at the toes (the tights at 16 mm: 472 Pa, the feet's 95 % 272 Pa) do not leave the
    // rest one colour.
    const PressureMapSummary garment_map = summarize_garment_pressure_map(garment, our_wear);
    ctx.record.figures["pressure_map"] = to_json(garment_map);
    if (garment.material.pressure_model == PressureModel::membrane)
      ctx.record.figures["friction_needed"] = to_json(summarize_garment_friction(garment, our_wear));
    // Each pressure region's mean as the patterns give it (what the solve's region row asked),
    // and as the baselines' give it, for compare.md.
    std::vector<CompareRegion> compare_regions;
    if (!garment.pressure_regions.empty()) {
      nlohmann::json regions = nlohmann::json::array();
      for (const PressureRegion& region : garment.pressure_regions) {
        CompareRegion cmp{region.name, region.value, {}};
        cmp.methods.emplace_back("ours", summarize_region_pressure_map(garment, our_wear, region));
        for (const auto& [name, wear] : baseline_wear)
          cmp.methods.emplace_back(name, summarize_region_pressure_map(garment, wear, region));
        nlohmann::json entry = to_json(cmp.methods.front().second);
        entry["name"] = region.name;
        entry["asked_pa"] = region.value;
        entry["asked_mmhg"] = region.value / pascal_per_mmhg;
        regions.push_back(std::move(entry));
        compare_regions.push_back(std::move(cmp));
      }
      ctx.record.figures["pressure_regions"] = regions;
    }
    const std::pair<double, double> pressure_range =
        garment_map.vertices > 0 ? std::pair(std::min(0.0, garment_map.p05), std::max(0.0, garment_map.p95))
                                 : std::pair(0.0, 0.0);

    for (int p = 0; p < np; ++p) {
      const Piece& piece = garment.pieces[p];
      const Topology& topo = piece.topology;
      nlohmann::json& entry = ctx.piece_report(piece.name)["export"];
      const std::string dir = piece.name + "/";
      const bool has_rest = piece.rest_lengths.size() == topo.edges.size();
      const auto lengths = edge_lengths(piece.mesh, topo);
      const std::vector<double>& rest = has_rest ? piece.rest_lengths : lengths;
      std::vector<double> strains(topo.edges.size(), 0.0);
      if (has_rest && piece.strains.size() == topo.edges.size()) strains = piece.strains;
      else if (has_rest)
        for (size_t e = 0; e < strains.size(); ++e) strains[e] = lengths[e] / rest[e] - 1.0;
      const std::vector<EdgeKind> kinds = piece.edge_kind.size() == topo.edges.size() ? piece.edge_kind : [&] {
        std::vector<EdgeKind> k(topo.edges.size(), EdgeKind::interior);
        for (int e = 0; e < topo.edge_count(); ++e)
          if (topo.is_boundary_edge(e)) k[e] = EdgeKind::free;
        return k;
      }();
      // No NaN or infinity may reach a file: refuse, naming the element, rather than write "nan".
      for (int e = 0; e < topo.edge_count(); ++e)
        if (!std::isfinite(strains[e]) || !std::isfinite(rest[e]))
          throw Error(ErrorCode::internal, piece.name + ": edge " + std::to_string(e) + " has a non-finite rest length or strain",
                      "report this as a bug, with the scene");
      for (size_t v = 0; v < piece.flat_positions.size(); ++v)
        if (!piece.flat_positions[v].allFinite())
          throw Error(ErrorCode::internal, piece.name + ": flat vertex " + std::to_string(v) + " is not finite",
                      "report this as a bug, with the scene");
      entry["geometric"] = !has_rest;
      if (!has_rest)
        ctx.warn(piece.name + ": no rest lengths (the solver did not run): edges.csv has rest_length = length and "
                              "strain = 0, and any pattern is geometric");

      write(dir + "mesh.obj", mesh_obj(piece.mesh, "piece " + piece.name + " as solved (3D)"));
      write(dir + "edges.csv", edges_csv(piece.mesh, topo, rest, strains, kinds));

      const bool flat = piece.flat_positions.size() == piece.mesh.positions.size();
      entry["pattern"] = flat;
      if (flat) {
        const auto [lo, hi] = std::minmax_element(strains.begin(), strains.end());
        const double s_lo = strains.empty() ? 0.0 : *lo, s_hi = strains.empty() ? 0.0 : *hi;
        write(dir + "pattern.obj", pattern_obj(piece.mesh, piece.flat_positions, "pattern of piece " + piece.name + " (2D)"));
        SvgOptions svg;
        svg.outline = outline;
        if (!has_rest) svg.note = "geometric pattern: no rest lengths";
        write(dir + "pattern.svg", pattern_svg(garment, p, piece.flat_positions, strains, svg));
        write(dir + "pattern_uv.obj", pattern_uv_obj(piece.mesh, piece.flat_positions));
        write(dir + "strain.ply", strain_ply(piece.mesh, topo, strains, s_lo, s_hi));
        write(dir + "pressure.ply",
              pressure_ply(piece.mesh, our_wear[p]->vertex_pressures, pressure_range.first, pressure_range.second));
        dxf_pieces.push_back({p, &piece.flat_positions});
      } else {
        ctx.warn(piece.name + ": no flat pattern (flatten.lengths did not run): pattern files skipped");
      }

      // Our pattern as worn, and the comparison with the baselines.
      ComparePiece cmp{piece.name, {}};
      std::vector<OverlayLayout> overlay;
      if (flat) {
        const WearFigures& ours = *our_wear[p];
        std::optional<double> our_seconds;
        const auto& report_piece = ctx.piece_report(piece.name);
        if (report_piece.contains("flatten") && report_piece["flatten"].contains("seconds"))
          our_seconds = report_piece["flatten"]["seconds"].get<double>();
        ctx.piece_report(piece.name)["pattern"] = to_json(ours, our_seconds.value_or(-1.0));
        cmp.rows.push_back({"ours", ours, our_seconds, "", false});
        overlay.push_back({"ours", &piece.flat_positions});
      } else if (!piece.baselines.empty()) {
        cmp.rows.push_back({"ours", {}, {}, "not computed: no flat pattern", true});
      }
      if (piece.baselines.empty()) continue;
      for (const auto& b : piece.baselines) {
        cmp.rows.push_back({b.name, *baseline_wear.at(b.name)[p], b.seconds, "", false});
        overlay.push_back({b.name, &b.flat_positions});
      }
      const auto& baselines_report = ctx.piece_report(piece.name)["baselines"];
      for (auto it = baselines_report.begin(); it != baselines_report.end(); ++it)
        if (it.value().contains("skipped"))
          cmp.rows.push_back({it.key(), {}, {}, "not computed: " + it.value()["skipped"].get<std::string>(), true});
      nlohmann::json table = nlohmann::json::object();
      for (const auto& row : cmp.rows)
        if (!row.missing) table[row.method] = to_json(row.wear, row.seconds.value_or(-1.0));
      ctx.piece_report(piece.name)["compare"] = table;
      write(dir + "overlay.svg", overlay_svg(garment, p, overlay));
      comparisons.push_back(std::move(cmp));
    }
    write_garment_maps(ctx, our_wear, compare_regions, pressure_range, write);
    if (!dxf_pieces.empty()) {
      DxfOptions dxf;
      dxf.outline = outline;
      write("pattern.dxf", pattern_dxf(garment, dxf_pieces, dxf));
    }
    if (!comparisons.empty()) write("compare.md", compare_markdown(comparisons, garment.material, compare_regions));
    ctx.record.figures["files"] = written;
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_io_export_stage() { return std::make_unique<IoExportStage>(); }

}  // namespace pattern::stages
