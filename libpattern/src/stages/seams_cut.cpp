// seams.cut: cut the imported body into pieces along the scene's region and seam curves.
//
// The "cut" section holds nested objects (region, curves, pieces), which options.h cannot type
// yet: they are declared below for `pattern stages`, and parsed strictly by
// parse_cut_section() (io/scene.h), which `pattern validate` also runs.
// The cut works on the pieces as io.import read them and mesh.validate checked them; a group of
// a file is selected on the piece ("group"), never by re-reading the file here.
#include "pattern/error.h"
#include "pattern/io/scene.h"
#include "pattern/mesh/cut.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

using nlohmann::json;

class SeamsCutStage final : public Stage {
 public:
  SeamsCutStage() {
    info_.name = "seams.cut";
    info_.summary = "cut a body region into pieces along seam curves";
    info_.section = "cut";
    // region, curves and pieces are JSON objects and lists of objects, checked by
    // parse_section() with their keys in the messages.
    info_.options = {
        {.name = "region", .type = OptionType::json, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "scene units",
         .help = "{planes: [{point, normal}], seed: [x, y, z]}: the part of the body to cut (groups: on the piece)"},
        {.name = "curves", .type = OptionType::json, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "scene units",
         .help = "[{name, points: [[x, y, z], ...], closed}]: seam curves on the surface"},
        {.name = "pieces", .type = OptionType::json, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "scene units", .help = "[{name, point}]: the piece nearest each point gets its name"},
        {.name = "max_snap_distance", .type = OptionType::number, .default_value = nullptr, .min = 0.0,
         .max = 1e4, .choices = {}, .unit = "mm",
         .help = "largest distance of a curve point from the surface; absent: twice the mean edge length"},
        {.name = "reach_distance", .type = OptionType::number, .default_value = nullptr, .min = 0.0, .max = 1e4,
         .choices = {}, .unit = "mm",
         .help = "how far an open curve's end may be moved onto a boundary or seam; absent: max_snap_distance"},
        {.name = "plane_snap_fraction", .type = OptionType::number, .default_value = 0.05, .min = 0.0,
         .max = 0.45, .choices = {}, .unit = "",
         .help = "vertices this fraction of the mean edge length from a cut plane move onto it"},
        {.name = "default_name", .type = OptionType::string, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "", .help = "unnamed pieces are <default_name>_<k>; absent: the source piece's name"},
    };
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::pieces_cut), std::string(facts::valid_mesh)};
  }
  const StageInfo& info() const override { return info_; }

  std::optional<std::string> not_needed(const Scene& scene, const Options&) const override {
    if (!scene.sections.contains("cut")) return "the scene has no \"cut\" section";
    return std::nullopt;
  }

  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    const json section = ctx.scene.sections.contains("cut") ? ctx.scene.sections["cut"] : json::object();
    CutOptions options = parse_cut_section(section, ctx.scene.units);

    // The input: every imported piece, side by side (one piece per group when a scene takes
    // several groups of one file).
    TriangleMesh input;
    std::string what;
    for (const auto& piece : garment.pieces) {
      const int offset = input.vertex_count();
      input.positions.insert(input.positions.end(), piece.mesh.positions.begin(), piece.mesh.positions.end());
      for (const auto& t : piece.mesh.triangles) input.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      what += (what.empty() ? "" : " + ") + (piece.source.empty() ? piece.name : piece.source);
    }
    if (input.triangles.empty())
      throw Error(ErrorCode::bad_scene, "the region is empty: there is no mesh to cut", "import a piece first");
    if (!section.contains("default_name") && garment.pieces.size() == 1) options.default_name = garment.pieces[0].name;

    const CutResult result = cut_into_pieces(input, options, what);
    for (const auto& w : result.warnings) ctx.warn(w);

    const std::string source = what;
    garment.pieces.clear();
    garment.seams.clear();
    garment.sewn_nodes.clear();
    json pieces = json::array();
    for (const auto& cut : result.pieces) {
      Piece piece = make_piece(cut.name, cut.mesh, source + " cut '" + cut.name + "'");
      pieces.push_back({{"name", piece.name},
                        {"faces", piece.mesh.face_count()},
                        {"vertices", piece.mesh.vertex_count()},
                        {"boundary_loops", piece.topology.boundary_loops.size()},
                        {"cut_boundary_edges", cut.cut_boundary_edges}});
      ctx.piece_report(piece.name)["cut"] = {{"faces", piece.mesh.face_count()},
                                             {"boundary_loops", piece.topology.boundary_loops.size()},
                                             {"cut_boundary_edges", cut.cut_boundary_edges}};
      garment.pieces.push_back(std::move(piece));
    }
    json curves = json::array();
    for (const auto& curve : result.curves)
      curves.push_back({{"name", curve.name},
                        {"vertices", curve.vertices.size()},
                        {"length_mm", curve.length},
                        {"cut_edges", curve.cut_edges},
                        {"max_snap_distance_mm", curve.max_snap_distance}});
    ctx.record.figures["region_faces"] = result.region_faces;
    ctx.record.figures["dropped_components"] = result.dropped_components;
    ctx.record.figures["curves"] = curves;
    ctx.record.figures["pieces"] = pieces;
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_seams_cut_stage() { return std::make_unique<SeamsCutStage>(); }

}  // namespace pattern::stages
