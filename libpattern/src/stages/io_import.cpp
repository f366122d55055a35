// io.import: one Piece per scene piece, read from its file (and group), welded, in mm.
#include <chrono>

#include "pattern/error.h"
#include "pattern/io/import_mesh.h"
#include "pattern/units.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

class IoImportStage final : public Stage {
 public:
  IoImportStage() {
    info_.name = "io.import";
    info_.summary = "read the pieces' meshes, weld them and convert them to mm";
    info_.section = "";
    info_.needs = {};
    info_.provides = {std::string(facts::mesh)};
  }
  const StageInfo& info() const override { return info_; }

  std::optional<std::string> not_needed(const Scene& scene, const Options&) const override {
    if (scene.pieces.empty()) return "the scene lists no pieces";
    return std::nullopt;
  }

  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    garment.pieces.clear();
    garment.seams.clear();
    garment.sewn_nodes.clear();
    ImportOptions options;
    options.scale = millimetres_per(ctx.scene.units);
    nlohmann::json figures = nlohmann::json::object();
    const int count = static_cast<int>(ctx.scene.pieces.size());
    for (int i = 0; i < count; ++i) {
      const PieceSpec& spec = ctx.scene.pieces[i];
      if (ctx.progress) ctx.progress(info_.name, static_cast<double>(i) / count, "reading " + spec.mesh.filename().string());
      options.group = spec.group;
      ImportResult imported;
      try {
        imported = import_mesh(spec.mesh, options);
      } catch (const Error& e) {
        throw e.with_context("piece '" + spec.name + "'");
      }
      Piece piece;
      piece.name = spec.name;
      piece.source = imported.source;
      piece.mesh = std::move(imported.mesh);
      const nlohmann::json f = {
          {"source", imported.source},
          {"format", std::string(to_string(imported.format))},
          {"reader", imported.reader},
          {"unit", std::string(to_string(ctx.scene.units))},
          {"scale_to_mm", options.scale},
          {"vertices", piece.mesh.vertex_count()},
          {"faces", piece.mesh.face_count()},
          {"file_vertices", imported.file_vertices},
          {"file_polygons", imported.file_polygons},
          {"welded_by_position", imported.welded_by_position},
          {"welded_vertices", imported.welded_vertices},
          {"triangulated_polygons", imported.triangulated_polygons},
          {"dropped_primitives", imported.dropped_primitives},
          {"unselected_vertices", imported.unselected_vertices},
      };
      if (imported.dropped_primitives > 0)
        ctx.warn("piece '" + spec.name + "': dropped " + std::to_string(imported.dropped_primitives) +
                 " points or lines of " + imported.source);
      figures[spec.name] = f;
      ctx.piece_report(spec.name)["import"] = f;
      garment.pieces.push_back(std::move(piece));
    }
    ctx.record.figures["pieces"] = figures;
    if (ctx.progress) ctx.progress(info_.name, 1.0, "read " + std::to_string(count) + " pieces");
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_io_import_stage() { return std::make_unique<IoImportStage>(); }

}  // namespace pattern::stages
