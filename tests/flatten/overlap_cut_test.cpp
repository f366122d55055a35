// Cuts proposed where exact flat lengths lay out on themselves (overlap_cut.h).
#include "pattern/flatten/overlap_cut.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>

#include "pattern/flatten/layout_from_lengths.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/flatten/wear.h"
#include "pattern/io/output_dir.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/sew.h"
#include "pattern/pipeline/pipeline.h"
#include "pattern/pipeline/registry.h"
#include "support/mesh_fixtures.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

TEST(overlap_cut, a_strip_turning_400_degrees_is_cut_across_into_parts_that_lay_out_without_overlap) {
  const testing::Spiral s = testing::flat_spiral_strip(40);
  const LayoutResult layout = layout_from_lengths(s.mesh, s.topo, s.lengths);
  ASSERT_LT(layout.length_error, 1e-9) << "the lengths are exactly flat";
  ASSERT_GT(check_pattern(s.mesh, s.topo, layout.positions).boundary_crossings, 0);
  const OverlapCut cut = propose_overlap_cut(s.mesh, s.topo, s.lengths, layout.positions);
  ASSERT_GE(cut.path.size(), 2u);
  EXPECT_TRUE(s.topo.is_boundary_vertex[cut.path.front()]);
  EXPECT_TRUE(s.topo.is_boundary_vertex[cut.path.back()]);
  for (size_t k = 1; k + 1 < cut.path.size(); ++k) EXPECT_FALSE(s.topo.is_boundary_vertex[cut.path[k]]) << k;
  EXPECT_EQ(cut.separated, cut.overlaps);
  EXPECT_TRUE(cut.parts_valid);
  // Across the strip (its width, 20 mm), not along it.
  EXPECT_LE(cut.length, 20.0 + 1e-9);
}

TEST(overlap_cut, lengths_that_lay_out_without_overlap_get_no_cut) {
  const testing::Spiral s = testing::flat_spiral_strip(30);  // 300 degrees
  const LayoutResult layout = layout_from_lengths(s.mesh, s.topo, s.lengths);
  ASSERT_TRUE(check_pattern(s.mesh, s.topo, layout.positions).valid());
  const OverlapCut cut = propose_overlap_cut(s.mesh, s.topo, s.lengths, layout.positions);
  EXPECT_TRUE(cut.path.empty());
  EXPECT_EQ(cut.crossings, 0);
}

// The flattening stage run on the strip, as one piece "p" whose bar e is stretched by 0.1 + e / 1000.
struct SpiralRun {
  Garment garment;
  RunReport report;
  StageRecord record;
  std::optional<StageContext::RunAgain> run_again;  // what the stage asked of the runner
};

// Runs the stage on the run's garment as the runner's pass `pass`, into a fresh record.
void flatten_again(SpiralRun& run, const nlohmann::json& flatten_options, LengthUnit units, int pass) {
  testing::TempDir dir;
  OutputDir output(dir / "out");
  const Stage* stage = builtin_registry().find("flatten.lengths");
  const Options options = Options::parse(stage->info().options, flatten_options, "flatten");
  Scene scene;
  scene.units = units;
  run.record = StageRecord{};
  StageContext ctx{scene, options, run.garment, output, run.report, run.record, {}};
  ctx.pass = pass;
  stage->run(ctx);
  run.run_again = ctx.run_again;
}

SpiralRun flatten_spiral(const nlohmann::json& flatten_options, LengthUnit units, int columns = 40,
                         std::vector<Anchor> anchors = {}, int pass = 1) {
  const testing::Spiral s = testing::flat_spiral_strip(columns);
  SpiralRun run;
  run.garment.pieces.push_back(make_piece("p", s.mesh));
  run.garment.pieces[0].anchors = std::move(anchors);
  run.garment.pieces[0].rest_lengths = s.lengths;
  for (size_t e = 0; e < s.lengths.size(); ++e) run.garment.pieces[0].strains.push_back(0.1 + 1e-3 * static_cast<double>(e));
  flatten_again(run, flatten_options, units, pass);
  return run;
}

bool warned(const StageRecord& record, const std::string& text) {
  for (const auto& w : record.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// With the split off, the stage reports the cut as points in the scene's units (those of its
// "cut" curves) and warns; the pattern is still written (valid, from Tutte's embedding).
TEST(overlap_cut, the_flattening_stage_reports_the_cut_in_scene_units_and_warns) {
  SpiralRun run = flatten_spiral({{"split_overlap", false}}, LengthUnit::cm);
  const Garment& garment = run.garment;
  RunReport& report = run.report;
  StageRecord& record = run.record;
  ASSERT_EQ(garment.pieces.size(), 1u);
  const nlohmann::json& cut = report.pieces["p"]["flatten"]["overlap_cut"];
  ASSERT_TRUE(cut.is_object()) << report.pieces["p"]["flatten"].dump(1);
  EXPECT_TRUE(cut["parts_valid"].get<bool>());
  EXPECT_EQ(cut["units"], "cm");
  ASSERT_GE(cut["points"].size(), 2u);
  // Every point is a mesh vertex, given in cm.
  for (const auto& p : cut["points"]) {
    bool on_a_vertex = false;
    for (const Vec3& v : garment.pieces[0].mesh.positions)
      on_a_vertex |= std::abs(v.x() / 10 - p[0].get<double>()) < 1e-12 && std::abs(v.y() / 10 - p[1].get<double>()) < 1e-12 &&
                     std::abs(v.z() / 10 - p[2].get<double>()) < 1e-12;
    EXPECT_TRUE(on_a_vertex) << p.dump();
  }
  EXPECT_TRUE(warned(record, "lay out overlapping themselves"));
  EXPECT_TRUE(warned(record, "split_overlap"));
  EXPECT_TRUE(report.pieces.at("p")["flatten"]["validity"]["valid"].get<bool>());
  EXPECT_GT(report.pieces.at("p")["flatten"]["E_L"].get<double>(), 1e-3) << "one pattern misses the lengths";
}

// By default the stage splits the strip along the cut: two patterns that each give their
// lengths exactly, sewn by a new seam whose sides come out of the flattening equally long.
TEST(overlap_cut, the_flattening_stage_splits_the_piece_into_two_exact_patterns_sewn_by_a_new_seam) {
  SpiralRun run = flatten_spiral(nlohmann::json::object(), LengthUnit::mm);
  const Garment& garment = run.garment;
  ASSERT_EQ(garment.pieces.size(), 2u);
  EXPECT_EQ(garment.pieces[0].name, "p_1");
  EXPECT_EQ(garment.pieces[1].name, "p_2");
  for (const Piece& piece : garment.pieces) {
    const nlohmann::json& entry = run.report.pieces.at(piece.name);
    EXPECT_EQ(entry["split_from"], "p");
    const nlohmann::json& flatten = entry["flatten"];
    EXPECT_TRUE(flatten["validity"]["valid"].get<bool>()) << piece.name;
    EXPECT_LE(flatten["E_L"].get<double>(), 1e-9) << piece.name;
    EXPECT_FALSE(flatten.contains("overlap_cut")) << piece.name << ": no further cut";
    ASSERT_EQ(piece.flat_positions.size(), piece.mesh.positions.size());
  }
  ASSERT_EQ(garment.seams.size(), 1u);
  EXPECT_EQ(garment.seams[0].name, "p_1+p_2");
  const nlohmann::json& seams = run.record.figures["seams"];
  ASSERT_EQ(seams.size(), 1u);
  EXPECT_TRUE(seams[0]["equal"].get<bool>()) << seams.dump();
  // The piece's own entry keeps its flattening as one, with the cut, and the split.
  const nlohmann::json& whole = run.report.pieces.at("p");
  EXPECT_GT(whole["flatten"]["E_L"].get<double>(), 1e-3);
  const nlohmann::json& cut = whole["flatten"]["overlap_cut"];
  EXPECT_TRUE(cut["parts_valid"].get<bool>());
  EXPECT_EQ(whole["split"]["into"], (nlohmann::json{"p_1", "p_2"}));
  EXPECT_EQ(whole["split"]["seam"], "p_1+p_2");
  EXPECT_EQ(whole["split"]["faces"],
            (nlohmann::json{garment.pieces[0].mesh.face_count(), garment.pieces[1].mesh.face_count()}));
  EXPECT_EQ(garment.pieces[0].mesh.face_count() + garment.pieces[1].mesh.face_count(), 160) << "the strip's 2 x 2 x 40";
  // The new seam's mean strain is that of the bars along the cut.
  const testing::Spiral s = testing::flat_spiral_strip(40);
  std::vector<int> path;
  for (const auto& point : cut["points"])
    for (int v = 0; v < s.mesh.vertex_count(); ++v)
      if ((s.mesh.positions[v] - Vec3(point[0].get<double>(), point[1].get<double>(), point[2].get<double>())).norm() < 1e-9)
        path.push_back(v);
  ASSERT_GE(path.size(), 2u);
  double sum = 0.0;
  for (size_t k = 0; k + 1 < path.size(); ++k) sum += 0.1 + 1e-3 * s.topo.edge_between(path[k], path[k + 1]);
  EXPECT_NEAR(whole["split"]["seam_mean_strain"].get<double>(), sum / static_cast<double>(path.size() - 1), 1e-15);
  EXPECT_TRUE(warned(run.record, "sewn by the new seam 'p_1+p_2'"));
  EXPECT_TRUE(warned(run.record, "(" + std::to_string(garment.pieces[0].mesh.face_count()) + " and " +
                                     std::to_string(garment.pieces[1].mesh.face_count()) + " faces)"));
  EXPECT_TRUE(warned(run.record, "no one pattern of it gives them"));
}

// After a split the stage asks the runner to solve again, so that the new seam's bars are
// solved as a seam's (unstrained); on the runner's second pass, or with "solve_again" off, it
// does not, and the warning says the bars keep the strain of the piece solved as one. The
// split's `solved_again` turns true on the second pass.
TEST(overlap_cut, a_split_asks_to_solve_again_once_unless_told_not_to) {
  SpiralRun first = flatten_spiral(nlohmann::json::object(), LengthUnit::mm);
  ASSERT_TRUE(first.run_again.has_value());
  EXPECT_EQ(first.run_again->from, "solve.relax");
  EXPECT_EQ(first.run_again->reason,
            "1 piece was split along cuts where their lengths lay out on themselves: solve with the new seams as seams");
  EXPECT_FALSE(first.report.pieces.at("p")["split"]["solved_again"].get<bool>());
  EXPECT_EQ(first.record.figures["pieces_split"], 1);
  EXPECT_TRUE(warned(first.record, "sewn by the new seam 'p_1+p_2', whose bars the solve stretched by"));
  EXPECT_TRUE(warned(first.record, "asks solve.relax to run again with it as a seam"));
  EXPECT_FALSE(warned(first.record, "stretch stitch"));

  for (const auto& [options, pass] : {std::pair{nlohmann::json{{"solve_again", false}}, 1}, std::pair{nlohmann::json::object(), 2}}) {
    SCOPED_TRACE(pass);
    const SpiralRun run = flatten_spiral(options, LengthUnit::mm, 40, {}, pass);
    EXPECT_EQ(run.garment.pieces.size(), 2u);
    EXPECT_FALSE(run.run_again.has_value());
    EXPECT_FALSE(run.report.pieces.at("p")["split"]["solved_again"].get<bool>());
    EXPECT_TRUE(warned(run.record, "stretch stitch"));
    EXPECT_FALSE(warned(run.record, "run again with it"));
  }

  // The runner's second pass over the parts: nothing left to split, and the split is marked
  // solved again where the solve ran again before it (not otherwise).
  flatten_again(first, nlohmann::json::object(), LengthUnit::mm, 2);
  EXPECT_FALSE(first.run_again.has_value());
  EXPECT_EQ(first.record.figures["pieces_split"], 0);
  EXPECT_FALSE(first.report.pieces.at("p")["split"]["solved_again"].get<bool>());
  StageRecord solve;
  solve.name = "solve.relax";
  solve.status = StageStatus::ran;
  solve.pass = 2;
  first.report.stages.push_back(solve);
  flatten_again(first, nlohmann::json::object(), LengthUnit::mm, 2);
  EXPECT_TRUE(first.report.pieces.at("p")["split"]["solved_again"].get<bool>());
}

// The runner over solve.relax and flatten.lengths on the helical ramp strip of 60 columns
// (tests/support/mesh_fixtures.h), with solve.relax's `solve_options`.
struct RampRun {
  testing::Spiral strip;
  Garment garment;
  RunReport report;
};
RampRun run_ramp(const nlohmann::json& solve_options, const nlohmann::json& flatten_options = nlohmann::json::object(),
                 std::vector<Piece> more_pieces = {}) {
  RampRun run{testing::flat_spiral_strip(60), {}, {}};
  run.garment.pieces.push_back(make_piece("p", run.strip.mesh));
  for (Piece& piece : more_pieces) run.garment.pieces.push_back(std::move(piece));
  if (run.garment.pieces.size() > 1) sew_coincident_boundaries(run.garment, {});
  Plan plan;
  for (const std::string name : {"solve.relax", "flatten.lengths"}) {
    PlannedStage& planned = plan.stages.emplace_back();
    planned.stage = builtin_registry().find(name);
    planned.runs = true;
    planned.options = Options::parse(planned.stage->info().options,
                                     name == "solve.relax" ? solve_options : flatten_options, name);
  }
  testing::TempDir dir;
  OutputDir output(dir / "out");
  run_planned_stages(plan, Scene{}, run.garment, output, run.report);
  return run;
}

// Through the runner with the real solve: the strip's 3D mesh is a helical ramp, whose solved
// flat lengths turn past a full circle, so the first flattening splits it; the runner then
// solves again with the new seam as a seam and flattens the parts. The second solve holds the
// new seam's bars unstrained (the first gave them strain) and balances each pair of the path's
// copies as one node: the garment has as many nodes as the strip had vertices. It starts from
// the first solve's strains, which the parts carry over (solve.relax's warm_start), and so
// converges in fewer iterations than afresh (measured: 8 against 10), to the same exactly
// flat, tensile answer within the tolerance.
TEST(overlap_cut, a_split_strip_is_solved_again_with_its_new_seam_as_a_seam_from_the_first_solves_strains) {
  const RampRun warm = run_ramp(nlohmann::json::object());
  const RampRun cold = run_ramp({{"warm_start", false}});
  for (const RampRun* run : {&warm, &cold}) {
    SCOPED_TRACE(run == &warm ? "warm start" : "afresh");
    const testing::Spiral& s = run->strip;
    const RunReport& report = run->report;
    const Garment& garment = run->garment;
    ASSERT_EQ(report.stages.size(), 4u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(report.stages[i].pass, i < 2 ? 1 : 2) << i;
    EXPECT_EQ(report.stages[1].figures["pieces_split"], 1);
    EXPECT_EQ(report.stages[3].figures["pieces_split"], 0);
    EXPECT_EQ(report.stages[0].figures["equilibrium_nodes"], s.mesh.vertex_count());
    EXPECT_EQ(report.stages[2].figures["equilibrium_nodes"], s.mesh.vertex_count());
    EXPECT_TRUE(report.stages[2].figures["converged"].get<bool>());
    EXPECT_EQ(report.stages[0].figures["start"], "uniform");
    EXPECT_EQ(report.stages[0].figures["bars_started_from_strains"], 0);
    const nlohmann::json& split = report.pieces.at("p")["split"];
    EXPECT_TRUE(split["solved_again"].get<bool>());
    EXPECT_GT(split["seam_mean_strain"].get<double>(), 0.0);
    int vertices = 0;
    for (const Piece& piece : garment.pieces) {
      SCOPED_TRACE(piece.name);
      vertices += piece.mesh.vertex_count();
      EXPECT_EQ(report.pieces.at(piece.name)["split_from"], "p");
      EXPECT_LE(report.pieces.at(piece.name)["flatten"]["E_L"].get<double>(), 1e-9);
      EXPECT_TRUE(report.pieces.at(piece.name)["flatten"]["validity"]["valid"].get<bool>());
      EXPECT_LE(report.pieces.at(piece.name)["solve"]["E_theta_max"].get<double>(), 1e-9);
      EXPECT_GE(report.pieces.at(piece.name)["solve"]["strain_min"].get<double>(), 0.0);
    }
    const Seam& seam = garment.seams.at(0);
    ASSERT_EQ(seam.name, split["seam"]);
    EXPECT_EQ(vertices, s.mesh.vertex_count() + static_cast<int>(seam.side_a.vertices.size()));
    for (const Seam::Side* side : {&seam.side_a, &seam.side_b})
      for (const int e : side->edges) EXPECT_EQ(garment.pieces[side->piece].strains[e], 0.0);
    for (const auto& check : report.stages[3].figures["seams"]) EXPECT_TRUE(check["equal"].get<bool>()) << check.dump();
  }
  // Every bar the second solve does not fix started from the first solve's strain.
  int free_bars = 0;
  for (const Piece& piece : warm.garment.pieces) free_bars += static_cast<int>(piece.topology.edges.size());
  for (const Seam& seam : warm.garment.seams)
    free_bars -= static_cast<int>(seam.side_a.edges.size() + seam.side_b.edges.size());
  EXPECT_EQ(warm.report.stages[2].figures["start"], "piece_strains");
  EXPECT_EQ(warm.report.stages[2].figures["bars_started_from_strains"], free_bars);
  EXPECT_EQ(cold.report.stages[2].figures["start"], "uniform");
  const int warm_iterations = warm.report.stages[2].figures["iterations"].get<int>();
  const int cold_iterations = cold.report.stages[2].figures["iterations"].get<int>();
  EXPECT_LT(warm_iterations, cold_iterations);
  // Both end at an optimum of the same problem: the same strains to the solve's tolerance.
  ASSERT_EQ(warm.garment.pieces.size(), cold.garment.pieces.size());
  for (size_t p = 0; p < warm.garment.pieces.size(); ++p) {
    ASSERT_EQ(warm.garment.pieces[p].strains.size(), cold.garment.pieces[p].strains.size());
    for (size_t e = 0; e < warm.garment.pieces[p].strains.size(); ++e)
      EXPECT_NEAR(warm.garment.pieces[p].strains[e], cold.garment.pieces[p].strains[e], 1e-6) << p << " " << e;
  }
}

// Columns j0 to j1 of the helical ramp strip (tests/support/mesh_fixtures.h), its vertices
// computed as the strip's are, so that a column they share coincides to the bit.
TriangleMesh ramp_columns(int j0, int j1) {
  TriangleMesh mesh;
  for (int j = j0; j <= j1; ++j)
    for (int i = 0; i < 3; ++i) {
      const double r = 50.0 + 10.0 * i, phi = j * std::numbers::pi / 18;
      mesh.positions.emplace_back(r * std::cos(phi), r * std::sin(phi), 8.0 * j);
    }
  const auto id = [&](int i, int j) { return 3 * (j - j0) + i; };
  for (int j = j0; j < j1; ++j)
    for (int i = 0; i < 2; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

// The ramp with a cuff sewn to each end. The split leaves a part below half the ramp's area
// ("small_part": 0.5), which joins the cuff it is sewn to (its neighbour other than the other
// part): the seam between them goes, the cut becomes that cuff's seam with the other part, and
// the second solve solves the joined piece, whose pattern then gives its lengths exactly.
TEST(overlap_cut, a_small_part_of_a_split_joins_the_piece_it_is_sewn_to_and_is_solved_and_laid_out_with_it) {
  std::vector<Piece> cuffs;
  cuffs.push_back(make_piece("cuff_0", ramp_columns(-2, 0)));
  cuffs.push_back(make_piece("cuff_1", ramp_columns(60, 62)));
  const RampRun run = run_ramp(nlohmann::json::object(), {{"small_part", 0.5}}, std::move(cuffs));
  const RunReport& report = run.report;
  const Garment& garment = run.garment;
  ASSERT_EQ(report.stages.size(), 4u);
  EXPECT_EQ(report.stages[1].figures["pieces_split"], 1);
  EXPECT_EQ(report.stages[1].figures["parts_merged"], 1);
  EXPECT_EQ(report.stages[3].figures["pieces_split"], 0);
  EXPECT_EQ(report.stages[3].figures["parts_merged"], 0);
  const nlohmann::json& merged = report.pieces.at("p")["split"]["merged"];
  ASSERT_TRUE(merged.is_object()) << report.pieces.at("p")["split"].dump(1);
  EXPECT_EQ(merged["part"], "p_2");
  const std::string into = merged["into"].get<std::string>();
  EXPECT_TRUE(into == "cuff_0" || into == "cuff_1") << into;
  EXPECT_EQ(report.pieces.at("p_2")["merged_into"], into);
  EXPECT_LT(merged["area_fraction"].get<double>(), 0.5);
  EXPECT_TRUE(warned(report.stages[1], "p_2: the part that the split of 'p' left is small"));

  ASSERT_EQ(garment.pieces.size(), 3u);
  std::set<std::string> names;
  for (const Piece& piece : garment.pieces) names.insert(piece.name);
  EXPECT_EQ(names, (std::set<std::string>{"p_1", "cuff_0", "cuff_1"}));
  const Piece& joined = garment.pieces[garment.piece_index(into)];
  EXPECT_EQ(joined.mesh.face_count(), 8 + merged["faces"].get<int>());
  EXPECT_TRUE(joined.topology.is_disk());
  EXPECT_EQ(report.stages[2].figures["converged"], true);
  for (const Piece& piece : garment.pieces) {
    SCOPED_TRACE(piece.name);
    const nlohmann::json& entry = report.pieces.at(piece.name);
    EXPECT_LE(entry["flatten"]["E_L"].get<double>(), 1e-9);
    EXPECT_TRUE(entry["flatten"]["validity"]["valid"].get<bool>());
    EXPECT_LE(entry["solve"]["E_theta_max"].get<double>(), 1e-9);
    EXPECT_GE(entry["solve"]["strain_min"].get<double>(), 0.0);
    EXPECT_EQ(piece.flat_positions.size(), piece.mesh.positions.size());
  }
  // Two seams, each between p_1 and a cuff, their bars unstrained and their sides equally long flat.
  ASSERT_EQ(garment.seams.size(), 2u);
  for (const Seam& seam : garment.seams) {
    EXPECT_TRUE(seam.side_a.piece == garment.piece_index("p_1") || seam.side_b.piece == garment.piece_index("p_1")) << seam.name;
    for (const Seam::Side* side : {&seam.side_a, &seam.side_b})
      for (const int e : side->edges) EXPECT_EQ(garment.pieces[side->piece].strains[e], 0.0) << seam.name;
  }
  for (const auto& check : report.stages[3].figures["seams"]) EXPECT_TRUE(check["equal"].get<bool>()) << check.dump();

  // Off, the part stays a pattern of its own.
  std::vector<Piece> again;
  again.push_back(make_piece("cuff_0", ramp_columns(-2, 0)));
  again.push_back(make_piece("cuff_1", ramp_columns(60, 62)));
  const RampRun kept = run_ramp(nlohmann::json::object(), {{"small_part", 0.5}, {"merge_small_parts", false}}, std::move(again));
  EXPECT_EQ(kept.garment.pieces.size(), 4u);
  EXPECT_EQ(kept.report.stages[1].figures["parts_merged"], 0);
  EXPECT_GE(kept.garment.piece_index("p_2"), 0);
}

// One cut cannot part this strip where it turns 600 degrees or more (measured): its parts still
// lie on themselves. The split goes on where the cut parts some sampled overlap, and the part
// that still lies on itself gets a cut of its own, until every part gives its lengths: at 800
// degrees 3 parts, at 2000 degrees 11 (10 of the 16 splits a run may make) on the machine this
// was measured on, 9 on the fourteenth session's AMD EPYC, whose BLAS kernel rounds CHOLMOD's
// factorisations differently and so moves where the sampled overlaps and the cuts fall.
TEST(overlap_cut, a_strip_turning_800_or_2000_degrees_is_split_until_every_part_gives_its_lengths) {
  size_t parts_at_800 = 0;
  for (const int columns : {80, 200}) {
    SCOPED_TRACE(columns * 10);
    SpiralRun run = flatten_spiral(nlohmann::json::object(), LengthUnit::mm, columns);
    EXPECT_GE(run.garment.pieces.size(), 3u);
    EXPECT_LE(run.garment.pieces.size(), 17u);  // 16 splits at most
    if (columns == 80) parts_at_800 = run.garment.pieces.size();
    if (columns == 200) EXPECT_GT(run.garment.pieces.size(), parts_at_800) << "the longer spiral needs more cuts";
    std::set<std::string> names;
    for (const Piece& piece : run.garment.pieces) {
      const nlohmann::json& flatten = run.report.pieces.at(piece.name)["flatten"];
      EXPECT_TRUE(flatten["validity"]["valid"].get<bool>()) << piece.name;
      EXPECT_LE(flatten["E_L"].get<double>(), 1e-9) << piece.name;
      EXPECT_EQ(piece.name.rfind("p_", 0), 0u) << piece.name << ": parts of parts are numbered on from p";
      names.insert(piece.name);
    }
    EXPECT_EQ(names.size(), run.garment.pieces.size());
    EXPECT_GE(run.garment.seams.size(), run.garment.pieces.size() - 1);
    for (const auto& seam : run.record.figures["seams"]) EXPECT_TRUE(seam["equal"].get<bool>()) << seam.dump();
  }
}

// An anchor on the cut goes to the larger part, where its vertex is now on the boundary, on a
// node of the new seam: the split's record names it, and the patterns' wear figures take its
// pressure over both parts' bars.
TEST(overlap_cut, an_anchor_on_the_cut_is_kept_on_the_larger_part_on_a_node_of_the_new_seam) {
  const nlohmann::json points = flatten_spiral(nlohmann::json::object(), LengthUnit::mm)
                                    .report.pieces.at("p")["flatten"]["overlap_cut"]["points"];
  ASSERT_GE(points.size(), 3u);
  const testing::Spiral s = testing::flat_spiral_strip(40);
  const Vec3 at(points[1][0].get<double>(), points[1][1].get<double>(), points[1][2].get<double>());
  int vertex = -1;
  for (int v = 0; v < s.mesh.vertex_count(); ++v)
    if ((s.mesh.positions[v] - at).norm() < 1e-9) vertex = v;
  ASSERT_GE(vertex, 0);
  SpiralRun run = flatten_spiral(nlohmann::json::object(), LengthUnit::mm, 40, {Anchor{.value = 50, .vertex = vertex}});
  ASSERT_EQ(run.garment.pieces.size(), 2u);
  ASSERT_EQ(run.garment.pieces[0].anchors.size(), 1u);
  EXPECT_TRUE(run.garment.pieces[1].anchors.empty());
  const Piece& first = run.garment.pieces[0];
  EXPECT_EQ(first.mesh.positions[first.anchors[0].vertex], at);
  EXPECT_TRUE(first.topology.is_boundary_vertex[first.anchors[0].vertex]);
  const nlohmann::json& split = run.report.pieces.at("p")["split"];
  EXPECT_EQ(split["anchors_on_cut"], nlohmann::json::array({vertex})) << split.dump();
  const auto worn = garment_wear_figures(run.garment, {&run.garment.pieces[0].flat_positions, &run.garment.pieces[1].flat_positions});
  ASSERT_TRUE(worn[0]);
  ASSERT_EQ(worn[0]->anchors.size(), 1u);
  EXPECT_EQ(worn[0]->anchors[0].sewn_vertices, 2);
  EXPECT_TRUE(worn[0]->anchors[0].pressure.has_value());
}

// A run splits at most 16 times: a strip turning 4000 degrees ends with 17 pieces, the one
// left lying on itself keeps one pattern (from Tutte's embedding, valid, missing its lengths),
// and a warning says why it was not split.
TEST(overlap_cut, splits_stop_at_sixteen_a_run_and_say_so) {
  SpiralRun run = flatten_spiral(nlohmann::json::object(), LengthUnit::mm, 400);
  EXPECT_EQ(run.garment.pieces.size(), 17u);
  int missing = 0;
  for (const Piece& piece : run.garment.pieces) {
    const nlohmann::json& flatten = run.report.pieces.at(piece.name)["flatten"];
    EXPECT_TRUE(flatten["validity"]["valid"].get<bool>()) << piece.name;
    missing += flatten["E_L"].get<double>() > 1e-9;
  }
  EXPECT_GE(missing, 1);
  // The warning of a piece left lying on itself gives the cap as the reason.
  int capped = 0;
  for (const Piece& piece : run.garment.pieces)
    if (run.report.pieces.at(piece.name)["flatten"]["E_L"].get<double>() > 1e-9)
      capped += warned(run.record, piece.name + ": its relaxed lengths are exactly flat") &&
                warned(run.record, "not split: this run split 16 pieces already");
  EXPECT_EQ(capped, missing);
}

// The cap is per run: splits the first pass made (each piece split has its record) count on the
// second.
TEST(overlap_cut, the_split_cap_counts_the_splits_of_the_first_pass) {
  const testing::Spiral s = testing::flat_spiral_strip(40);
  SpiralRun run;
  run.garment.pieces.push_back(make_piece("p", s.mesh));
  run.garment.pieces[0].rest_lengths = s.lengths;
  run.garment.pieces[0].strains.assign(s.lengths.size(), 0.1);
  for (int i = 0; i < 16; ++i) run.report.pieces["q" + std::to_string(i)]["split"] = {{"pass", 1}, {"solved_again", false}};
  flatten_again(run, nlohmann::json::object(), LengthUnit::mm, 2);
  EXPECT_EQ(run.garment.pieces.size(), 1u);
  EXPECT_EQ(run.record.figures["pieces_split"], 0);
  EXPECT_TRUE(warned(run.record, "not split: this run split 16 pieces already"));
}

}  // namespace
}  // namespace pattern
