// mesh.remesh: isotropic remeshing of the whole sewn assembly, once, boundaries and seams kept.
#include "pattern/error.h"
#include "pattern/mesh/remesh.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

nlohmann::json quality_json(const MeshQuality& q) {
  nlohmann::json histogram = nlohmann::json::array();
  for (size_t i = 0; i < q.aspect_counts.size(); ++i)
    histogram.push_back({{"from", q.aspect_bin_edges[i]},
                         {"to", i + 1 < q.aspect_bin_edges.size() ? nlohmann::json(q.aspect_bin_edges[i + 1])
                                                                  : nlohmann::json(nullptr)},
                         {"faces", q.aspect_counts[i]}});
  return {{"faces", q.faces},
          {"min_angle_deg", q.min_angle_deg},
          {"mean_min_angle_deg", q.mean_angle_deg},
          {"max_angle_deg", q.max_angle_deg},
          {"faces_below_min_angle", q.faces_below_min_angle},
          {"max_aspect_ratio", q.max_aspect_ratio},
          {"mean_aspect_ratio", q.mean_aspect_ratio},
          {"fraction_within_aspect", q.fraction_within_aspect},
          {"aspect_histogram", histogram},
          {"edges", q.edges},
          {"edge_min_mm", q.edge_min},
          {"edge_max_mm", q.edge_max},
          {"edge_mean_mm", q.edge_mean},
          {"edge_stddev_mm", q.edge_stddev},
          {"edge_spread", q.edge_spread},
          {"meets_target", q.meets_target}};
}

class MeshRemeshStage final : public Stage {
 public:
  MeshRemeshStage() {
    info_.name = "mesh.remesh";
    info_.summary = "isotropic remeshing to near-regular triangles, seams and boundaries kept";
    info_.section = "remesh";
    info_.options = {
        {.name = "target_edge_length", .type = OptionType::number, .default_value = nullptr, .min = 1e-3,
         .max = 1e4, .choices = {}, .unit = "mm",
         .help = "edge length to aim for; absent: derived from the area and target_faces"},
        {.name = "target_faces", .type = OptionType::integer, .default_value = 6000, .min = 10, .max = 2e6,
         .choices = {}, .unit = "", .help = "faces of the whole assembly when target_edge_length is absent"},
        {.name = "iterations", .type = OptionType::integer, .default_value = 5, .min = 1, .max = 100,
         .choices = {}, .unit = "", .help = "rounds of split, collapse, flip and relaxation"},
        {.name = "relaxation_steps", .type = OptionType::integer, .default_value = 3, .min = 0, .max = 100,
         .choices = {}, .unit = "", .help = "tangential relaxation steps per round"},
        {.name = "protect_constraints", .type = OptionType::boolean, .default_value = false, .min = {},
         .max = {}, .choices = {}, .unit = "",
         .help = "keep every boundary and seam vertex (long constrained edges are split first, none collapsed)"},
        {.name = "relax_constraints", .type = OptionType::boolean, .default_value = false, .min = {}, .max = {},
         .choices = {}, .unit = "", .help = "let boundary and seam vertices slide along their polylines"},
        {.name = "corner_angle", .type = OptionType::number, .default_value = 45.0, .min = 0.0, .max = 180.0,
         .choices = {}, .unit = "deg", .help = "boundary vertices turning more than this stay fixed"},
        {.name = "weld_tolerance", .type = OptionType::number, .default_value = 0.0, .min = 0.0, .max = 10.0,
         .choices = {}, .unit = "mm",
         .help = "boundary vertices closer than this are one seam vertex while remeshing (0: identical only)"},
        {.name = "min_angle", .type = OptionType::number, .default_value = 20.0, .min = 0.0, .max = 60.0,
         .choices = {}, .unit = "deg", .help = "quality target: smallest corner angle"},
        {.name = "max_aspect_ratio", .type = OptionType::number, .default_value = 1.5, .min = 1.0, .max = 100.0,
         .choices = {}, .unit = "", .help = "quality target: aspect ratio (1 = equilateral) of most triangles"},
        {.name = "aspect_fraction", .type = OptionType::number, .default_value = 0.95, .min = 0.0, .max = 1.0,
         .choices = {}, .unit = "", .help = "quality target: share of triangles within max_aspect_ratio"},
        {.name = "skip_if_good", .type = OptionType::boolean, .default_value = true, .min = {}, .max = {},
         .choices = {}, .unit = "", .help = "leave the meshes alone when every piece already meets the target"},
    };
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::valid_mesh)};
  }
  const StageInfo& info() const override { return info_; }

  std::optional<std::string> not_needed(const Scene& scene, const Options&) const override {
    if (!scene.sections.contains("remesh")) return "the scene has no \"remesh\" section";
    return std::nullopt;
  }

  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    RemeshOptions options;
    if (ctx.options.has("target_edge_length")) options.target_edge_length = ctx.options.number("target_edge_length");
    options.target_faces = ctx.options.integer("target_faces");
    options.iterations = ctx.options.integer("iterations");
    options.relaxation_steps = ctx.options.integer("relaxation_steps");
    options.protect_constraints = ctx.options.boolean("protect_constraints");
    options.relax_constraints = ctx.options.boolean("relax_constraints");
    options.corner_angle_deg = ctx.options.number("corner_angle");
    options.weld_tolerance = ctx.options.number("weld_tolerance");
    options.target.min_angle_deg = ctx.options.number("min_angle");
    options.target.max_aspect_ratio = ctx.options.number("max_aspect_ratio");
    options.target.aspect_fraction = ctx.options.number("aspect_fraction");
    options.skip_if_good = ctx.options.boolean("skip_if_good");

    std::vector<TriangleMesh> meshes;
    std::vector<std::string> names;
    for (const auto& piece : garment.pieces) {
      meshes.push_back(piece.mesh);
      names.push_back(piece.name);
    }
    const RemeshResult result = remesh_assembly(meshes, options, names);
    for (const auto& w : result.warnings) ctx.warn(w);

    ctx.record.figures["target_edge_length_mm"] = result.target_edge_length;
    ctx.record.figures["meets_target"] = result.meets_target;
    for (size_t p = 0; p < garment.pieces.size(); ++p) {
      auto& entry = ctx.piece_report(garment.pieces[p].name)["remesh"];
      entry["before"] = quality_json(result.before[p]);
      if (!result.skipped) entry["after"] = quality_json(result.after[p]);
    }
    if (result.skipped) {
      ctx.skip(result.skip_reason);
      return;
    }
    ctx.record.figures["welded_vertices"] = result.welded_vertices;
    ctx.record.figures["constrained_edges"] = result.constrained_edges;
    ctx.record.figures["fixed_vertices"] = result.fixed_vertices;
    for (size_t p = 0; p < garment.pieces.size(); ++p) {
      Piece& piece = garment.pieces[p];
      // No anchors to re-snap: anchors.place runs after this stage.
      piece.set_mesh(result.meshes[p], piece.name + " (remeshed)");
      if (!result.after[p].meets_target)
        ctx.warn("piece '" + piece.name + "' misses the quality target after remeshing: min angle " +
                 std::to_string(result.after[p].min_angle_deg) + " deg, " +
                 std::to_string(100 * result.after[p].fraction_within_aspect) + "% within aspect ratio " +
                 std::to_string(options.target.max_aspect_ratio));
    }
    garment.seams.clear();  // edge ids changed; seams.tag finds them again
    garment.sewn_nodes.clear();
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_mesh_remesh_stage() { return std::make_unique<MeshRemeshStage>(); }

}  // namespace pattern::stages
