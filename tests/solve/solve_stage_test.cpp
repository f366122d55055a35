// Stage solve.relax through `pattern run`, as a user runs it: generated half-shells sewn
// automatically, one pressure anchor; the report carries the solver's figures.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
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

// The half-shell scene at `pressure` Pa, written to dir/<name>.json with output dir/<name>,
// its solver section `solver`; the generated meshes at `edge` mm. Returns the tool's run.
pattern::testing::ToolRun run_pressure_scene(const TempDir& dir, const std::string& name, double pressure,
                                             const nlohmann::json& solver, double edge = 8.0) {
  const std::string mesh = "cyl" + std::to_string(static_cast<int>(edge));
  const auto gen = run_tool({"generate", "cylinder-halves", "-o", (dir / (mesh + ".obj")).string(), "--radius",
                             "54.75", "--height", "100", "--edge-length", std::to_string(edge)});
  EXPECT_EQ(gen.exit_code, 0) << gen.err;
  const nlohmann::json scene = {
      {"units", "mm"},
      {"pieces",
       {{{"name", "front"}, {"mesh", mesh + "_front.obj"}}, {{"name", "back"}, {"mesh", mesh + "_back.obj"}}}},
      {"seams", "auto"},
      {"anchors", {{{"point", {0, 54.75, 50}}, {"pressure", pressure}, {"unit", "Pa"}}}},
      {"material", {{"pressure_model", "membrane"}, {"stiffness", 10.04}}},
      {"solver", solver},
      {"flatten", false},
      {"output", name}};
  std::ofstream(dir / (name + ".json")) << scene.dump(1);
  return run_tool({"run", (dir / (name + ".json")).string(), "--json", "--quiet"}, std::chrono::seconds(240));
}

// The figures of the report's solve.relax stage (null where it has none).
nlohmann::json solve_figures(const nlohmann::json& report) {
  nlohmann::json figures;
  for (const auto& s : report["stages"])
    if (s["name"] == "solve.relax") figures = s["figures"];
  return figures;
}

// A scene changed a little (its anchor from 50 to 55 Pa) starts from the strains its earlier
// run wrote (solver.start_from, relative to the scene's folder): it converges in fewer
// iterations than afresh (measured: 7 against 12) to the same pressure. A folder whose
// pieces were other meshes gives them the uniform start, with a warning per piece; a path that
// is not a folder is a bad scene (exit 2), named.
TEST(solve_stage, a_scene_changed_a_little_starts_from_the_strains_its_earlier_run_wrote) {
  const TempDir dir;
  ASSERT_EQ(run_pressure_scene(dir, "at_50", 50.0, nlohmann::json::object()).exit_code, 0);
  const auto fresh = run_pressure_scene(dir, "fresh_55", 55.0, nlohmann::json::object());
  const auto warm = run_pressure_scene(dir, "warm_55", 55.0, {{"start_from", "at_50"}});
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  ASSERT_EQ(warm.exit_code, 0) << warm.err;
  const nlohmann::json fresh_report = nlohmann::json::parse(fresh.out), warm_report = nlohmann::json::parse(warm.out);
  const nlohmann::json f = solve_figures(fresh_report);
  const nlohmann::json w = solve_figures(warm_report);
  EXPECT_EQ(f["start"], "uniform");
  EXPECT_TRUE(f["pieces_started_from_files"].is_null());
  EXPECT_EQ(w["start"], "piece_strains");
  EXPECT_EQ(w["pieces_started_from_files"], 2);
  EXPECT_GT(w["bars_started_from_strains"].get<int>(), 0);
  ASSERT_TRUE(f["converged"].get<bool>());
  ASSERT_TRUE(w["converged"].get<bool>());
  EXPECT_LT(w["iterations"].get<int>(), f["iterations"].get<int>());
  for (const nlohmann::json* report : {&fresh_report, &warm_report}) {
    const auto& front = (*report)["pieces"]["front"]["solve"];
    EXPECT_NEAR(front["anchors"][0]["achieved"].get<double>(), 55.0, 1e-6);
    EXPECT_LE(front["E_theta_max"].get<double>(), 1e-9);
    EXPECT_GE(front["strain_min"].get<double>(), 0.0);
  }

  // The 4 mm meshes are not the ones the 8 mm run solved.
  const auto other = run_pressure_scene(dir, "other_55", 55.0, {{"start_from", "at_50"}}, 4.0);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const nlohmann::json other_report = nlohmann::json::parse(other.out);
  const nlohmann::json o = solve_figures(other_report);
  EXPECT_EQ(o["start"], "uniform");
  EXPECT_EQ(o["pieces_started_from_files"], 0);
  int warned = 0;
  for (const auto& stage : other_report["stages"])
    if (stage["name"] == "solve.relax")
      for (const auto& warning : stage["warnings"])
        warned += warning.get<std::string>().find("not the mesh that run solved") != std::string::npos;
  EXPECT_EQ(warned, 2);

  // Run again as it was, from its own output folder (which the run then replaces): it starts
  // at its optimum and converges at once (measured: 1 iteration).
  const auto again = run_pressure_scene(dir, "at_50", 50.0, {{"start_from", "at_50"}});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_LE(solve_figures(nlohmann::json::parse(again.out))["iterations"].get<int>(), 2);

  // Paper mode starts from its initial_strain, as the paper does, and says so.
  const auto paper =
      run_pressure_scene(dir, "paper", 55.0, {{"mode", "paper"}, {"max_iterations", 3}, {"start_from", "at_50"}});
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  const nlohmann::json paper_figures = solve_figures(nlohmann::json::parse(paper.out));
  EXPECT_TRUE(paper_figures["start"].is_null());
  EXPECT_TRUE(paper_figures["pieces_started_from_files"].is_null());
  EXPECT_NE(paper.out.find("start_from is ignored"), std::string::npos);

  const auto empty = run_pressure_scene(dir, "empty", 55.0, {{"start_from", ""}});
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("solver.start_from is empty"), std::string::npos) << empty.err;
  const auto missing = run_pressure_scene(dir, "missing", 55.0, {{"start_from", "no_such_run"}});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("solver.start_from: " + (dir / "no_such_run").string() + " is not a folder"),
            std::string::npos)
      << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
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

// solver.multipliers reaches the solver: the half shells solved with MINRES for the multipliers
// say so in the report and converge flat to the same 50 Pa; a value the option does not know is
// a bad scene (exit 2), its message naming the option.
TEST(solve_stage, the_multipliers_option_chooses_minres_and_refuses_an_unknown_solver) {
  const TempDir dir;
  const auto run = run_pressure_scene(dir, "minres", 50.0, {{"multipliers", "minres"}});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  const nlohmann::json figures = solve_figures(report);
  EXPECT_EQ(figures["multipliers"], "minres");
  EXPECT_EQ(figures["converged"], true);
  const auto& front = report["pieces"]["front"]["solve"];
  EXPECT_LE(front["E_theta_max"].get<double>(), 1e-9);
  EXPECT_GE(front["strain_min"].get<double>(), 0.0);
  ASSERT_EQ(front["anchors"].size(), 1u);
  EXPECT_NEAR(front["anchors"][0]["achieved"].get<double>(), 50.0, 1e-6);
  const auto by_default = run_pressure_scene(dir, "cg", 50.0, nlohmann::json::object());
  ASSERT_EQ(by_default.exit_code, 0) << by_default.err;
  EXPECT_EQ(solve_figures(nlohmann::json::parse(by_default.out))["multipliers"], "conjugate_gradients");
  const auto unknown = run_pressure_scene(dir, "unknown", 50.0, {{"multipliers", "lanczos"}});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("multipliers"), std::string::npos) << unknown.err;
}

// Graduated compression through `pattern run`: two bands of the sleeve asked 0.45 mmHg below
// and 30 Pa above, with no anchor. anchors.place says which vertices and pieces each holds,
// solve.relax what mean it gives, and io.export what mean the patterns as cut give: the mean
// asked, both.
TEST(solve_stage, pressure_bands_get_their_mean_pressures_in_the_report) {
  const TempDir dir;
  const auto gen = run_tool({"generate", "cylinder-halves", "-o", (dir / "cyl.obj").string(), "--radius", "54.75",
                             "--height", "100", "--edge-length", "8"});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  const nlohmann::json scene = {
      {"units", "mm"},
      {"pieces", {{{"name", "front"}, {"mesh", "cyl_front.obj"}}, {{"name", "back"}, {"mesh", "cyl_back.obj"}}}},
      {"seams", "auto"},
      {"pressure_regions",
       {{{"name", "lower"}, {"heights", {0, 50}}, {"pressure", 0.45}, {"unit", "mmHg"}},
        {{"name", "upper"}, {"heights", {50, 100}}, {"pressure", 30}}}},
      {"output", "out"}};
  std::ofstream(dir / "scene.json") << scene.dump(1);
  const auto run = run_tool({"run", (dir / "scene.json").string(), "--json", "--quiet"}, std::chrono::seconds(240));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  std::map<std::string, nlohmann::json> figures;
  for (const auto& s : report["stages"]) figures[s["name"].get<std::string>()] = s["figures"];
  const double asked[2] = {0.45 * 133.322, 30.0};
  const auto& placed = figures["anchors.place"]["pressure_regions"];
  const auto& solved = figures["solve.relax"]["pressure_regions"];
  const auto& worn = figures["io.export"]["pressure_regions"];
  ASSERT_EQ(placed.size(), 2u);
  ASSERT_EQ(solved.size(), 2u);
  ASSERT_EQ(worn.size(), 2u);
  for (int r = 0; r < 2; ++r) {
    EXPECT_GT(placed[r]["vertices"].get<int>(), 0);
    EXPECT_EQ(placed[r]["pieces"], nlohmann::json({"front", "back"}));
    EXPECT_NEAR(solved[r]["asked_pa"].get<double>(), asked[r], 1e-12);
    EXPECT_NEAR(solved[r]["achieved_pa"].get<double>(), asked[r], 1e-5 * asked[r]);
    EXPECT_GT(solved[r]["area_mm2"].get<double>(), 0.0);
    EXPECT_EQ(worn[r]["name"], solved[r]["name"]);
    EXPECT_NEAR(worn[r]["mean_pa"].get<double>(), solved[r]["achieved_pa"].get<double>(), 1e-6);
    EXPECT_NEAR(worn[r]["asked_mmhg"].get<double>(), asked[r] / 133.322, 1e-12);
  }
  EXPECT_GT(worn[0]["median_pa"].get<double>(), worn[1]["median_pa"].get<double>());
  // The friction the skin must supply, over the garment's pressing vertices: the tube balances.
  const auto& friction = figures["io.export"]["friction_needed"];
  EXPECT_GT(friction["vertices"].get<int>(), 0);
  EXPECT_LT(friction["median"].get<double>(), 1e-6);
  EXPECT_TRUE(report["pieces"]["front"]["pattern"].contains("friction_needed"));
  EXPECT_EQ(report["pieces"]["front"]["solve"]["converged"], true);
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
