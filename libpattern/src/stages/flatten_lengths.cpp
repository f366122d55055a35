// flatten.lengths: lays every piece's relaxed lengths flat (flatten/from_lengths.h).
#include <chrono>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/units.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/io/export_report.h"
#include "pattern/mesh/geometry.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

// What no flattening can lay out as one valid pattern, whatever the lengths: a closed piece
// has no outline to cut along (the least squares would give a folded sheet), and a piece with
// handles is not a plane region at all, so its layout must overlap itself (the elephant with
// 106 holes has genus 3; before this check its solve took 21 s and then the layout was refused).
void refuse_what_cannot_be_flat(const Piece& piece, bool require_valid) {
  if (piece.topology.boundary_loops.empty())
    throw Error(ErrorCode::bad_mesh,
                piece.name + ": the piece is closed (it has no boundary edge), so it cannot be laid flat as one pattern",
                "cut it open along seam curves (a \"cut\" section, seams.cut) or give the mesh its openings");
  const int handles = piece.topology.genus();
  if (require_valid && handles > 0)
    throw Error(ErrorCode::bad_mesh,
                piece.name + ": the piece has genus " + std::to_string(handles) + " (" +
                    std::to_string(piece.topology.boundary_loops.size()) +
                    " boundary loops): a surface with handles is not a region of the plane, so its pattern would "
                    "overlap itself",
                "cut it along seams through every handle (seams.cut) until each piece is a disk, or check the mesh "
                "for holes that touch; \"flatten\": {\"require_valid\": false} writes it anyway");
}

// The exact layout of the lengths lies on itself: the cut that would separate the overlapping
// parts goes into the report as points in the scene's units (those of its "cut" curves), and
// a warning says so. The pattern itself is still laid out as before (from Tutte's embedding).
void report_overlap_cut(StageContext& ctx, const Piece& piece, const OverlapCut& cut, nlohmann::json& figures) {
  const double per_unit = millimetres_per(ctx.scene.units);
  nlohmann::json points = nlohmann::json::array();
  for (const int v : cut.path) {
    const Vec3& p = piece.mesh.positions[v];
    points.push_back({p.x() / per_unit, p.y() / per_unit, p.z() / per_unit});
  }
  figures["overlap_cut"] = {{"crossings", cut.crossings},   {"overlaps", cut.overlaps},
                            {"separated", cut.separated},   {"length_mm", cut.length},
                            {"parts_valid", cut.parts_valid}, {"units", std::string(to_string(ctx.scene.units))},
                            {"points", points}};
  std::string advice = "no cut from boundary to boundary separates the parts that lie on each other";
  if (!cut.path.empty())
    advice = "a cut of " + format_number(cut.length) + " mm along the " + std::to_string(cut.path.size()) +
             " points in report.json (pieces." + piece.name + ".flatten.overlap_cut) separates " +
             std::to_string(cut.separated) + " of the " + std::to_string(cut.overlaps) + " overlaps" +
             (cut.parts_valid ? ", and both parts then lay out exactly without overlap: the piece needs a further seam there"
                              : ", but its parts do not both lay out without overlap");
  ctx.warn(piece.name + ": its relaxed lengths are exactly flat but lay out overlapping themselves (" +
           std::to_string(cut.crossings) + " boundary crossings), so the pattern misses them; " + advice);
}

class FlattenLengthsStage final : public Stage {
 public:
  FlattenLengthsStage() {
    info_.name = "flatten.lengths";
    info_.summary = "lay the relaxed lengths flat: angle-based least squares, then Gauss-Newton on the lengths";
    info_.section = "flatten";
    // Needs only a valid mesh: without the solver's rest lengths it lays out the 3D lengths (a
    // geometric pattern, said so in the report), so `--skip solve.relax` still gives patterns.
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::flat_pattern)};
    info_.options = {
        {"refine", OptionType::boolean, true, {}, {}, {}, "",
         "refine the least-squares layout by Gauss-Newton on the relative length errors"},
        {"max_iterations", OptionType::integer, 100, 1, 10000, {}, "", "Gauss-Newton iterations at most"},
        {"tolerance", OptionType::number, 1e-13, 0.0, 1.0, {}, "",
         "stop when every relative length error |l - l0| / l0 is below this"},
        {"seam_tolerance", OptionType::number, 1e-6, 0.0, 1.0, {}, "",
         "relative difference allowed between the flat lengths of a seam's two sides"},
        {"propose_cut", OptionType::boolean, true, {}, {}, {}, "",
         "where a pattern misses its lengths because their exact layout lies on itself, report a cut that would "
         "part the overlapping faces (pieces.<piece>.flatten.overlap_cut)"},
        {"require_valid", OptionType::boolean, true, {}, {}, {}, "",
         "fail the run when a pattern has flipped triangles or a self-overlapping boundary (false: write it, with a "
         "warning)"},
    };
  }
  const StageInfo& info() const override { return info_; }

  void refuse_early(const Garment& garment, const Options& options) const override {
    for (const auto& piece : garment.pieces) refuse_what_cannot_be_flat(piece, options.boolean("require_valid"));
  }

  void run(StageContext& ctx) const override {
    FlattenOptions options;
    options.refine_enabled = ctx.options.boolean("refine");
    options.refine.max_iterations = ctx.options.integer("max_iterations");
    options.refine.residual_tolerance = ctx.options.number("tolerance");
    options.propose_cut = ctx.options.boolean("propose_cut");
    int flattened = 0;
    for (auto& piece : ctx.garment.pieces) {
      refuse_what_cannot_be_flat(piece, ctx.options.boolean("require_valid"));
      const bool geometric = piece.rest_lengths.size() != piece.topology.edges.size();
      if (geometric)
        ctx.warn(piece.name + ": no rest lengths (solve.relax did not run): the pattern is geometric, laid out "
                              "from the 3D lengths");
      const auto start = std::chrono::steady_clock::now();
      FlattenResult result;
      try {
        result = flatten_from_lengths(piece.mesh, piece.topology,
                                      geometric ? edge_lengths(piece.mesh, piece.topology) : piece.rest_lengths, options);
      } catch (const Error& e) {
        throw e.with_context(piece.name);
      }
      piece.flat_positions = result.positions;
      nlohmann::json figures = to_json(result);
      figures["geometric"] = geometric;
      if (result.overlap_cut.crossings > 0) report_overlap_cut(ctx, piece, result.overlap_cut, figures);
      figures["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ctx.piece_report(piece.name)["flatten"] = figures;
      if (!result.validity.valid() && ctx.options.boolean("require_valid"))
        throw Error(ErrorCode::infeasible,
                    piece.name + ": the flat pattern is not valid: " + std::to_string(result.validity.flipped_triangles) +
                        " flipped triangles, " + std::to_string(result.validity.boundary_crossings) +
                        " boundary crossings (a piece with " + std::to_string(piece.topology.boundary_loops.size()) +
                        " boundary loops, E_L " + std::to_string(result.length_error) + ")",
                    "cut the piece into disks along seams (seams.cut) or remesh it; \"flatten\": {\"require_valid\": "
                    "false} writes it anyway");
      if (!result.validity.valid())
        ctx.warn(piece.name + ": the pattern is not valid (" + std::to_string(result.validity.flipped_triangles) +
                 " flipped triangles, " + std::to_string(result.validity.boundary_crossings) + " boundary crossings)");
      if (options.refine_enabled && !result.refine.converged)
        ctx.warn(piece.name + ": the refinement did not converge (" + result.refine.stop_reason + ")");
      ++flattened;
    }
    // Seams: both sides must come out of the flattening with one length.
    std::vector<const std::vector<Vec2>*> layouts;
    for (const auto& piece : ctx.garment.pieces) layouts.push_back(piece.flat_positions.empty() ? nullptr : &piece.flat_positions);
    nlohmann::json seams = nlohmann::json::array();
    for (const auto& check : check_seam_lengths(ctx.garment, layouts, ctx.options.number("seam_tolerance"))) {
      seams.push_back(to_json(check));
      if (!check.equal)
        ctx.warn("seam " + check.seam + ": its sides differ in flat length by " +
                 std::to_string(check.relative_difference * 100) + "%");
    }
    ctx.record.figures["pieces_flattened"] = flattened;
    ctx.record.figures["seams"] = seams;
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_flatten_lengths_stage() { return std::make_unique<FlattenLengthsStage>(); }

}  // namespace pattern::stages
