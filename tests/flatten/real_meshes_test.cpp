// Our flattening and the baselines on real third-party meshes (../shared/meshes), with rest
// lengths = 3D lengths: every pattern must come out without flipped triangles and without a
// self-overlapping boundary, whatever the shape (a face mask, a mushroom cap, a sock, a leg).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "flatten/flatten_fixtures.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/shrink.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/remesh.h"
#include "remesh/scene_cut.h"
#include "support/run_tool.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

using testing::cgal_baselines;
using testing::expect_valid_pattern;
using testing::MeshWithTopology;

MeshWithTopology first_component(const std::filesystem::path& path, double mm_per_unit) {
  ImportOptions io;
  io.scale = mm_per_unit;
  MeshWithTopology d = testing::component(import_mesh(path, io).mesh, 0);
  EXPECT_EQ(d.topo.boundary_loops.size(), 1u) << path;
  return d;
}

void expect_ours_valid(const MeshWithTopology& d, const std::string& what) {
  const FlattenResult ours = flatten_from_lengths(d.mesh, d.topo, edge_lengths(d.mesh, d.topo));
  expect_valid_pattern(d, ours.positions, what + " ours");
  EXPECT_TRUE(ours.validity.valid()) << what;
  EXPECT_LE(ours.refine.energy_after, ours.refine.energy_before) << what;
}

// Ours, CGAL's LSCM and ARAP, and (unless `run_shrink` is false) the shrink baseline.
void expect_every_method_valid(const MeshWithTopology& d, const std::string& what, bool run_shrink = true) {
  expect_ours_valid(d, what);
  for (const BaselineResult& r : cgal_baselines(d, what)) expect_valid_pattern(d, r.positions, what + " " + r.method);
  if (run_shrink) expect_valid_pattern(d, shrink_layout(d.mesh, d.topo).positions, what + " shrink");
}

TEST(RealMeshes, nefertiti_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "cgal/nefertiti.off");
  expect_every_method_valid(first_component(path, 100.0), "cgal/nefertiti.off");
}

TEST(RealMeshes, mushroom_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "cgal/mushroom.off");
  expect_every_method_valid(first_component(path, 100.0), "cgal/mushroom.off");
}

TEST(RealMeshes, pmp_hemisphere_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "pmp/hemisphere.off");
  expect_every_method_valid(first_component(path, 100.0), "pmp/hemisphere.off");
}

TEST(RealMeshes, openlimb_leg_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "openlimb/Mean_Skin_Shape.stl");
  // The shrink baseline is our flattening scaled: skipped here to keep the test short.
  expect_every_method_valid(first_component(path, 1000.0), "openlimb/Mean_Skin_Shape.stl", false);
}

// The uncut sock is a deep closed-toe sack. CGAL's LSCM pins the two vertices at the ends of
// the box's longest axis, heel and toe, both inside the piece, and folds the foot over; ARAP
// starts from a valid map but its iterations fold the toe, and CGAL's MVC post-processor does
// not unfold it. That is what a designer using them would get, and docs/flattening.md reports
// it: if CGAL stops folding here, those figures are stale.
TEST(RealMeshes, makehuman_sock_uncut_is_folded_by_cgal_but_not_by_ours_or_shrink) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/better_socks_low.obj");
  const MeshWithTopology sock = first_component(path, 100.0);
  expect_ours_valid(sock, "uncut sock");
  expect_valid_pattern(sock, shrink_layout(sock.mesh, sock.topo).positions, "uncut sock shrink");
  for (const BaselineResult& r : cgal_baselines(sock, "uncut sock")) {
    const PatternValidity v = check_pattern(sock.mesh, sock.topo, r.positions);
    EXPECT_EQ(v.non_finite_positions, 0) << r.method;
    EXPECT_GT(v.flipped_triangles, 0) << r.method << " no longer folds the uncut sock: update docs/flattening.md";
  }
}

// meshes/scenes/socks.json cuts each sock into a medial and a lateral half along a sagittal
// seam (back of the heel, sole, round the toe, instep). Every method must then give a valid
// pattern of every half, on the file's mesh as cut and as the scene remeshes it.
TEST(RealMeshes, makehuman_socks_cut_by_the_socks_scene_flatten_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/better_socks_low.obj");
  const testing::SceneCut scene = testing::load_scene_cut("socks");
  const CutResult cut = cut_into_pieces(scene.mesh, scene.options, scene.what);
  ASSERT_EQ(cut.pieces.size(), 4u);
  std::vector<TriangleMesh> meshes;
  std::vector<std::string> names;
  for (const CutPiece& piece : cut.pieces) names.push_back(piece.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"left_lateral", "left_medial", "right_lateral", "right_medial"}));
  names.clear();
  for (const CutPiece& piece : cut.pieces) {
    const MeshWithTopology half = testing::with_topology(piece.mesh);
    ASSERT_EQ(half.topo.component_count, 1) << piece.name;
    ASSERT_EQ(half.topo.boundary_loops.size(), 1u) << piece.name << " is not a disk";
    EXPECT_GT(piece.cut_boundary_edges, 0) << piece.name;
    expect_every_method_valid(half, "cut " + piece.name);
    meshes.push_back(piece.mesh);
    names.push_back(piece.name);
  }
  RemeshOptions remesh;
  remesh.target_faces = scene.scene.sections.at("remesh").at("target_faces").get<int>();
  const RemeshResult remeshed = remesh_assembly(meshes, remesh, names);
  ASSERT_FALSE(remeshed.skipped) << remeshed.skip_reason;
  for (size_t i = 0; i < remeshed.meshes.size(); ++i) {
    const MeshWithTopology half = testing::with_topology(remeshed.meshes[i]);
    ASSERT_EQ(half.topo.boundary_loops.size(), 1u) << names[i];
    // More triangles than the file's, or the remeshing this checks did not happen.
    EXPECT_GT(half.mesh.face_count(), meshes[i].face_count()) << names[i];
    expect_every_method_valid(half, "remeshed " + names[i]);
  }
}

// Runs `scene` (meshes/scenes/<scene>.json) as a user does (`pattern run`, every stage it
// plans) into `dir` within `limit` and returns its report.json (no pieces and no stages where
// the run failed).
nlohmann::json run_scene_report(const std::string& scene, const testing::TempDir& dir,
                                std::chrono::seconds limit = std::chrono::seconds(120)) {
  const testing::ToolRun run = testing::run_tool(
      {"run", testing::cut_scene_path(scene).string(), "--output", (dir / "out").string(), "--quiet"}, limit);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  if (run.exit_code != 0)
    return nlohmann::json::object({{"pieces", nlohmann::json::object()}, {"stages", nlohmann::json::array()}});
  return nlohmann::json::parse(testing::read_file(dir / "out" / "report.json"));
}

// The scene as a user runs it (`pattern run`, every stage it plans): the report must say that
// our pattern and every baseline of every half is valid.
TEST(RealMeshes, socks_scene_run_reports_valid_patterns_for_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/better_socks_low.obj");
  const testing::TempDir dir;
  const nlohmann::json report = run_scene_report("socks", dir);
  for (const char* piece : {"left_lateral", "left_medial", "right_lateral", "right_medial"}) {
    ASSERT_TRUE(report["pieces"].contains(piece)) << piece;
    const nlohmann::json& entry = report["pieces"][piece];
    std::vector<std::pair<std::string, nlohmann::json>> validities = {{"ours", entry["pattern"]["validity"]}};
    for (const char* method : {"lscm", "arap", "shrink"})
      validities.emplace_back(method, entry["baselines"][method]["validity"]);
    for (const auto& [method, v] : validities) {
      ASSERT_TRUE(v.is_object()) << piece << " " << method << " has no validity";
      EXPECT_EQ(v["flipped_triangles"].get<int>(), 0) << piece << " " << method;
      EXPECT_EQ(v["boundary_crossings"].get<int>(), 0) << piece << " " << method;
      EXPECT_TRUE(v["valid"].get<bool>()) << piece << " " << method;
    }
    // The solver's part (issue 6, acceptance 4): default mode converges on the cut socks to
    // exactly flat relaxed lengths with every strain >= 0, and the anchor gets its pressure.
    const nlohmann::json& solve = entry["solve"];
    EXPECT_TRUE(solve["converged"].get<bool>()) << piece;
    EXPECT_LE(solve["E_theta_max"].get<double>(), 1e-9) << piece;
    EXPECT_GE(solve["strain_min"].get<double>(), 0.0) << piece;
    EXPECT_LE(solve["E_P_relative"].get<double>(), 1e-3) << piece;
    EXPECT_LE(entry["pattern"]["E_L"].get<double>(), 1e-9) << piece;
  }
}

// The OpenLimb leg cut into a liner's front and back halves, one 50 Pa anchor on each: uncut it
// needs 6.8 times its area (needs_cut); cut, default mode converges, after a restart from a
// start that keeps the triangles, to exactly flat, tensile relaxed lengths that give both
// anchors their pressure, and every pattern is valid and exact. (Before the restart it gave up
// after 26 iterations with E_theta_max 0.024 and 0.029; until the eighth session's bound
// pivoting and ratio test it then stalled short of first-order optimality after 122
// iterations.) The front's optimum lies at the edge of what embeds: on the fourteenth session's
// AMD EPYC (another BLAS kernel under CHOLMOD than the machine this was first measured on) its
// exact layout crossed its boundary at one triangle until the triangle rows' curvature went
// into the Hessian (docs/solver.md item 16), and the run split that triangle off and solved
// again (flatten.split_overlap, flatten.solve_again); with item 17 it split again, at the same
// objective, and since item 18 it lays out whole again. So a half is either one exact pattern
// or split into parts that are, and the second solve converges too.
TEST(RealMeshes, liner_scene_converges_exactly_flat_in_tension_and_meets_its_anchors) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "openlimb/Mean_Skin_Shape.stl");
  const testing::TempDir dir;
  // Two solves where the front splits, each beside other tests on two cores.
  const nlohmann::json report = run_scene_report("liner", dir, std::chrono::seconds(280));
  // Every solve ends superlinearly: its last three steps cut the stationarity by 1000 or more
  // together (measured: 409,000 by 16, 77 and 342, then 216,000 after the front's split;
  // 36,000 before docs/solver.md item 17),
  // the last by 10 or more. Without the triangle rows' curvature in the Hessian (item 16) the
  // end was linear: 0.39 per step on the first solve, 0.60 on the second after the front's split.
  int solves = 0;
  for (const auto& stage : report["stages"]) {
    if (stage["name"] != "solve.relax") continue;
    SCOPED_TRACE("solve " + std::to_string(++solves));
    const nlohmann::json& stationarity = stage["figures"]["history"]["stationarity"];
    ASSERT_GE(stationarity.size(), 4u);
    const size_t n = stationarity.size();
    EXPECT_LE(stationarity[n - 1].get<double>(), 1e-3 * stationarity[n - 4].get<double>());
    EXPECT_LE(stationarity[n - 1].get<double>(), 0.1 * stationarity[n - 2].get<double>());
    // Tens of iterations, not hundreds (issue 6): 52 measured since the flatness rows'
    // negative curvature is cut by shares before the damping rises (docs/solver.md item 18),
    // 74 with item 17 alone, 110 before. The bound is on the first solve only: a second one,
    // after a split, follows another path. The first solve needs the cuts: 26 of its 52 steps
    // were taken with some of the curvature cut, and the damping never rose.
    if (solves == 1) {
      EXPECT_LE(stage["figures"]["iterations"].get<int>(), 100);
      int cut = 0;
      for (const auto& kept : stage["figures"]["history"]["curvature_kept"]) cut += kept.get<double>() < 1.0;
      EXPECT_GT(cut, 0);
    }
  }
  EXPECT_GE(solves, 1);
  for (const char* half : {"front", "back"}) {
    SCOPED_TRACE(half);
    ASSERT_TRUE(report["pieces"].contains(half));
    const nlohmann::json& entry = report["pieces"][half];
    ASSERT_TRUE(entry.contains("solve"));
    const nlohmann::json& solve = entry["solve"];
    EXPECT_TRUE(solve["converged"].get<bool>());
    EXPECT_FALSE(solve["stalled"].get<bool>());
    EXPECT_LE(solve["E_theta_max"].get<double>(), 1e-9);
    EXPECT_GE(solve["strain_min"].get<double>(), 0.0);
    EXPECT_LE(solve["E_P_relative"].get<double>(), 1e-3);
    EXPECT_LT(solve["area_stretch_bound"].get<double>(), 1.0);
    // The patterns cut: the half itself, or the parts it was split into.
    std::vector<std::string> patterns;
    if (entry.contains("split")) {
      for (const auto& [name, part] : report["pieces"].items()) {
        if (!part.contains("pattern")) continue;  // a part split again
        std::string root = name;
        while (report["pieces"][root].contains("split_from")) root = report["pieces"][root]["split_from"].get<std::string>();
        if (root == half && name != half) patterns.push_back(name);
      }
      EXPECT_GE(patterns.size(), 2u);
      EXPECT_TRUE(entry["split"].value("solved_again", false));
    } else {
      ASSERT_TRUE(entry.contains("pattern"));
      patterns.push_back(half);
    }
    for (const std::string& name : patterns) {
      SCOPED_TRACE(name);
      const nlohmann::json& part = report["pieces"][name];
      // A part split again on the second pass is not solved a third time (its new seam keeps
      // its strain): not an answer this scene may give.
      ASSERT_TRUE(part.contains("solve")) << "split again after the second solve";
      ASSERT_TRUE(part.contains("pattern"));
      EXPECT_TRUE(part["solve"]["converged"].get<bool>());
      EXPECT_LE(part["solve"]["E_theta_max"].get<double>(), 1e-9);
      EXPECT_GE(part["solve"]["strain_min"].get<double>(), 0.0);
      EXPECT_LE(part["pattern"]["E_L"].get<double>(), 1e-9);
      EXPECT_TRUE(part["pattern"]["validity"]["valid"].get<bool>());
    }
  }
}

// The graduated liner (meshes/scenes/liner_graduated.json): no anchor, three bands asking a mean
// of 60, 45 and 30 Pa from the distal end up, as evenly as flat patterns allow. The patterns as
// cut give each band its mean within 1 % and 90 % of its area within 25 % of it (measured: 0.4
// to 0.8 % and 7 to 18 %), graduated from the distal end up, exact, valid and in tension.
TEST(RealMeshes, graduated_liner_presses_each_band_at_its_mean_from_the_distal_end_up) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "openlimb/Mean_Skin_Shape.stl");
  const testing::TempDir dir;
  const nlohmann::json report = run_scene_report("liner_graduated", dir, std::chrono::seconds(280));
  nlohmann::json regions;
  for (const auto& stage : report["stages"])
    if (stage["name"] == "io.export") regions = stage["figures"]["pressure_regions"];
  ASSERT_EQ(regions.size(), 3u);
  double above = INFINITY;
  for (const auto& r : regions) {
    SCOPED_TRACE(r["name"].get<std::string>());
    const double asked = r["asked_pa"].get<double>(), mean = r["mean_pa"].get<double>();
    EXPECT_NEAR(mean, asked, 1e-2 * asked);
    EXPECT_GE(r["p05_pa"].get<double>(), 0.75 * mean);
    EXPECT_LE(r["p95_pa"].get<double>(), 1.25 * mean);
    EXPECT_LT(mean, above);  // graduated: each band below the one before it
    above = mean;
  }
  for (const char* half : {"front", "back"}) {
    SCOPED_TRACE(half);
    const nlohmann::json& entry = report["pieces"][half];
    ASSERT_TRUE(entry.contains("pattern"));
    EXPECT_TRUE(entry["solve"]["converged"].get<bool>());
    EXPECT_LE(entry["solve"]["E_theta_max"].get<double>(), 1e-9);
    EXPECT_GE(entry["solve"]["strain_min"].get<double>(), 0.0);
    EXPECT_LE(entry["pattern"]["E_L"].get<double>(), 1e-9);
    EXPECT_TRUE(entry["pattern"]["validity"]["valid"].get<bool>());
  }
}

}  // namespace
}  // namespace pattern
