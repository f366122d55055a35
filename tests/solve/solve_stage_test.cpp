// Stage solve.relax through `pattern run`, as a user runs it: generated half-shells sewn
// automatically, one pressure anchor; the report carries the solver's figures.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_tool.h"

namespace pattern {
namespace {

using pattern::testing::run_tool;
using pattern::testing::TempDir;

nlohmann::json run_cylinder_scene(const TempDir& dir, const std::string& mode, bool patterns = false) {
  const auto gen = run_tool({"generate", "cylinder-halves", "-o", (dir / "cyl.obj").string(), "--radius", "54.75",
                             "--height", "100", "--edge-length", "8"});
  EXPECT_EQ(gen.exit_code, 0) << gen.err;
  nlohmann::json scene = {
      {"units", "mm"},
      {"pieces", {{{"name", "front"}, {"mesh", "cyl_front.obj"}}, {{"name", "back"}, {"mesh", "cyl_back.obj"}}}},
      {"seams", "auto"},
      {"anchors", {{{"point", {0, 54.75, 50}}, {"pressure", 50}, {"unit", "Pa"}}}},
      {"material", {{"pressure_model", "membrane"}, {"stiffness", 10.04}, {"s", 242.56}}},
      {"solver", {{"mode", mode}}},
      {"output", "out"}};
  if (!patterns) scene["flatten"] = scene["export"] = false;
  std::ofstream(dir / "scene.json") << scene.dump(1);
  const auto run = run_tool({"run", (dir / "scene.json").string(), "--json", "--quiet"}, std::chrono::seconds(240));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return run.exit_code == 0 ? nlohmann::json::parse(run.out) : nlohmann::json();
}

TEST(solve_stage, default_mode_run_reports_flat_tensile_strains_and_the_anchor_pressure) {
  const TempDir dir;
  const nlohmann::json report = run_cylinder_scene(dir, "default");
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["solver_backend"], "CHOLMOD supernodal (AMD)");
  const auto& front = report["pieces"]["front"]["solve"];
  EXPECT_EQ(front["mode"], "default");
  EXPECT_EQ(front["converged"], true);
  EXPECT_LE(front["E_theta_max"].get<double>(), 1e-9);
  EXPECT_GE(front["strain_min"].get<double>(), 0.0);
  ASSERT_EQ(front["anchors"].size(), 1u);
  EXPECT_NEAR(front["anchors"][0]["achieved"].get<double>(), 50.0, 1e-6);
  EXPECT_LE(report["pieces"]["back"]["solve"]["E_theta_max"].get<double>(), 1e-9);
  // E_F's node count, so that a reader can take its mean: every vertex of the piece.
  EXPECT_EQ(front["equilibrium_nodes"].get<int>(), report["pieces"]["front"]["import"]["vertices"].get<int>());
}

// An anchor on a seam: anchors.place says which seam, and the pattern's own check of the
// pressure there (pieces.<piece>.pattern) takes it over both pieces' bars, as the solve balances
// the sewn node: it gives what the solve achieved, as off the seam. The baselines' figures
// count it alike.
TEST(solve_stage, a_pattern_gives_the_solved_pressure_at_an_anchor_on_a_seam) {
  const TempDir dir;
  const auto gen = run_tool({"generate", "cylinder-halves", "-o", (dir / "cyl.obj").string(), "--radius", "54.75",
                             "--height", "100", "--edge-length", "8"});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  for (const double x : {0.0, 54.75}) {
    SCOPED_TRACE(x);
    const nlohmann::json scene = {
        {"units", "mm"},
        {"pieces", {{{"name", "front"}, {"mesh", "cyl_front.obj"}}, {{"name", "back"}, {"mesh", "cyl_back.obj"}}}},
        {"seams", "auto"},
        {"anchors", {{{"point", {x, x == 0 ? 54.75 : 0.0, 50}}, {"pressure", 50}, {"unit", "Pa"}}}},
        {"baselines", {"lscm"}},
        {"output", "out"}};
    std::ofstream(dir / "scene.json") << scene.dump(1);
    const auto run = run_tool({"run", (dir / "scene.json").string(), "--json", "--quiet"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json report = nlohmann::json::parse(run.out);
    nlohmann::json place;
    for (const auto& s : report["stages"])
      if (s["name"] == "anchors.place") place = s;
    ASSERT_TRUE(place.is_object());
    const bool on_seam = x != 0;
    EXPECT_EQ(place["figures"]["anchors"][0].contains("seam"), on_seam);
    EXPECT_FALSE(place.contains("warnings")) << place.dump();
    const nlohmann::json& piece = report["pieces"]["front"];
    const double achieved = piece["solve"]["anchors"][0]["achieved"].get<double>();
    EXPECT_NEAR(achieved, 50.0, 1e-6);
    const nlohmann::json& worn = piece["pattern"]["anchors"][0];
    EXPECT_EQ(worn["sewn_vertices"].get<int>(), on_seam ? 2 : 1);
    EXPECT_NEAR(worn["pressure_pa"].get<double>(), achieved, 1e-6 * achieved) << piece["pattern"].dump();
    // The baseline's figures, in its stage and in the comparison, count the sewn node alike.
    const nlohmann::json& lscm = piece["baselines"]["lscm"]["anchors"][0];
    EXPECT_EQ(lscm["sewn_vertices"].get<int>(), on_seam ? 2 : 1) << piece["baselines"].dump();
    EXPECT_EQ(piece["compare"]["lscm"]["anchors"][0], lscm);
    EXPECT_EQ(piece["compare"]["ours"]["anchors"][0], worn);
  }
}

// Paper mode solves under eq. 5 whatever the material says (here "membrane"), so its pattern is
// checked under eq. 5 too: near what the solve achieved (paper mode's lengths are not exactly
// flat, so the pattern misses them by E_L), where the membrane model would give a fifth of it.
TEST(solve_stage, a_paper_mode_pattern_is_checked_under_the_papers_pressure_model) {
  const TempDir dir;
  const nlohmann::json report = run_cylinder_scene(dir, "paper", true);
  ASSERT_TRUE(report.is_object());
  const nlohmann::json& front = report["pieces"]["front"];
  EXPECT_EQ(front["solve"]["pressure_model"], "paper");
  EXPECT_EQ(front["pattern"]["pressure_model"], "paper");
  const double achieved = front["solve"]["anchors"][0]["achieved"].get<double>();
  EXPECT_NEAR(achieved, 50.0, 1e-3);
  const double worn = front["pattern"]["anchors"][0]["pressure_pa"].get<double>();
  EXPECT_NEAR(worn, achieved, 0.1 * achieved) << front["pattern"].dump();
  // The run says that the material's "membrane" was not used.
  bool warned = false;
  for (const auto& stage : report["stages"])
    if (stage["name"] == "solve.relax" && stage.contains("warnings"))
      for (const auto& w : stage["warnings"]) warned |= w.get<std::string>().find("not from material.pressure_model 'membrane'") != std::string::npos;
  EXPECT_TRUE(warned);
}

// The figures of the report's solve.relax stage (null where it has none).
nlohmann::json solve_figures(const nlohmann::json& report) {
  nlohmann::json figures;
  for (const auto& s : report["stages"])
    if (s["name"] == "solve.relax") figures = s["figures"];
  return figures;
}

TEST(solve_stage, paper_mode_run_records_the_convergence_history) {
  const TempDir dir;
  const nlohmann::json report = run_cylinder_scene(dir, "paper");
  ASSERT_TRUE(report.is_object());
  const nlohmann::json figures = solve_figures(report);
  ASSERT_TRUE(figures.is_object());
  EXPECT_EQ(figures["mode"], "paper");
  EXPECT_EQ(figures["pressure_model"], "paper");
  // E_F and its mean over the nodes, for the garment (each sewn node once) and per piece.
  EXPECT_NEAR(figures["E_F_per_node"].get<double>() * figures["equilibrium_nodes"].get<int>(), figures["E_F"].get<double>(),
              1e-12 * figures["E_F"].get<double>());
  const nlohmann::json& front = report["pieces"]["front"]["solve"];
  EXPECT_GT(front["E_F"].get<double>(), 0.0);
  EXPECT_NEAR(front["E_F_per_node"].get<double>() * front["equilibrium_nodes"].get<int>(), front["E_F"].get<double>(),
              1e-12 * front["E_F"].get<double>());
  const auto& delta = figures["history"]["delta_norm2"];
  ASSERT_EQ(delta.size(), figures["iterations"].get<size_t>());
  EXPECT_EQ(figures["history"]["residual_norm2"].size(), delta.size());
  EXPECT_LT(delta.back().get<double>(), 1e-5);
}

// Default mode's history says per iteration what limited the step (docs/solver.md item 6):
// every series has one entry per iteration, step lengths lie in [0, 1] and are 0 exactly where
// no step was taken, and the converged cylinder ends on whole steps.
TEST(solve_stage, default_mode_history_says_what_limited_each_step) {
  const TempDir dir;
  const nlohmann::json report = run_cylinder_scene(dir, "default");
  ASSERT_TRUE(report.is_object());
  const nlohmann::json figures = solve_figures(report);
  ASSERT_TRUE(figures.is_object());
  ASSERT_TRUE(figures["converged"].get<bool>());
  const nlohmann::json& history = figures["history"];
  const size_t n = figures["iterations"].get<size_t>();
  ASSERT_GT(n, 0u);
  for (const char* series : {"delta_norm2", "residual_norm2", "stationarity", "damping", "step_length", "bars_at_zero",
                             "working_rows", "corrections", "damping_raises", "rows_joined", "qp_solves", "blocked",
                             "curvature_kept", "curvature_cuts", "rows_dropped"})
    EXPECT_EQ(history[series].size(), n) << series;
  for (size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(i);
    const double alpha = history["step_length"][i].get<double>();
    EXPECT_GE(alpha, 0.0);
    EXPECT_LE(alpha, 1.0);
    if (alpha == 0) EXPECT_EQ(history["delta_norm2"][i].get<double>(), 0.0);
    if (history["delta_norm2"][i].get<double>() > 0) EXPECT_GT(alpha, 0.0);
    EXPECT_GT(history["damping"][i].get<double>(), 0.0);
    EXPECT_GE(history["bars_at_zero"][i].get<int>(), 0);
    EXPECT_GT(history["working_rows"][i].get<int>(), 0);  // the cylinder's flatness rows
    EXPECT_GE(history["corrections"][i].get<int>(), 0);
    EXPECT_LE(history["corrections"][i].get<int>(), 6);
    EXPECT_GE(history["damping_raises"][i].get<int>(), 0);
    EXPECT_GE(history["rows_joined"][i].get<int>(), 0);
    EXPECT_LE(history["rows_joined"][i].get<int>(), 3);
    // The ladder's shares (docs/solver.md item 18); a cut means a share below the whole.
    const double kept = history["curvature_kept"][i].get<double>();
    EXPECT_TRUE(kept == 1.0 || kept == 0.9 || kept == 0.5 || kept == 0.0) << kept;
    EXPECT_GE(history["curvature_cuts"][i].get<int>(), 0);
    EXPECT_LE(history["curvature_cuts"][i].get<int>(), 3);
    if (history["curvature_cuts"][i].get<int>() > 0) EXPECT_LT(kept, 1.0);
    EXPECT_GE(history["rows_dropped"][i].get<int>(), 0);
    EXPECT_LE(history["rows_dropped"][i].get<int>(), history["working_rows"][i].get<int>());
  }
  EXPECT_EQ(history["step_length"][n - 1].get<double>(), 1.0);
}

}  // namespace
}  // namespace pattern
