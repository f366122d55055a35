// flatten.lengths: lays every piece's relaxed lengths flat (flatten/from_lengths.h).
#include <algorithm>
#include <chrono>
#include <optional>
#include <set>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/units.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/io/export_report.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/merge_pieces.h"
#include "pattern/mesh/split_piece.h"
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
  // A closed part of a piece with several parts (a sphere beside a disk) is no better.
  const std::vector<std::vector<int>> loops = piece.topology.component_loops();
  for (size_t c = 0; c < loops.size(); ++c)
    if (loops[c].empty()) {
      const auto& fc = piece.topology.face_component;
      throw Error(ErrorCode::bad_mesh,
                  piece.name + ": part " + std::to_string(c + 1) + " of its " + std::to_string(loops.size()) +
                      " connected parts (" + std::to_string(std::count(fc.begin(), fc.end(), static_cast<int>(c))) +
                      " faces, from face " + std::to_string(std::find(fc.begin(), fc.end(), static_cast<int>(c)) - fc.begin()) +
                      ") is closed (it has no boundary edge), so it cannot be laid flat",
                  "remove that part from the mesh, or cut it open along seam curves (seams.cut)");
    }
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

// Any cut found is worth splitting along: it parts at least one sampled overlap (a path is
// only returned then). Where both parts lay out exactly without overlap it parts the piece for
// good; where a part still lies on itself (the tests' strip turning 600 degrees or more), the
// split is still progress: that part gets a cut of its own.
bool worth_splitting(const OverlapCut& cut) { return !cut.path.empty(); }

// The exact layout of the lengths lies on itself: the cut that would separate the overlapping
// parts goes into the report as points in the scene's units (those of its "cut" curves), and
// a warning says so, and whether the piece is split there (`not_split`: why not, or empty).
void report_overlap_cut(StageContext& ctx, const Piece& piece, const OverlapCut& cut, const std::string& not_split,
                        nlohmann::json& figures) {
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
  const bool split = worth_splitting(cut) && not_split.empty();
  std::string advice = "no cut from boundary to boundary separates the parts that lie on each other";
  if (!cut.path.empty())
    advice = "a cut of " + format_number(cut.length) + " mm along the " + std::to_string(cut.path.size()) +
             " points in report.json (pieces." + piece.name + ".flatten.overlap_cut) separates " +
             std::to_string(cut.separated) + " of the " + std::to_string(cut.overlaps) + " overlaps" +
             (cut.parts_valid ? (split ? ", and both parts lay out exactly without overlap: the piece is split there"
                                       : ", and both parts then lay out exactly without overlap: the piece needs a "
                                         "further seam there (" + not_split + ")")
              : split         ? ", but a part still lies on itself: the piece is split there, and that part cut again"
                              : ", but its parts do not both lay out without overlap (" + not_split + ")");
  ctx.warn(piece.name + ": its relaxed lengths are exactly flat but lay out overlapping themselves (" +
           std::to_string(cut.crossings) + " boundary crossings), so " +
           (split ? "no one pattern of it gives them; " : "the pattern misses them; ") + advice);
}

// Parts that still lie on themselves are cut again; this bounds how often a run does it.
constexpr int max_splits = 16;

// Splits the piece along the cut into two patterns sewn by a new seam (split_piece.h), named
// "<piece>_1" and "<piece>_2" (the parts of a part numbered on), so that the piece's report entry (remesh, solve, the flattening
// as one) keeps describing the piece as the solve saw it. The solve took it as one, so the new
// seam's bars carry strain, where a seam's would be unstrained (the paper's assumption 5): the
// warning says how much, and whether the stage asks for a solve with the seam (`solve_again`;
// the split's `solved_again` turns true on the second pass that did it).
PieceSplit split_at_overlap_cut(StageContext& ctx, int p, const OverlapCut& cut, bool solve_again) {
  const Piece& before = ctx.garment.pieces[p];
  const std::string name = before.name;
  std::optional<double> mean_strain;
  if (before.strains.size() == before.topology.edges.size()) {
    double sum = 0.0;
    for (size_t k = 0; k + 1 < cut.path.size(); ++k) sum += before.strains[before.topology.edge_between(cut.path[k], cut.path[k + 1])];
    mean_strain = sum / static_cast<double>(cut.path.size() - 1);
  }
  // An anchor on the cut ends on the new seam, whose node joins both parts: its pressure counts
  // both sides' bars, in the second solve and in the patterns' wear figures.
  nlohmann::json anchors_on_cut = nlohmann::json::array();
  for (const Anchor& a : before.anchors)
    if (std::find(cut.path.begin(), cut.path.end(), a.vertex) != cut.path.end()) anchors_on_cut.push_back(a.vertex);
  // Parts of parts are numbered on from the piece the scene named (p_1, p_2, then p_3, ...),
  // past every name a piece or a report entry has.
  std::string root = name;
  while (ctx.report.pieces.contains(root) && ctx.report.pieces[root].contains("split_from"))
    root = ctx.report.pieces[root]["split_from"].get<std::string>();
  const auto next_name = [&](int& k) {
    while (ctx.garment.piece_index(root + "_" + std::to_string(k)) >= 0 || ctx.report.pieces.contains(root + "_" + std::to_string(k)))
      ++k;
    return root + "_" + std::to_string(k++);
  };
  int k = 1;
  const std::string first = next_name(k);
  const std::string second = next_name(k);
  const std::string seam_name = unused_seam_name(ctx.garment, first + "+" + second);
  const PieceSplit split = split_piece_along_path(ctx.garment, p, cut.path, first, second, seam_name);

  const int faces_first = ctx.garment.pieces[p].mesh.face_count();
  const int faces_second = ctx.garment.pieces[split.second].mesh.face_count();
  nlohmann::json record = {{"into", {first, second}},
                           {"faces", {faces_first, faces_second}},
                           {"seam", seam_name},
                           {"pass", ctx.pass},
                           {"solved_again", false},
                           {"divided_seams", nlohmann::json::array()},
                           {"renamed_seams", nlohmann::json::array()},
                           {"anchors_on_cut", anchors_on_cut}};
  if (mean_strain) record["seam_mean_strain"] = *mean_strain;
  for (const DividedSeam& d : split.divided_seams) {
    nlohmann::json runs = nlohmann::json::array();
    for (const int s : d.runs) runs.push_back(ctx.garment.seams[s].name);
    record["divided_seams"].push_back({{"seam", d.name}, {"into", runs}});
  }
  for (const RenamedSeam& r : split.renamed_seams)
    record["renamed_seams"].push_back({{"seam", r.name}, {"now", ctx.garment.seams[r.seam].name}});
  ctx.piece_report(name)["split"] = record;
  for (const std::string& part : {first, second}) ctx.piece_report(part)["split_from"] = name;
  ctx.warn(name + ": split along the cut into '" + first + "' and '" + second + "' (" + std::to_string(faces_first) +
           " and " + std::to_string(faces_second) + " faces), sewn by the new seam '" + seam_name + "'" +
           (mean_strain ? ", whose bars the solve stretched by " + format_number(100.0 * *mean_strain) + " % on average"
                        : std::string()) +
           (solve_again ? std::string(": the stage asks solve.relax to run again with it as a seam, whose bars a solve "
                                      "leaves unstrained")
                         : std::string(" (the solve took the piece as one; a seam it knows of would have unstrained "
                                       "bars, and this run solved again already or \"solve_again\" is off): sew it "
                                       "with a stretch stitch, or add the cut to the scene's \"cut\" curves and run "
                                       "again")));
  return split;
}

// A split's second part (the one with fewer faces), where its 3D area is below `small_part` of
// the piece's, goes to the neighbour it shares the most seam length with (not its other part),
// where the two join into one piece (merge_pieces.h): the seams at the cut move, instead of a
// small pattern being cut and sewn on its own (the tights' 3-face flap at a corner). A
// neighbour that cannot take it (the join would pinch, close a hole or a handle) is passed
// over for the next; so is a part of a split. Returns the joined piece's name, which the second
// solve must solve before it is laid out; empty where the part stays.
std::string merge_small_part(StageContext& ctx, const std::string& split_name, int p, const PieceSplit& split,
                             double small_part) {
  const Piece& part = ctx.garment.pieces[split.second];
  const double part_area = total_area(part.mesh), whole = part_area + total_area(ctx.garment.pieces[p].mesh);
  if (!(part_area < small_part * whole)) return {};
  // Seam length per neighbour, in 3D.
  std::vector<double> shared(ctx.garment.pieces.size(), 0.0);
  const std::vector<double> lengths = edge_lengths(part.mesh, part.topology);
  for (const Seam& seam : ctx.garment.seams) {
    const bool a = seam.side_a.piece == split.second, b = seam.side_b.piece == split.second;
    if (a == b) continue;  // not on the part, or a seam of the part with itself
    const int other = a ? seam.side_b.piece : seam.side_a.piece;
    // Not into a part of any split: that would join again what a cut parted (the long strips'
    // parts are sewn end to end, and joined they lie on themselves again).
    const nlohmann::json* entry =
        ctx.report.pieces.contains(ctx.garment.pieces[other].name) ? &ctx.report.pieces[ctx.garment.pieces[other].name] : nullptr;
    if (other == p || (entry && entry->contains("split_from"))) continue;
    const Seam::Side& side = a ? seam.side_a : seam.side_b;
    for (const int e : side.edges) shared[other] += lengths[e];
  }
  std::vector<int> neighbours;
  for (size_t q = 0; q < shared.size(); ++q)
    if (shared[q] > 0.0) neighbours.push_back(static_cast<int>(q));
  std::stable_sort(neighbours.begin(), neighbours.end(), [&](int x, int y) { return shared[x] > shared[y]; });
  const std::string part_name = part.name;
  const int part_faces = part.mesh.face_count();
  nlohmann::json tried = nlohmann::json::array();
  for (const int q : neighbours) {
    const std::string neighbour = ctx.garment.pieces[q].name;
    const PieceMerge merge = merge_pieces(ctx.garment, q, split.second);
    if (!merge.merged) {
      tried.push_back({{"piece", neighbour}, {"refused", merge.refused}});
      continue;
    }
    nlohmann::json record = {{"part", part_name},
                             {"into", neighbour},
                             {"faces", part_faces},
                             {"area_mm2", part_area},
                             {"area_fraction", part_area / whole},
                             {"shared_seam_mm", shared[q]},
                             {"joined_seams", merge.joined_seams},
                             {"renamed_seams", nlohmann::json::array()},
                             {"concatenated_seams", merge.concatenated_seams},
                             {"refused_by", tried}};
    for (const SeamRename& r : merge.renamed_seams) record["renamed_seams"].push_back({{"seam", r.was}, {"now", r.now}});
    ctx.piece_report(split_name)["split"]["merged"] = record;
    ctx.piece_report(part_name)["merged_into"] = neighbour;
    ctx.warn(part_name + ": the part that the split of '" + split_name + "' left is small (" +
             std::to_string(part_faces) + " faces, " + format_number(part_area) + " mm2, " +
             format_number(100.0 * part_area / whole) + " % of the piece), so it is joined to '" + neighbour +
             "', which it was sewn to along " + format_number(shared[q]) +
             " mm: the seams at the cut move there, and the second solve solves the joined piece");
    return neighbour;
  }
  nlohmann::json record = {{"part", part_name}, {"faces", part_faces}, {"area_mm2", part_area}, {"refused_by", tried}};
  ctx.piece_report(split_name)["split"]["not_merged"] = record;
  ctx.warn(part_name + ": the part is small (" + std::to_string(part_faces) + " faces, " + format_number(part_area) +
           " mm2), but no piece it is sewn to can take it" +
           (tried.empty() ? std::string(" (it is sewn to no piece but parts of splits)")
                          : " (" + tried[0]["piece"].get<std::string>() + ": " + tried[0]["refused"].get<std::string>() + ")") +
           ": it stays a pattern of its own");
  return {};
}

// On the second pass, after the solve took the first pass's new seams as seams: their splits
// say so.
void mark_solved_again(StageContext& ctx) {
  const bool solved = std::any_of(ctx.report.stages.begin(), ctx.report.stages.end(), [](const StageRecord& r) {
    return r.name == "solve.relax" && r.pass == 2 && r.status == StageStatus::ran;
  });
  if (!solved) return;
  for (auto& [name, entry] : ctx.report.pieces.items())
    if (entry.contains("split") && entry["split"]["pass"] == 1) entry["split"]["solved_again"] = true;
}

// The pieces this run has split so far, on either pass: each has its split record.
int splits_in_run(const StageContext& ctx) {
  int splits = 0;
  for (const auto& [name, entry] : ctx.report.pieces.items()) splits += entry.contains("split");
  return splits;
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
        {"split_overlap", OptionType::boolean, true, {}, {}, {}, "",
         "where that cut parts some of the overlap, split the piece along it into two patterns sewn by a new seam, "
         "and cut a part that still lies on itself again (off: keep one pattern that misses its lengths; needs "
         "propose_cut)"},
        {"solve_again", OptionType::boolean, true, {}, {}, {}, "",
         "after a split, run solve.relax and this stage again, once, so that the new seams are solved as seams: "
         "their bars unstrained and their nodes balanced together, as every seam's (off: the new seams' bars keep "
         "the strain of the piece solved as one)"},
        {"merge_small_parts", OptionType::boolean, true, {}, {}, {}, "",
         "where a split leaves a part whose 3D area is below small_part of the piece's, join that part to the "
         "neighbour it shares the most seam with, so that the seams at the cut move there instead of a small pattern "
         "being cut on its own (needs solve_again: the second solve solves the joined piece)"},
        {"small_part", OptionType::number, 0.05, 0.0, 0.5, {}, "",
         "a split's part is small below this fraction of the split piece's 3D area"},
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
    options.up = ctx.scene.up;
    const bool split_overlap = options.propose_cut && ctx.options.boolean("split_overlap");
    const bool solve_again = ctx.options.boolean("solve_again") && ctx.pass == 1;
    const bool merge_parts = solve_again && ctx.options.boolean("merge_small_parts");
    int flattened = 0, splits = 0, merged = 0;
    // Pieces that took a small part of a split: their lengths are two solves' and a seam's, not
    // flat; the second solve makes them so, and the second pass lays them out.
    std::set<std::string> joined;
    // Indexed: a split replaces this piece by its larger part, flattened again at once, and
    // appends the other part, flattened when the loop reaches it.
    for (size_t p = 0; p < ctx.garment.pieces.size(); ++p) {
      Piece& piece = ctx.garment.pieces[p];
      if (joined.contains(piece.name)) continue;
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
      const std::string not_split = !split_overlap ? "\"flatten\": {\"split_overlap\": true} splits it"
                                    : geometric     ? "not split: the pattern is geometric, without rest lengths"
                                    : splits_in_run(ctx) >= max_splits ? "not split: this run split " + std::to_string(max_splits) +
                                                                 " pieces already"
                                                           : "";
      if (result.overlap_cut.crossings > 0) report_overlap_cut(ctx, piece, result.overlap_cut, not_split, figures);
      if (worth_splitting(result.overlap_cut) && not_split.empty()) {
        figures["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ctx.piece_report(piece.name)["flatten"] = figures;  // the piece as one
        const std::string split_name = piece.name;
        const PieceSplit split = split_at_overlap_cut(ctx, static_cast<int>(p), result.overlap_cut, solve_again);
        ++splits;
        if (merge_parts) {
          const std::string into =
              merge_small_part(ctx, split_name, static_cast<int>(p), split, ctx.options.number("small_part"));
          if (!into.empty()) {
            // Laid out already on this pass, as it was before the join: that layout is of another mesh.
            if (ctx.garment.piece_index(into) < static_cast<int>(p) && !joined.contains(into)) {
              --flattened;
              ctx.piece_report(into).erase("flatten");
            }
            joined.insert(into);
            ++merged;
          }
        }
        --p;  // lay out the part that took its place (size_t wraps, and ++p brings it back)
        continue;
      }
      figures["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ctx.piece_report(piece.name)["flatten"] = figures;
      const nlohmann::json& entry = ctx.piece_report(piece.name);
      const std::string part_of =
          entry.contains("split_from") ? ", a part of '" + entry["split_from"].get<std::string>() +
                                             "' split along a cut where its lengths lay out on themselves; "
                                             "\"split_overlap\": false keeps it whole"
                                       : "";
      if (!result.validity.valid() && ctx.options.boolean("require_valid"))
        throw Error(ErrorCode::infeasible,
                    piece.name + ": the flat pattern is not valid: " + std::to_string(result.validity.flipped_triangles) +
                        " flipped triangles, " + std::to_string(result.validity.boundary_crossings) +
                        " boundary crossings (a piece with " + std::to_string(piece.topology.boundary_loops.size()) +
                        " boundary loops, E_L " + std::to_string(result.length_error) + part_of + ")",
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
    ctx.record.figures["pieces_split"] = splits;
    ctx.record.figures["parts_merged"] = merged;
    ctx.record.figures["seams"] = seams;
    if (splits > 0 && solve_again)
      ctx.run_again_from("solve.relax", std::to_string(splits) + (splits == 1 ? " piece was" : " pieces were") +
                                            " split along cuts where their lengths lay out on themselves: solve "
                                            "with the new seams as seams");
    if (ctx.pass == 2) mark_solved_again(ctx);
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_flatten_lengths_stage() { return std::make_unique<FlattenLengthsStage>(); }

}  // namespace pattern::stages
