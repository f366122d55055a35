#include "pattern/error.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/sew.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

class SeamsTagStage final : public Stage {
 public:
  SeamsTagStage() {
    info_.name = "seams.tag";
    info_.summary = "classify boundary edges as sewn or free: coincident boundaries of pieces are sewn";
    info_.section = "sewing";
    info_.options = {
        {.name = "tolerance",
         .type = OptionType::number,
         .default_value = 1e-3,
         .min = 0.0,
         .max = 10.0,
         .unit = "mm",
         .help = "boundary vertices closer than this coincide and are sewn together"},
    };
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::edge_kinds)};
  }
  const StageInfo& info() const override { return info_; }

  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    if (ctx.scene.seam_mode == SeamMode::none) {
      // Still "provides" edge kinds: mesh.validate already classified every boundary edge free.
      for (auto& piece : garment.pieces) piece.reset_edge_kinds();
      garment.seams.clear();
      garment.sewn_nodes.clear();
      ctx.skip("the scene has no seams: every boundary edge stays free, no sewing terms");
      return;
    }
    SewOptions options;
    options.tolerance = ctx.options.number("tolerance");
    if (ctx.scene.seam_mode == SeamMode::listed)
      for (const auto& spec : ctx.scene.seams) {
        const int a = garment.piece_index(spec.piece_a), b = garment.piece_index(spec.piece_b);
        if (a < 0 || b < 0)
          throw Error(ErrorCode::bad_scene, "seam " + spec.name + " names a piece the garment does not have",
                      "after seams.cut, the pieces are named by the cut");
        options.pairs.push_back({a, b, spec.name});
      }
    const SewResult result = sew_coincident_boundaries(garment, options);
    for (const auto& w : result.warnings) ctx.warn(w);
    if (ctx.scene.seam_mode == SeamMode::listed)
      for (const auto& spec : ctx.scene.seams) {
        bool found = false;
        for (const auto& seam : garment.seams) found |= seam.name.rfind(spec.name, 0) == 0;
        if (!found)
          throw Error(ErrorCode::bad_scene,
                      "seam " + spec.name + ": no boundary edges of " + spec.piece_a + " and " + spec.piece_b + " coincide",
                      "sewn boundaries must share vertices (within sewing.tolerance = " + std::to_string(options.tolerance) +
                          " mm); check the pieces' placement or raise the tolerance");
      }
    if (ctx.scene.seam_mode == SeamMode::automatic && result.seams == 0)
      ctx.warn("\"seams\": \"auto\" found no coincident boundaries: every boundary edge stays free");

    nlohmann::json seams = nlohmann::json::array();
    for (const auto& seam : garment.seams) {
      auto side_length = [&](const Seam::Side& side) {
        const auto& piece = garment.pieces[side.piece];
        double length = 0;
        for (int e : side.edges)
          length += (piece.mesh.positions[piece.topology.edges[e][0]] - piece.mesh.positions[piece.topology.edges[e][1]]).norm();
        return length;
      };
      seams.push_back({{"name", seam.name},
                       {"pieces", {garment.pieces[seam.side_a.piece].name, garment.pieces[seam.side_b.piece].name}},
                       {"edges", seam.side_a.edges.size()},
                       {"length_mm", side_length(seam.side_a)}});
    }
    ctx.record.figures["seams"] = seams;
    ctx.record.figures["sewn_nodes"] = result.sewn_nodes;
    for (const auto& piece : garment.pieces) {
      int sewn = 0, free = 0;
      for (auto kind : piece.edge_kind) {
        sewn += kind == EdgeKind::sewn;
        free += kind == EdgeKind::free;
      }
      ctx.piece_report(piece.name)["seams"] = {{"sewn_edges", sewn}, {"free_edges", free}};
    }
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_seams_tag_stage() { return std::make_unique<SeamsTagStage>(); }

}  // namespace pattern::stages
