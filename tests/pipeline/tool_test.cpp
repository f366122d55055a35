// The `pattern` tool as a user meets it: exit statuses, messages, the output contract.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pattern/io/export_mesh.h"
#include "support/mesh_fixtures.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_tool;
using testing::source_dir;

const fs::path demo_scene = source_dir() / "meshes/scenes/demo_cylinder_sleeve.json";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(tool, usage_errors_exit_with_status_2) {
  EXPECT_EQ(run_tool({"--version"}).exit_code, 0);
  EXPECT_EQ(run_tool({}).exit_code, 2);
  EXPECT_EQ(run_tool({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(run_tool({"run"}).exit_code, 2);
  EXPECT_EQ(run_tool({"run", demo_scene, "--bogus-flag"}).exit_code, 2);
  const auto r = run_tool({"validate", demo_scene, "--only", "solve.magic"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("solve.magic: no such stage"), std::string::npos) << r.err;
}

TEST(tool, validate_prints_the_plan_and_runs_nothing) {
  const auto r = run_tool({"validate", demo_scene});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seams.tag"), std::string::npos);
  EXPECT_NE(r.out.find("skipped: the scene has no \"remesh\" section"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(source_dir() / "out/demo_cylinder_sleeve.tmp"));
}

TEST(tool, bad_scenes_exit_2_and_name_the_problem) {
  testing::TempDir dir;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string mesh = (source_dir() / "meshes/generated/cylinder_r54.75_front.obj").string();
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {"{", "invalid JSON"},
      {"[]", "not a JSON object"},
      {R"({"pieces": [{"name": "a", "mesh": ")" + mesh + R"("}]})", "units: is missing"},
      {R"({"units": "mm", "pieces": [{"name": "a", "mesh": "missing.obj"}]})", "does not exist"},
      {R"({"units": "mm", "pieces": [{"name": "a", "mesh": ")" + mesh + R"("}], "solvr": {}})", "solvr: unknown key"},
      {R"({"units": "mm", "pieces": [{"name": "a", "mesh": ")" + mesh + R"("}], "material": {"stiffness": -3}})", "material.stiffness"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const auto file = write("scene" + std::to_string(i++) + ".json", c.text);
    for (const char* command : {"validate", "run"}) {
      std::vector<std::string> args{command, file};
      if (std::string(command) == "run") args.insert(args.end(), {"--output", (dir / "out").string()});
      const auto r = run_tool(args);
      EXPECT_EQ(r.exit_code, 2) << c.text << "\n" << r.err;
      EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.text << "\n" << r.err;
      EXPECT_FALSE(fs::exists(dir / "out")) << c.text;
    }
  }
  EXPECT_EQ(run_tool({"validate", (dir / "nothing-here.json").string()}).exit_code, 2);
}

TEST(tool, stages_json_lists_every_stage_with_its_options) {
  const auto r = run_tool({"stages", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& s : j) names.push_back(s["name"]);
  EXPECT_EQ(names.front(), "io.import");
  EXPECT_EQ(names.back(), "io.export");
  EXPECT_EQ(run_tool({"stages", "no.such"}).exit_code, 2);
}

TEST(tool, generated_meshes_in_the_repository_are_what_generate_writes) {
  testing::TempDir dir;
  const auto r = run_tool({"generate", "cylinder-halves", "--radius", "54.75", "--height", "100", "--edge-length", "8", "-o",
                           (dir / "cylinder_r54.75.obj").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* side : {"front", "back"}) {
    const std::string name = std::string("cylinder_r54.75_") + side + ".obj";
    EXPECT_EQ(read_file(dir / name), read_file(source_dir() / "meshes/generated" / name)) << name;
  }
  const auto cone = run_tool({"generate", "cone-cut", "--radius", "60", "--top-radius", "45", "--height", "100",
                              "--edge-length", "8", "-o", (dir / "cone.obj").string()});
  ASSERT_EQ(cone.exit_code, 0) << cone.err;
  EXPECT_EQ(read_file(dir / "cone.obj"), read_file(source_dir() / "meshes/generated/cone_r60_r45_h100_cut.obj"));
  EXPECT_EQ(run_tool({"generate", "cap", "--radius", "-1", "-o", (dir / "x.obj").string()}).exit_code, 2);
}

// meshes/scenes/tapered_sleeve.json: a cone's hoop tension pulls along its generators with
// tau / p = tan(alpha) = 0.15, which no tension balances with both ends free; on skin holding 0.3
// the patterns as cut need the taper's friction, nowhere more than the skin holds, and press the
// 50 Pa asked within 10 % (measured: median 0.148, 45.4 to 53.8 Pa), in tens of iterations
// (measured: 11, with the rest metric's rows that friction turns on; 47 without them).
TEST(tool, tapered_sleeve_scene_is_held_by_friction_as_its_taper_needs) {
  testing::TempDir dir;
  const auto r = run_tool({"run", (source_dir() / "meshes/scenes/tapered_sleeve.json").string(), "--output",
                           (dir / "out").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(dir / "out" / "report.json"));
  nlohmann::json solve, exported;
  for (const auto& stage : report["stages"]) {
    if (stage["name"] == "solve.relax") solve = stage["figures"];
    if (stage["name"] == "io.export") exported = stage["figures"];
  }
  ASSERT_TRUE(solve.contains("friction") && exported.contains("friction_needed") && exported.contains("pressure_regions"));
  EXPECT_EQ(solve["friction"].get<double>(), 0.3);
  EXPECT_EQ(solve["rest_metric_smoothing"].get<double>(), 0.005);
  EXPECT_TRUE(solve["converged"].get<bool>());
  EXPECT_LE(solve["iterations"].get<int>(), 40);
  const auto& f = exported["friction_needed"];
  ASSERT_TRUE(f.contains("median") && f.contains("beyond_friction_area_fraction"));
  EXPECT_NEAR(f["median"].get<double>(), 0.15, 0.01);
  EXPECT_EQ(f["beyond_friction_area_fraction"].get<double>(), 0.0);
  const auto& region = exported["pressure_regions"][0];
  EXPECT_GE(region["p05_pa"].get<double>(), 45.0);
  EXPECT_LE(region["p95_pa"].get<double>(), 55.0);
  const auto& piece = report["pieces"]["sleeve"];
  EXPECT_NE(read_file(dir / "out" / "friction_map.svg").find("the skin holds 0.3"), std::string::npos);
  EXPECT_LE(piece["solve"]["E_theta_max"].get<double>(), 1e-9);
  EXPECT_TRUE(piece["pattern"]["validity"]["valid"].get<bool>());
}

// The output contract that later checks rely on, on the demo scene.
TEST(tool, demo_run_writes_the_output_contract_bit_identically_twice) {
  testing::TempDir dir;
  std::string first_pattern;
  for (int run = 0; run < 2; ++run) {
    const fs::path out = dir / ("run" + std::to_string(run));
    const auto r = run_tool({"run", demo_scene, "--output", out.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto report = nlohmann::json::parse(read_file(out / "report.json"));
    ASSERT_TRUE(report.contains("stages"));
    for (const char* piece : {"front", "back"}) {
      const fs::path dirp = out / piece;
      for (const char* file : {"mesh.obj", "pattern.obj", "edges.csv", "pattern.svg"})
        ASSERT_TRUE(fs::is_regular_file(dirp / file)) << piece << "/" << file;
      const auto mesh = lines_of(read_file(dirp / "mesh.obj"));
      const auto flat = lines_of(read_file(dirp / "pattern.obj"));
      int mesh_v = 0, flat_v = 0;
      std::vector<std::string> mesh_f, flat_f;
      for (const auto& l : mesh) {
        mesh_v += l.rfind("v ", 0) == 0;
        if (l.rfind("f ", 0) == 0) mesh_f.push_back(l);
      }
      for (const auto& l : flat) {
        if (l.rfind("v ", 0) == 0) {
          ++flat_v;
          EXPECT_EQ(l.substr(l.rfind(' ') + 1), "0") << "pattern.obj vertex not at z = 0: " << l;
        }
        if (l.rfind("f ", 0) == 0) flat_f.push_back(l);
      }
      EXPECT_EQ(mesh_v, flat_v);
      EXPECT_EQ(mesh_f, flat_f);
      const auto edges = lines_of(read_file(dirp / "edges.csv"));
      ASSERT_GT(edges.size(), 1u);
      EXPECT_EQ(edges[0], "v0,v1,length,rest_length,strain,kind");
      int sewn = 0;
      for (size_t i = 1; i < edges.size(); ++i) {
        const auto kind = edges[i].substr(edges[i].rfind(',') + 1);
        EXPECT_TRUE(kind == "interior" || kind == "free" || kind == "sewn") << edges[i];
        sewn += kind == "sewn";
      }
      EXPECT_GT(sewn, 0);
      if (run == 0 && std::string(piece) == "front") first_pattern = read_file(dirp / "pattern.obj");
    }
  }
  // Same input, same output, bit for bit (report.json differs only in its timings).
  for (const char* piece : {"front", "back"})
    for (const char* file : {"mesh.obj", "pattern.obj", "edges.csv", "pattern.svg"})
      EXPECT_EQ(read_file(dir / "run0" / piece / file), read_file(dir / "run1" / piece / file)) << piece << "/" << file;
  EXPECT_FALSE(first_pattern.empty());
}


// solver.max_seconds from a scene: the run still ends with exit 0, flat patterns written, and
// the report says the solve was stopped by the time limit.
TEST(tool, solver_time_limit_stops_the_solve_and_the_report_says_so) {
  testing::TempDir dir;
  nlohmann::json scene = nlohmann::json::parse(read_file(demo_scene));
  for (auto& piece : scene["pieces"])
    piece["mesh"] = (demo_scene.parent_path() / piece["mesh"].get<std::string>()).lexically_normal().string();
  scene["solver"]["max_seconds"] = 1e-3;
  scene.erase("output");
  const fs::path scene_file = dir / "timed.json";
  std::ofstream(scene_file) << scene.dump(1);
  const fs::path out = dir / "out";
  const auto r = run_tool({"run", scene_file.string(), "--output", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(out / "report.json"));
  bool found = false;
  for (const auto& stage : report["stages"])
    if (stage["name"] == "solve.relax") {
      found = true;
      EXPECT_TRUE(stage["figures"]["time_limited"].get<bool>()) << stage.dump();
      EXPECT_FALSE(stage["figures"]["converged"].get<bool>());
      const auto& history = stage["figures"]["history"];
      EXPECT_EQ(history["max_angle_defect"].size(), history["delta_norm2"].size());
    }
  EXPECT_TRUE(found) << "no solve.relax stage in the report";
  for (const char* piece : {"front", "back"}) EXPECT_TRUE(fs::is_regular_file(out / piece / "pattern.obj")) << piece;
}

}  // namespace
}  // namespace pattern

namespace pattern {
namespace {

// A scene whose one piece, a helical ramp (tests/support/mesh_fixtures.h), has solved lengths
// that lay out past a full turn: the run splits it, solves and flattens again, and the summary
// says which stages ran twice and why, and what became of the piece; the output has the parts'
// folders, not the piece's, and a second run writes the same files.
TEST(tool, a_run_that_splits_a_piece_says_so_and_solves_it_again) {
  testing::TempDir dir;
  const testing::Spiral spiral = testing::flat_spiral_strip(60);
  std::ofstream(dir / "ramp.obj") << mesh_obj(spiral.mesh);
  std::ofstream(dir / "scene.json") << R"({"units": "mm", "pieces": [{"name": "ramp", "mesh": "ramp.obj"}], "output": "out"})";
  const auto r = run_tool({"run", "-q", (dir / "scene.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  int solves = 0, again = 0;
  bool split_line = false, part_lines = false;
  for (const std::string& line : lines_of(r.out)) {
    if (line.rfind("  solve.relax ", 0) == 0) ++solves;
    again += line.find("(again: 1 piece was split along cuts where their lengths lay out on themselves: solve with "
                       "the new seams as seams (asked by flatten.lengths))") != std::string::npos;
    split_line |= line.rfind("  ramp: imported 183 vertices, 240 faces; solve converged", 0) == 0 &&
                  line.find("; split into ramp_1 and ramp_2, solved again with the new seam") != std::string::npos;
    part_lines |= line.rfind("  ramp_2: a part of ramp, split where its lengths lay out on themselves; solve converged", 0) == 0;
  }
  EXPECT_EQ(solves, 2) << r.out;
  EXPECT_EQ(again, 2) << r.out;  // solve.relax and flatten.lengths
  // The second solve says it started from the first one's strains.
  EXPECT_NE(r.out.find("(asked by flatten.lengths))\n    started from the first solve's strains ("), std::string::npos)
      << r.out;
  EXPECT_TRUE(split_line) << r.out;
  EXPECT_TRUE(part_lines) << r.out;
  for (const char* part : {"ramp_1", "ramp_2"}) EXPECT_TRUE(fs::exists(dir / "out" / part / "pattern.svg")) << part;
  EXPECT_FALSE(fs::exists(dir / "out" / "ramp"));
  const auto report = nlohmann::json::parse(read_file(dir / "out" / "report.json"));
  EXPECT_TRUE(report["pieces"]["ramp"]["split"]["solved_again"].get<bool>());
  std::vector<std::string> passes;
  for (const auto& s : report["stages"])
    if (s.contains("pass")) passes.push_back(s["name"].get<std::string>() + " " + s["again_because"].get<std::string>().substr(0, 20));
  EXPECT_EQ(passes, (std::vector<std::string>{"solve.relax 1 piece was split al", "flatten.lengths 1 piece was split al"}));
  // Two passes, the same output bit for bit.
  ASSERT_EQ(run_tool({"run", "-q", (dir / "scene.json").string(), "-o", (dir / "again").string()}).exit_code, 0);
  for (const char* part : {"ramp_1", "ramp_2"})
    for (const char* file : {"mesh.obj", "pattern.obj", "edges.csv", "pattern.svg"}) {
      EXPECT_FALSE(read_file(dir / "out" / part / file).empty()) << part << "/" << file;
      EXPECT_EQ(read_file(dir / "out" / part / file), read_file(dir / "again" / part / file)) << part << "/" << file;
    }
  EXPECT_EQ(read_file(dir / "out" / "pattern.dxf"), read_file(dir / "again" / "pattern.dxf"));
}

TEST(tool, stage_lists_accept_repeats_and_commas) {
  for (const std::vector<std::string>& flags :
       {std::vector<std::string>{"--skip", "baseline.lscm", "--skip", "baseline.shrink"},
        std::vector<std::string>{"--skip", "baseline.lscm,baseline.shrink"}, std::vector<std::string>{"--skip=baseline.lscm,baseline.shrink"}}) {
    std::vector<std::string> args{"validate", demo_scene.string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto r = run_tool(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("skipped by --skip baseline.shrink"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace pattern
