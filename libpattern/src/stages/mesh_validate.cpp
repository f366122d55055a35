// mesh.validate: check every piece, apply the repairs its scene entry allows (reporting each),
// build its topology and classify its boundary edges free.
#include "pattern/error.h"
#include "pattern/mesh/validate.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

class MeshValidateStage final : public Stage {
 public:
  MeshValidateStage() {
    info_.name = "mesh.validate";
    info_.summary = "check every piece for defects, repair what the scene allows, build its topology";
    info_.section = "validate";
    OptionSpec single;
    single.name = "single_component";
    single.type = OptionType::boolean;
    single.default_value = true;
    single.help = "require each piece to be one connected part (else an error, or the largest_component repair)";
    info_.options = {single};
    info_.needs = {std::string(facts::mesh)};
    info_.provides = {std::string(facts::valid_mesh)};
  }
  const StageInfo& info() const override { return info_; }

  void run(StageContext& ctx) const override {
    nlohmann::json figures = nlohmann::json::object();
    const int count = static_cast<int>(ctx.garment.pieces.size());
    for (int i = 0; i < count; ++i) {
      Piece& piece = ctx.garment.pieces[i];
      if (ctx.progress) ctx.progress(info_.name, static_cast<double>(i) / count, "checking " + piece.name);
      ValidateOptions options;
      options.expect_single_component = ctx.options.boolean("single_component");
      for (const PieceSpec& spec : ctx.scene.pieces)
        if (spec.name == piece.name)
          for (const std::string& name : spec.repair) {
            const auto repair = parse_mesh_repair(name);
            if (!repair)
              throw Error(ErrorCode::bad_scene, "piece '" + piece.name + "': \"" + name + "\" is not a known repair",
                          "known repairs: " + mesh_repair_names());
            options.repairs.push_back(*repair);
          }
      const std::string what = "piece '" + piece.name + "' (" + (piece.source.empty() ? piece.name : piece.source) + ")";
      ValidateResult result = validate_mesh(piece.mesh, options, what);
      nlohmann::json repairs = nlohmann::json::array();
      for (const RepairRecord& r : result.repairs) {
        repairs.push_back({{"repair", std::string(to_string(r.repair))}, {"count", r.count}, {"summary", r.summary}});
        ctx.warn("piece '" + piece.name + "': repaired: " + r.summary);
      }
      for (const std::string& w : result.warnings) ctx.warn("piece '" + piece.name + "': " + w);
      piece.mesh = std::move(result.mesh);
      piece.topology = std::move(result.topology);
      piece.reset_edge_kinds();
      const Topology& topo = piece.topology;
      const int chi = topo.euler_characteristic(piece.mesh.vertex_count());
      const int loops = static_cast<int>(topo.boundary_loops.size());
      nlohmann::json f = {
          {"vertices", piece.mesh.vertex_count()},
          {"faces", piece.mesh.face_count()},
          {"edges", topo.edge_count()},
          {"boundary_loops", loops},
          {"components", topo.component_count},
          {"euler_characteristic", chi},
          {"coincident_vertices", result.inspection.coincident_vertices},
          {"repairs", repairs},
      };
      if (topo.component_count == 1) f["genus"] = topo.genus();
      figures[piece.name] = f;
      ctx.piece_report(piece.name)["validate"] = f;
    }
    ctx.record.figures["pieces"] = figures;
    if (ctx.progress) ctx.progress(info_.name, 1.0, "checked " + std::to_string(count) + " pieces");
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_mesh_validate_stage() { return std::make_unique<MeshValidateStage>(); }

}  // namespace pattern::stages
