// The scenes in meshes/scenes/ that cut and remesh bodies from ../shared/meshes, run stage by
// stage through the built-in stages (the same stages `pattern run` plans), and checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <set>

#include "pattern/error.h"
#include "pattern/io/output_dir.h"
#include "pattern/io/scene.h"
#include "pattern/mesh/geometry.h"
#include "pattern/pipeline/pipeline.h"
#include "pattern/pipeline/registry.h"
#include "pattern/solve/axis_anchors.h"
#include "pattern/solve/relax.h"
#include "pattern/stage.h"
#include "remesh/scene_cut.h"
#include "support/run_tool.h"
#include "support/shared_meshes.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

namespace fs = std::filesystem;

struct Chain {
  Garment garment;
  RunReport report;
};

// Runs `stages` in order on the scene, as the pipeline does (run_planned_stages: a stage may
// send the run back once, as flatten.lengths does after a split).
Chain run_chain(const fs::path& scene_file, const std::vector<std::string>& stages, const fs::path& output,
                std::function<void(Scene&)> edit = {}) {
  Scene scene = load_scene(scene_file);
  if (edit) edit(scene);
  scene.output = output;
  OutputDir out(output);
  Plan plan;
  for (const auto& name : stages) {
    PlannedStage& planned = plan.stages.emplace_back();
    planned.stage = builtin_registry().find(name);
    if (!planned.stage) throw Error(ErrorCode::internal, "no stage " + name);
    planned.runs = true;
    const StageInfo& info = planned.stage->info();
    nlohmann::json section;
    if (!info.section.empty() && scene.sections.contains(info.section)) section = scene.sections[info.section];
    planned.options = Options::parse(info.options, section, info.section.empty() ? info.name : info.section);
  }
  Chain chain;
  run_planned_stages(plan, scene, chain.garment, out, chain.report);
  return chain;
}

fs::path scene_path(const std::string& name) { return testing::cut_scene_path(name); }

const std::vector<std::string> to_tags = {"io.import", "mesh.validate", "seams.cut", "mesh.remesh", "seams.tag"};

using testing::count_kind;

// The stage's last record (its second pass, where the run went back to it).
const StageRecord& record_of(const Chain& chain, const std::string& name) {
  for (auto r = chain.report.stages.rbegin(); r != chain.report.stages.rend(); ++r)
    if (r->name == name) return *r;
  throw Error(ErrorCode::internal, "stage did not run: " + name);
}


// The relative difference of the flat lengths of a seam's two sides (1 where a side has no
// pattern).
double sewn_length_difference(const Garment& g, const Seam& seam) {
  const Piece &a = g.pieces[seam.side_a.piece], &b = g.pieces[seam.side_b.piece];
  EXPECT_EQ(a.flat_positions.size(), a.mesh.positions.size()) << a.name;
  EXPECT_EQ(b.flat_positions.size(), b.mesh.positions.size()) << b.name;
  if (a.flat_positions.size() != a.mesh.positions.size() || b.flat_positions.size() != b.mesh.positions.size())
    return 1.0;
  EXPECT_EQ(seam.side_a.vertices.size(), seam.side_b.vertices.size());
  double la = 0, lb = 0;
  for (size_t i = 0; i + 1 < seam.side_a.vertices.size(); ++i) {
    la += (a.flat_positions[seam.side_a.vertices[i + 1]] - a.flat_positions[seam.side_a.vertices[i]]).norm();
    lb += (b.flat_positions[seam.side_b.vertices[i + 1]] - b.flat_positions[seam.side_b.vertices[i]]).norm();
  }
  return std::abs(la - lb) / std::max(la, lb);
}

// The largest of those over all seams.
double worst_sewn_length_difference(const Garment& g) {
  double worst = 0.0;
  for (const auto& seam : g.seams) worst = std::max(worst, sewn_length_difference(g, seam));
  return worst;
}

const std::vector<std::string> to_flat = {"io.import", "mesh.validate", "seams.cut", "mesh.remesh", "seams.tag",
                                          "anchors.place", "solve.relax", "flatten.lengths"};

void expect_remesh_quality(const Chain& chain) {
  for (const auto& piece : chain.garment.pieces) {
    SCOPED_TRACE(piece.name);
    if (chain.report.pieces[piece.name].contains("split_from")) continue;  // a part made after remeshing
    const auto& after = chain.report.pieces[piece.name]["remesh"]["after"];
    ASSERT_TRUE(after.is_object());
    EXPECT_GE(after["min_angle_deg"].get<double>(), 20.0);
    EXPECT_GE(after["fraction_within_aspect"].get<double>(), 0.95);
  }
}

TEST(scenes, knee_sleeve_scene_gives_one_piece_with_a_self_seam_and_two_free_cuffs) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("knee_sleeve"), to_tags, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 1u);
  EXPECT_EQ(chain.garment.pieces[0].name, "knee_sleeve");
  ASSERT_EQ(chain.garment.seams.size(), 1u);
  EXPECT_EQ(chain.garment.seams[0].side_a.piece, chain.garment.seams[0].side_b.piece);
  EXPECT_EQ(chain.garment.pieces[0].topology.boundary_loops.size(), 1u);
  EXPECT_GT(count_kind(chain.garment.pieces[0], EdgeKind::free), 0);
  expect_remesh_quality(chain);
}

// Issue 6's acceptance 4 for the free knee sleeve (no anchor): its optimum has most bars slack.
// Before the eighth session that broke the bound active set down and the interior-point method
// took over (docs/solver.md item 12); either way the solve must converge first-order optimal to
// exactly flat, tensile lengths, with the sewn seam unstretched. (Before the triangle rows could
// stay in the working set, item 10, it stalled at stationarity 8e-3.)
TEST(scenes, knee_sleeve_without_anchors_converges_exactly_flat_and_tensile) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("knee_sleeve"), to_tags, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 1u);
  ASSERT_TRUE(chain.garment.pieces[0].anchors.empty()) << "the chain stops before anchors.place";
  const RelaxResult r = relax_lengths(chain.garment, {});
  ASSERT_FALSE(r.history.empty());
  EXPECT_TRUE(r.converged) << r.iterations << " iterations, stationarity " << r.history.back().stationarity;
  EXPECT_GE(r.history.back().stationarity, 0.0);
  EXPECT_LE(r.history.back().stationarity, 1e-5);
  EXPECT_FALSE(r.projected_flat);
  const auto& m = r.pieces[0].metrics;
  EXPECT_LE(m.E_theta_max, 1e-9);
  EXPECT_GE(m.strain_min, 0.0);
  EXPECT_GT(m.strain_mean, 0.0) << "a knee is not developable: flat lengths need strain";
  const Piece& piece = chain.garment.pieces[0];
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.edge_kind[e] == EdgeKind::sewn) EXPECT_EQ(r.pieces[0].strains[e], 0.0);
}

void expect_first_order_optimal_by_the_active_set(const RelaxResult& r) {
  ASSERT_FALSE(r.history.empty());
  EXPECT_TRUE(r.converged) << r.iterations << " iterations";
  EXPECT_FALSE(r.stalled);
  EXPECT_EQ(r.interior_point_from, -1) << "the active set alone";
  EXPECT_GE(r.history.back().stationarity, 0.0);
  EXPECT_LE(r.history.back().stationarity, 1e-5) << r.iterations << " iterations";
  for (const std::string& w : r.warnings) EXPECT_EQ(w.find("did not converge"), std::string::npos) << w;
  for (const auto& piece : r.pieces) {
    EXPECT_LE(piece.metrics.E_theta_max, 1e-9);
    EXPECT_GE(piece.metrics.strain_min, 0.0);
    for (const AnchorResult& a : piece.anchors) {
      ASSERT_TRUE(a.achieved.has_value());
      EXPECT_NEAR(*a.achieved / a.value, 1.0, 0.01) << "anchor at vertex " << a.vertex;
    }
  }
}

// The knee sleeve with the benchmark's three anchors stalled in the bound active set, flat but
// short of first-order optimality, until the eighth session (then the interior-point method
// took it on from the stall in 65 iterations); with the step's bounds found by pivoting, and
// blocking rows in the working set, the active set converges by itself.
TEST(scenes, anchored_knee_sleeve_converges_first_order_optimal_by_the_active_set) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  Chain chain = run_chain(scene_path("knee_sleeve"), to_tags, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 1u);
  // The benchmark's three anchors (bench_acceptance, axis_anchors.h).
  const AxisAnchors placed = add_axis_anchors(chain.garment, 3, PressureModel::membrane);
  ASSERT_EQ(placed.anchors.size(), 3u);
  const RelaxResult r = relax_lengths(chain.garment, {});
  expect_first_order_optimal_by_the_active_set(r);
  ASSERT_EQ(r.pieces[0].anchors.size(), 3u);
}

// The liner's back half with the benchmark's one anchor: its steps run into the row of one
// triangle, outside the working set, whose violation grows in proportion to the step. Met only
// through the merit function, that held the solve at stationarity 0.62 until the damping had
// stopped every step (a stall, and the interior-point method after it, which did not converge
// in its budget). The row now joins the working set: within the iteration, where the step
// would cross it (rows_joined, docs/solver.md item 17), or through the ratio test, which cuts
// the step at the row (blocked).
TEST(scenes, liner_with_one_anchor_converges_first_order_optimal_once_its_blocking_triangle_joins_the_working_set) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  Chain chain = run_chain(scene_path("liner"), to_tags, dir / "out");
  const int back = chain.garment.piece_index("back");
  ASSERT_GE(back, 0);
  for (const Piece& piece : chain.garment.pieces) ASSERT_TRUE(piece.anchors.empty()) << "the chain stops before anchors.place";
  // The benchmark's one anchor (bench_acceptance, axis_anchors.h), on the back half.
  const AxisAnchors placed = add_axis_anchors(chain.garment, 1, PressureModel::membrane);
  ASSERT_EQ(placed.piece, back);
  const RelaxResult r = relax_lengths(chain.garment, {});
  expect_first_order_optimal_by_the_active_set(r);
  int joined = 0;
  for (const RelaxIteration& h : r.history) joined += h.blocked + h.rows_joined;
  EXPECT_GT(joined, 0) << "no step met a blocking row: this test no longer covers rows joining the working set";
}

TEST(scenes, forearm_scene_gives_front_and_back_sewn_on_two_seams) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("forearm_two_piece"), to_tags, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 2u);
  EXPECT_GE(chain.garment.piece_index("front"), 0);
  EXPECT_GE(chain.garment.piece_index("back"), 0);
  EXPECT_EQ(chain.garment.seams.size(), 2u);
  expect_remesh_quality(chain);
}

// Until the eighth session the step test passed on the free forearm sleeve while 35 bars
// locked on the bound by the old anti-cycling rule still wanted to leave it (stationarity 0.64,
// the other bars optimal to 1e-7). Bound pivoting needs no locks: every step's QP is solved,
// and the solve converges first-order optimal by the active set alone, every QP within its cap.
TEST(scenes, free_forearm_sleeve_converges_first_order_optimal_by_the_active_set) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("forearm_two_piece"), to_tags, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 2u);
  const RelaxResult r = relax_lengths(chain.garment, {});
  ASSERT_EQ(r.pieces.size(), 2u);
  expect_first_order_optimal_by_the_active_set(r);
  for (const RelaxIteration& h : r.history)
    if (h.stationarity >= 0) EXPECT_LT(h.qp_solves, 20) << "a QP that did not settle";
}

// A designer's second run (solver.start_from): the forearm sleeve with the benchmark's one
// anchor, solved, then asked 10 % more pressure and started from the first solve's strains
// (RelaxStart::piece_strains), converges in fewer iterations than afresh, to the same
// optimum. Its start's bars at zero start on the bound: started with none held (and the
// damping at 1e-5) it took 58 iterations and 34 s (docs/solver.md item 23; measured: 5
// iterations against 17 afresh).
TEST(scenes, forearm_sleeve_asked_more_pressure_converges_faster_from_its_last_strains) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  Chain chain = run_chain(scene_path("forearm_two_piece"), to_tags, dir / "out");
  add_axis_anchors(chain.garment, 1, PressureModel::membrane);
  RelaxOptions options;
  options.max_seconds = 60;
  const RelaxResult first = relax_lengths(chain.garment, options);
  ASSERT_TRUE(first.converged);
  for (Piece& piece : chain.garment.pieces)
    for (Anchor& anchor : piece.anchors) anchor.value *= 1.1;
  const RelaxResult fresh = relax_lengths(chain.garment, options);
  for (size_t p = 0; p < chain.garment.pieces.size(); ++p) chain.garment.pieces[p].strains = first.pieces[p].strains;
  options.start = RelaxStart::piece_strains;
  const RelaxResult warm = relax_lengths(chain.garment, options);
  ASSERT_TRUE(fresh.converged);
  ASSERT_TRUE(warm.converged) << warm.iterations << " iterations, time limited: " << warm.time_limited;
  EXPECT_GT(warm.bars_started_from_strains, 0);
  EXPECT_LT(2 * warm.iterations, fresh.iterations);
  // The same optimum, or a lower one (a warm start may find it, docs/solver.md item 23).
  EXPECT_LE(warm.final_residual_norm2 / fresh.final_residual_norm2, 1.0 + 1e-3);
  for (const PieceRelaxResult& piece : warm.pieces) {
    EXPECT_LE(piece.metrics.E_theta_max, 1e-9) << piece.name;
    EXPECT_GE(piece.metrics.strain_min, 0.0) << piece.name;
    ASSERT_TRUE(piece.metrics.E_P_relative.has_value() || piece.anchors.empty());
    if (piece.metrics.E_P_relative) EXPECT_LT(*piece.metrics.E_P_relative, 1e-3) << piece.name;
  }
}

// MakeHuman's meshes are Y up, and the scene says so ("up": "+y"): the forearm's patterns
// stand as the arm hangs, their flat y following the body's height (the geometric patterns
// here, without a solve: correlation 0.952 and 0.923 over the vertices; in MakeHuman's A pose
// the forearm's axis is about 61 degrees from vertical). Taken as +z, as before the scene could say, they came out
// upside down: -0.863 and -0.842.
TEST(scenes, makehuman_patterns_stand_upright_with_the_scenes_y_up) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  const auto correlation = [](const Piece& piece) {
    const int n = piece.mesh.vertex_count();
    double mf = 0, mb = 0;
    for (int v = 0; v < n; ++v) {
      mf += piece.flat_positions[v].y() / n;
      mb += piece.mesh.positions[v].y() / n;
    }
    double ff = 0, bb = 0, fb = 0;
    for (int v = 0; v < n; ++v) {
      const double f = piece.flat_positions[v].y() - mf, b = piece.mesh.positions[v].y() - mb;
      ff += f * f;
      bb += b * b;
      fb += f * b;
    }
    return fb / std::sqrt(ff * bb);
  };
  std::vector<std::string> stages = to_tags;
  stages.push_back("flatten.lengths");
  for (const bool scene_up : {true, false}) {
    Chain chain = run_chain(scene_path("forearm_two_piece"), stages, dir / (scene_up ? "y" : "z"), [&](Scene& scene) {
      ASSERT_EQ(scene.up, Vec3::UnitY());
      if (!scene_up) scene.up = Vec3::UnitZ();
    });
    ASSERT_EQ(chain.garment.pieces.size(), 2u);
    for (const Piece& piece : chain.garment.pieces) {
      ASSERT_EQ(piece.flat_positions.size(), piece.mesh.positions.size()) << piece.name;
      if (scene_up)
        EXPECT_GT(correlation(piece), 0.9) << piece.name;
      else
        EXPECT_LT(correlation(piece), 0.5) << piece.name;
    }
  }
}

// Issue 6's acceptance 4, paper mode: the forearm sleeve with the benchmark's four anchors
// (s = 1, as the paper's Table 1 runs) reaches Table 1's errors with eq. 22 read as a mean over
// nodes (docs/solver.md, "The reading this project reports Table 1 in"). The benchmark measured
// E_theta max 0.0019, E_theta mean 3.7e-4, E_F per node 2.8e-5, E_P 9.2e-8 here.
TEST(scenes, forearm_sleeve_in_paper_mode_reaches_table_1_with_eq_22_read_per_node) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  Chain chain = run_chain(scene_path("forearm_two_piece"), to_tags, dir / "out");
  chain.garment.material.s = 1.0;
  const AxisAnchors placed = add_axis_anchors(chain.garment, 4, PressureModel::paper);
  ASSERT_EQ(placed.anchors.size(), 4u);
  RelaxOptions options;
  options.mode = RelaxMode::paper;
  const RelaxResult r = relax_lengths(chain.garment, options);
  EXPECT_EQ(r.iterations, 500) << "the paper's iteration stops at its 500 (it never reached 1e-5 here)";
  ASSERT_GT(r.equilibrium_nodes, 0);
  EXPECT_LE(r.E_F / r.equilibrium_nodes, 3.2e-3);
  for (const auto& piece : r.pieces) {
    EXPECT_LE(piece.metrics.E_theta_max, 0.038) << piece.name;
    EXPECT_LE(piece.metrics.E_theta_mean, 2.8e-3) << piece.name;
    if (piece.metrics.E_P) EXPECT_LE(*piece.metrics.E_P, 1.6e-4) << piece.name;
    EXPECT_GE(piece.metrics.strain_min, 0.0) << piece.name;
  }
}

TEST(scenes, tights_scene_cuts_sixteen_disks_sewn_on_thirty_four_seams_with_quality) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  std::vector<std::string> stages = to_tags;
  stages.push_back("anchors.place");
  const Chain chain = run_chain(scene_path("tights"), stages, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 16u);
  std::vector<std::string> names;
  for (const char* side : {"left", "right"})
    for (const char* part : {"front", "back", "sleeve_front", "sleeve_back", "leg_front", "leg_back", "foot_outer", "foot_inner"})
      names.push_back(std::string(side) + "_" + part);
  for (const auto& name : names) {
    const int p = chain.garment.piece_index(name);
    ASSERT_GE(p, 0) << name;
    EXPECT_EQ(chain.garment.pieces[p].topology.boundary_loops.size(), 1u) << name;
    EXPECT_EQ(chain.garment.pieces[p].anchors.size(), 1u) << name;  // no piece left undetermined
  }
  // acceptance_test.cpp counts them: 13 per side, 4 between torso fronts and backs, 4 across the centre.
  EXPECT_EQ(chain.garment.seams.size(), 34u);
  expect_remesh_quality(chain);
  // The cut reads the group that io.import selected, not the file again.
  EXPECT_EQ(record_of(chain, "seams.cut").figures["region_faces"], 5300);
}

// The whole chain on the tights at 16 mm (15.3k faces, every piece sewn all round): each solve
// takes about 3 minutes on two cores, and there are two, so it runs only when PATTERN_SLOW_TESTS
// is set. Since the eighth session's bound pivoting and ratio test the solve converges
// first-order optimal (346 iterations then, 208 since the fourteenth session's solver changes
// on its machine, 89 since the sixteenth's; before, it stalled flat after about 25, short of
// optimality). One piece, right_back at this resolution, has exactly flat lengths whose exact
// layout crosses its own boundary, so no one pattern of it gives them; the flattening splits it
// along the cut it finds (flatten.split_overlap) into two patterns that do, sewn by a new seam,
// and the run solves again with that seam as a seam (flatten.solve_again; 392 iterations, 231
// since the fourteenth session, 65 since the sixteenth, 25 from the first solve's strains
// since the twenty-first) and
// flattens again. Since the twenty-second session the split's 3-face corner joins right_front,
// which it is sewn to, before the second solve (flatten.merge_small_parts), so the garment keeps
// 16 pieces. So every pattern gives its lengths exactly, without a flip or a crossing,
// every seam, the new one and the two it divides included, has one flat length on both sides,
// and the new seam's bars are unstrained like every seam's. (docs/remesh_and_cut.md)
TEST(scenes, tights_chain_gives_exact_valid_patterns_whose_sewn_sides_match_splitting_what_does_not_embed) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  if (!std::getenv("PATTERN_SLOW_TESTS")) GTEST_SKIP() << "slow (solves 15k faces for minutes): set PATTERN_SLOW_TESTS=1";
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("tights"), to_flat, dir / "out", [](Scene& scene) {
    scene.sections["remesh"]["target_edge_length"] = 16.0;
    // So that an invalid pattern is reported below for every piece, not as the first one's error.
    scene.sections["flatten"]["require_valid"] = false;
  });
  expect_remesh_quality(chain);
  // Both solves, the piece as one and its parts with the new seam, converge optimal.
  int solves = 0;
  for (const StageRecord& record : chain.report.stages) {
    if (record.name != "solve.relax") continue;
    SCOPED_TRACE(record.pass);
    EXPECT_EQ(record.pass, ++solves);
    EXPECT_TRUE(record.figures["converged"].get<bool>()) << record.figures["iterations"];
    EXPECT_LE(record.figures["history"]["stationarity"].back().get<double>(), 1e-5);
    // Issue 6 asks for tens of iterations, not hundreds: 89 and 65 since the sixteenth
    // session's curvature ladder (docs/solver.md items 18 and 19), 125 and 133 before it.
    EXPECT_LT(record.figures["iterations"].get<int>(), 100);
  }
  ASSERT_EQ(solves, 2);
  // The second solve starts from the first one's strains (solve.relax's warm_start), which the
  // parts carry over, and so takes far fewer iterations: 40 against 71 (twenty-second session,
  // with right_back's corner joined to right_front and the curvature ladder's 0.99 rung; 37
  // against 89 without the rung, where afresh the second solve took 65; before the join, with
  // the corner a piece of its own, 25 against 82).
  const auto solve_of_pass = [&](int pass) {
    return std::find_if(chain.report.stages.begin(), chain.report.stages.end(),
                        [pass](const StageRecord& r) { return r.name == "solve.relax" && r.pass == pass; });
  };
  ASSERT_NE(solve_of_pass(1), chain.report.stages.end());
  ASSERT_NE(solve_of_pass(2), chain.report.stages.end());
  const StageRecord& first_solve = *solve_of_pass(1);
  const StageRecord& second_solve = *solve_of_pass(2);
  EXPECT_EQ(second_solve.figures["start"], "piece_strains");
  EXPECT_GT(second_solve.figures["bars_started_from_strains"].get<int>(), 0);
  EXPECT_LE(3 * second_solve.figures["iterations"].get<int>(), 2 * first_solve.figures["iterations"].get<int>());
  for (const auto& piece : chain.garment.pieces) {
    SCOPED_TRACE(piece.name);
    const auto& report = chain.report.pieces[piece.name];
    if (report.contains("solve")) EXPECT_LT(report["solve"]["E_theta_max"].get<double>(), 1e-9);  // at most 2.1e-13
    const auto& validity = report["flatten"]["validity"];
    EXPECT_EQ(validity["flipped_triangles"].get<int>(), 0);
    EXPECT_EQ(validity["boundary_crossings"].get<int>(), 0);
    EXPECT_EQ(validity["non_finite_positions"].get<int>(), 0);
    EXPECT_LE(report["flatten"]["E_L"].get<double>(), 1e-9);
    // No cut is proposed for a pattern that gives its lengths, even where their least-squares
    // layout only touched its own boundary (measured: three pieces, 1e-11 from valid).
    EXPECT_FALSE(report["flatten"].contains("overlap_cut")) << report["flatten"]["overlap_cut"];
  }
  // The pieces that were split: as one, the exact layout realised their lengths but crossed its
  // boundary, and the cut parts what lies on itself, checked by laying out both parts.
  size_t splits = 0, divided_runs = 0, merges = 0, joined_seams = 0, concatenated_seams = 0;
  for (const auto& [name, report] : chain.report.pieces.items()) {
    if (!report.contains("split")) continue;
    SCOPED_TRACE(name);
    ++splits;
    EXPECT_GT(report["flatten"]["E_L"].get<double>(), 1e-9);
    EXPECT_LE(report["flatten"]["E_L_layout"].get<double>(), 1e-9);
    const auto& cut = report["flatten"]["overlap_cut"];
    EXPECT_GT(cut["crossings"].get<int>(), 0);
    EXPECT_TRUE(cut["parts_valid"].get<bool>());
    // A divided seam's runs are the garment's seams, but for those a merge took (joined, renamed
    // or concatenated; its record names them).
    std::set<std::string> merged_away;
    if (report["split"].contains("merged")) {
      const auto& merged = report["split"]["merged"];
      for (const auto& seam : merged["joined_seams"]) merged_away.insert(seam.get<std::string>());
      for (const auto& renamed : merged["renamed_seams"]) merged_away.insert(renamed["seam"].get<std::string>());
      for (const auto& names : merged["concatenated_seams"])
        for (size_t k = 0; k + 1 < names.size(); ++k) merged_away.insert(names[k].get<std::string>());
    }
    for (const auto& divided : report["split"]["divided_seams"]) {
      divided_runs += divided["into"].size() - 1;
      for (const auto& run : divided["into"])
        EXPECT_TRUE(merged_away.contains(run.get<std::string>()) ||
                    std::any_of(chain.garment.seams.begin(), chain.garment.seams.end(),
                                [&](const Seam& s) { return s.name == run.get<std::string>(); }))
            << run;
    }
    // The run solved again with the new seam as a seam: its bars had been stretched as the
    // piece solved as one (by 41 % on right_back); below, every seam's are unstrained.
    EXPECT_TRUE(report["split"]["solved_again"].get<bool>());
    EXPECT_GT(report["split"]["seam_mean_strain"].get<double>(), 0.1);
    // A part below 5 % of the piece's area joins the piece it is sewn to (flatten.merge_small_parts):
    // right_back's 3-face corner joins right_front, and the new seam runs on from theirs.
    if (report["split"].contains("merged")) {
      const auto& merged = report["split"]["merged"];
      ++merges;
      EXPECT_LT(merged["area_fraction"].get<double>(), 0.05);
      EXPECT_EQ(chain.report.pieces[merged["part"].get<std::string>()]["merged_into"], merged["into"]);
      EXPECT_LT(chain.garment.piece_index(merged["part"].get<std::string>()), 0);
      EXPECT_GE(chain.garment.piece_index(merged["into"].get<std::string>()), 0);
      joined_seams += merged["joined_seams"].size();
      concatenated_seams += merged["concatenated_seams"].size();
    }
    std::cout << name << ": split along a cut of " << cut["length_mm"] << " mm, " << cut["points"].size()
              << " points, separating " << cut["separated"] << " of " << cut["overlaps"] << " overlaps (" << cut["crossings"]
              << " crossings), as one piece E_L " << report["flatten"]["E_L"] << "; " << report["split"].dump() << std::endl;
  }
  EXPECT_GE(splits, 1u) << "right_back's lengths do not embed at 16 mm";
  // Flattened twice: the second pass, checked above, splits nothing more.
  EXPECT_EQ(record_of(chain, "flatten.lengths").pass, 2);
  EXPECT_EQ(record_of(chain, "flatten.lengths").figures["pieces_split"], 0);
  EXPECT_LE(splits, 2u) << "most pieces must embed";
  EXPECT_EQ(chain.garment.pieces.size(), 16u + splits - merges);
  // 34 seams of the scene; per split the new one, and a run more per seam its cut divided; per
  // part merged, a seam less for each it was joined by, and for each two that became one.
  EXPECT_EQ(chain.garment.seams.size(), 34u + splits + divided_runs - joined_seams - concatenated_seams);
  std::set<std::string> seam_names;
  for (const auto& seam : chain.garment.seams) {
    SCOPED_TRACE(seam.name);
    EXPECT_TRUE(seam_names.insert(seam.name).second) << "two seams of one name";
    EXPECT_LT(sewn_length_difference(chain.garment, seam), 1e-6);  // measured: 1.7e-15 before the splits
    // Solved as a seam: the split's new seam too (its bars stretched by 41 % before), with the
    // rest of it that the merge continued.
    for (const Seam::Side* side : {&seam.side_a, &seam.side_b}) {
      const Piece& piece = chain.garment.pieces[side->piece];
      const std::vector<double> lengths = edge_lengths(piece.mesh, piece.topology);
      for (const int e : side->edges) {
        EXPECT_EQ(piece.strains[e], 0.0);
        EXPECT_NEAR(piece.rest_lengths[e], lengths[e], 1e-12 * lengths[e]);
      }
    }
  }
  // No pattern is a split's small corner: a split whose part was not merged left two parts of
  // more than 20 faces each.
  for (const auto& [name, report] : chain.report.pieces.items())
    if (report.contains("split") && !report["split"].contains("merged"))
      for (const auto& faces : report["split"]["faces"]) EXPECT_GT(faces.get<int>(), 20) << name;
}

TEST(scenes, a_seam_point_off_the_body_fails_the_cut_stage_with_a_scene_error) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  try {
    run_chain(scene_path("knee_sleeve"), to_tags, dir / "out",
              [](Scene& scene) { scene.sections["cut"]["curves"][0]["points"][3] = {0.02, 0.5, 0.06}; });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("seams.cut: curve 'back' point 4 of 7"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("off the surface"), std::string::npos) << e.message();
  }
}

TEST(scenes, an_unknown_key_in_a_curve_is_a_scene_error_listing_the_allowed_keys) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  try {
    run_chain(scene_path("knee_sleeve"), to_tags, dir / "out",
              [](Scene& scene) { scene.sections["cut"]["curves"][0]["pts"] = nlohmann::json::array(); });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("cut.curves[0]: unknown key \"pts\""), std::string::npos) << e.message();
    EXPECT_NE(e.hint().find("closed"), std::string::npos) << e.hint();
  }
}

// `pattern validate` plans the scenes as users run them.
TEST(scenes, pattern_validate_accepts_the_cut_scenes) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  for (const char* name : {"knee_sleeve", "forearm_two_piece", "tights"}) {
    const auto run = testing::run_tool({"validate", scene_path(name).string()});
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.err;
  }
}

// A band on the knee sleeve's top cuff: that cuff's edges become sewn to no piece (unstretched
// bars for the solver), the bottom cuff stays free, and report and preview say so.
TEST(scenes, a_band_named_by_a_point_in_the_top_cuff_sews_that_cuff_only) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("knee_sleeve"), to_tags, dir / "out", [](Scene& scene) {
    scene.bands.push_back({"top_band", Vec3(0, 0, 20)});  // the middle of the cuff at z = 0.2 dm
  });
  ASSERT_EQ(chain.garment.pieces.size(), 1u);
  const Piece& piece = chain.garment.pieces[0];
  int band = 0, free_top = 0, free_bottom = 0;
  for (int e = 0; e < piece.topology.edge_count(); ++e) {
    const double z = piece.mesh.positions[piece.topology.edges[e][0]].z();
    if (piece.edge_kind[e] == EdgeKind::sewn && piece.edge_seam[e] < 0) {
      ++band;
      EXPECT_NEAR(z, 20.0, 1e-6);
    }
    if (piece.edge_kind[e] == EdgeKind::free) (z > 0 ? free_top : free_bottom) += 1;
  }
  EXPECT_GT(band, 20);
  EXPECT_EQ(free_top, 0);
  EXPECT_GT(free_bottom, 20);
  const auto& figures = record_of(chain, "seams.tag").figures;
  ASSERT_EQ(figures["bands"].size(), 1u);
  EXPECT_EQ(figures["bands"][0]["name"], "top_band");
  EXPECT_EQ(figures["bands"][0]["edges"], band);
  EXPECT_EQ(chain.report.pieces["knee_sleeve"]["seams"]["band_edges"], band);
}

// With "seams": "none", a band still applies; and since an opening is a maximal run of free
// edges, the cut's unsewn sides belong to it: the band takes the knee sleeve's whole outline.
TEST(scenes, a_band_applies_without_seams_to_the_whole_free_run) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("knee_sleeve"), to_tags, dir / "out", [](Scene& scene) {
    scene.seam_mode = SeamMode::none;
    scene.bands.push_back({"top_band", Vec3(0, 0, 20)});
  });
  EXPECT_TRUE(chain.garment.seams.empty());
  EXPECT_TRUE(chain.garment.sewn_nodes.empty());
  EXPECT_EQ(record_of(chain, "seams.tag").status, StageStatus::ran);
  const Piece& piece = chain.garment.pieces.at(0);
  ASSERT_EQ(piece.topology.boundary_loops.size(), 1u);
  EXPECT_EQ(count_kind(piece, EdgeKind::free), 0);
  EXPECT_EQ(count_kind(piece, EdgeKind::sewn), static_cast<int>(piece.topology.boundary_loops[0].size()));
}

// The same band from a scene file, through the tool: seams_preview.ply draws it magenta.
TEST(scenes, the_seams_preview_draws_a_band_in_its_own_colour) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  nlohmann::json j = nlohmann::json::parse(testing::read_file(scene_path("knee_sleeve")), nullptr, true, true);
  j["pieces"][0]["mesh"] = mesh.string();
  j["bands"] = nlohmann::json::parse(R"([{"name": "top_band", "point": [0, 0, 0.2]}])");
  const fs::path file = dir / "knee.json";
  write_text_file(file, j.dump());
  const auto run = testing::run_tool({"run", file.string(), "--only", "seams.tag", "--output", (dir / "out").string(), "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(testing::read_file(dir / "out" / "report.json"));
  const int band = report["pieces"]["knee_sleeve"]["seams"]["band_edges"].get<int>();
  EXPECT_GT(band, 20);
  const std::string preview = testing::read_file(dir / "out" / "seams_preview.ply");
  EXPECT_NE(preview.find("bands magenta"), std::string::npos);
  int magenta = 0;
  for (size_t at = preview.find(" 255 0 255\n"); at != std::string::npos; at = preview.find(" 255 0 255\n", at + 1)) ++magenta;
  EXPECT_EQ(magenta, band);
}

// Bands at both cuffs of the forearm, solved: the band bars are sewn bars, so the solver keeps
// them unstretched (eps = 0), as the paper's Assumption 5 keeps every sewn bar.
TEST(scenes, band_bars_stay_unstretched_through_the_solve) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("forearm_two_piece"), to_flat, dir / "out", [](Scene& scene) {
    scene.sections["remesh"]["target_edge_length"] = 10.0;
    // The points of the cut planes: the middle of the elbow and wrist cuffs (dm -> mm).
    scene.bands.push_back({"elbow", Vec3(335.2, 326.6, 49.8)});
    scene.bands.push_back({"wrist", Vec3(416.8, 251.4, 160.2)});
  });
  const auto& bands = record_of(chain, "seams.tag").figures["bands"];
  ASSERT_EQ(bands.size(), 2u);
  int band_edges = 0;
  for (const auto& piece : chain.garment.pieces) {
    SCOPED_TRACE(piece.name);
    ASSERT_EQ(piece.strains.size(), piece.edge_kind.size());
    EXPECT_EQ(std::count(piece.edge_kind.begin(), piece.edge_kind.end(), EdgeKind::free), 0);  // both cuffs banded
    for (size_t e = 0; e < piece.edge_kind.size(); ++e)
      if (piece.edge_kind[e] == EdgeKind::sewn && piece.edge_seam[e] < 0) {
        ++band_edges;
        EXPECT_NEAR(piece.strains[e], 0.0, 1e-9) << "edge " << e;
      }
  }
  EXPECT_EQ(band_edges, bands[0]["edges"].get<int>() + bands[1]["edges"].get<int>());

  // Without the bands the same cuffs stretch: the zero above is the band's doing.
  const Chain free_cuffs = run_chain(scene_path("forearm_two_piece"), to_flat, dir / "free", [](Scene& scene) {
    scene.sections["remesh"]["target_edge_length"] = 10.0;
  });
  double largest = 0.0;
  for (const auto& piece : free_cuffs.garment.pieces)
    for (size_t e = 0; e < piece.edge_kind.size(); ++e)
      if (piece.edge_kind[e] == EdgeKind::free) largest = std::max(largest, std::abs(piece.strains.at(e)));
  EXPECT_GT(largest, 1e-3);
}

TEST(scenes, a_band_with_an_unknown_key_or_a_repeated_name_is_a_scene_error) {
  const fs::path mesh = testing::source_dir() / "meshes" / "generated" / "cylinder_r54.75_front.obj";
  auto parse = [&](const char* bands) {
    nlohmann::json j = {{"units", "mm"}, {"pieces", {{{"name", "a"}, {"mesh", mesh.string()}}}}};
    j["bands"] = nlohmann::json::parse(bands);
    return parse_scene(j, mesh.parent_path());
  };
  EXPECT_EQ(parse(R"([{"name": "cuff", "point": [0, 0, 1]}])").bands.at(0).point, Vec3(0, 0, 1));
  try {
    parse(R"([{"name": "cuff", "point": [0, 0, 0], "radius": 3}])");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("bands[0].radius"), std::string::npos) << e.message();
  }
  try {
    parse(R"([{"name": "cuff", "point": [0, 0, 0]}, {"name": "cuff", "point": [0, 0, 9]}])");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("bands[1].name"), std::string::npos) << e.message();
  }
}

TEST(scenes, a_cut_with_region_groups_is_refused_pointing_to_the_pieces_group) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  nlohmann::json j = nlohmann::json::parse(R"({"units": "dm", "pieces": [{"name": "leg", "mesh": "x"}],
                                              "cut": {"region": {"groups": ["body"]}}})");
  j["pieces"][0]["mesh"] = mesh.string();
  try {
    parse_scene(j, mesh.parent_path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("cut.region.groups"), std::string::npos) << e.message();
    EXPECT_NE(e.hint().find("\"group\""), std::string::npos) << e.hint();
  }
}

// `pattern validate` checks the cut's nested keys without running anything.
TEST(scenes, pattern_validate_refuses_an_unknown_key_inside_the_cut) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");
  testing::TempDir dir;
  nlohmann::json j = nlohmann::json::parse(testing::read_file(scene_path("knee_sleeve")), nullptr, true, true);
  j["pieces"][0]["mesh"] = mesh.string();
  j["cut"]["curves"][0]["pts"] = nlohmann::json::array();
  const fs::path file = dir / "knee.json";
  write_text_file(file, j.dump());
  const auto run = testing::run_tool({"validate", file.string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("cut.curves[0]: unknown key \"pts\""), std::string::npos) << run.err;
}

TEST(scenes, the_docs_cut_example_is_the_knee_sleeve_scenes_cut) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "openlimb/Mean_Skin_Shape.stl");  // the scene reads it
  const std::string doc = testing::read_file(testing::source_dir() / "docs" / "remesh_and_cut.md");
  const auto begin = doc.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  const auto example = nlohmann::json::parse(doc.substr(begin + 8, end - begin - 8));
  const Scene scene = load_scene(scene_path("knee_sleeve"));
  EXPECT_EQ(example.at("cut"), scene.sections.at("cut"));
}

// The whole chain, small: the forearm remeshed at 10 mm, solved and flattened; the two sides of
// each seam have equal flat lengths.
TEST(scenes, forearm_chain_to_flat_patterns_gives_equal_sewn_lengths_pairwise) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "mpfb2/makehuman_base_hm08.obj");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("forearm_two_piece"), to_flat, dir / "out",
                                [](Scene& scene) { scene.sections["remesh"]["target_edge_length"] = 10.0; });
  ASSERT_EQ(chain.garment.pieces.size(), 2u);
  ASSERT_EQ(chain.garment.seams.size(), 2u);
  EXPECT_LT(worst_sewn_length_difference(chain.garment), 1e-6);
}

}  // namespace
}  // namespace pattern
