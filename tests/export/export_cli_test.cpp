// `pattern run` end to end on the demo garment (two half-cylinders sewn on two seams, 50 Pa at
// one anchor, all three baselines): the files of the output contract exist, the comparison
// covers every method, our pattern meets the anchor's pressure far better than the baselines,
// and two runs write identical files.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_tool.h"

namespace pattern {
namespace {

using testing::read_file;
using testing::run_tool;
using testing::TempDir;

void write_scene(const TempDir& dir) {
  const auto gen = run_tool({"generate", "cylinder-halves", "-o", (dir / "cyl.obj").string(), "--radius", "54.75"});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  std::ofstream(dir / "scene.json") << R"({
  "units": "mm",
  "pieces": [ { "name": "front", "mesh": "cyl_front.obj" }, { "name": "back", "mesh": "cyl_back.obj" } ],
  "seams": "auto",
  "anchors": [ { "point": [0, 54.75, 46.15], "pressure": 50, "unit": "Pa" } ],
  "baselines": ["lscm", "arap", "shrink"],
  "export": { "seam_allowance": 8 },
  "output": "out"
})";
}

TEST(ExportCli, demo_run_writes_contract_files_and_a_comparison_of_every_method) {
  TempDir dir;
  write_scene(dir);
  const auto run = run_tool({"run", "-q", (dir / "scene.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // The summary gives the pressure map per piece and for the whole garment: Laplace's 50 Pa.
  EXPECT_NE(run.out.find("pressure median 50 Pa (0.375 mmHg), 90 % of the area 50 to 50 Pa (the whole garment)"),
            std::string::npos)
      << run.out;
  const auto out = dir / "out";
  for (const char* piece : {"front", "back"})
    for (const char* file : {"mesh.obj", "pattern.obj", "edges.csv", "pattern.svg", "pattern_uv.obj", "strain.ply", "pressure.ply",
                             "overlay.svg"})
      EXPECT_TRUE(std::filesystem::exists(out / piece / file)) << piece << "/" << file;
  for (const char* method : {"lscm", "arap", "shrink"})
    EXPECT_TRUE(std::filesystem::exists(out / "baselines" / method / "front/pattern.obj")) << method;
  EXPECT_TRUE(std::filesystem::exists(out / "pattern.dxf"));
  EXPECT_TRUE(std::filesystem::exists(out / "pressure_map.svg"));
  EXPECT_TRUE(std::filesystem::exists(out / "strain_map.svg"));
  // The friction map: written, finite.
  const std::string friction = read_file(out / "friction_map.svg");
  EXPECT_NE(friction.find("Friction the skin must supply"), std::string::npos);
  EXPECT_EQ(friction.find("nan"), std::string::npos);
  // The anchor (at +y, on the front) is marked once, in the view from +y, with what it got.
  const std::string map = read_file(out / "pressure_map.svg");
  size_t rings = 0;
  const std::string ring = "<circle class=\"marker\"";
  for (size_t at = map.find(ring); at != std::string::npos; at = map.find(ring, at + 1)) ++rings;
  EXPECT_EQ(rings, 1u);
  EXPECT_NE(map.find("asked 50 Pa, the patterns give 50 Pa (0.375 mmHg)"), std::string::npos);
  const std::string md = read_file(out / "compare.md");
  for (const char* row : {"| ours |", "| lscm |", "| arap |", "| shrink |"}) EXPECT_NE(md.find(row), std::string::npos) << row;

  const auto report = nlohmann::json::parse(read_file(out / "report.json"));
  // The sewn cylinder balances: no friction needed (measured 2e-13).
  for (const auto& stage : report["stages"])
    if (stage["name"] == "io.export") {
      ASSERT_TRUE(stage["figures"].contains("friction_needed"));
      ASSERT_TRUE(stage["figures"]["friction_needed"].contains("p95"));
      EXPECT_LT(stage["figures"]["friction_needed"]["p95"].get<double>(), 1e-6);
    }
  const auto& cmp = report["pieces"]["front"]["compare"];
  for (const char* method : {"ours", "lscm", "arap", "shrink"}) {
    ASSERT_TRUE(cmp.contains(method)) << method;
    EXPECT_EQ(cmp[method]["validity"]["valid"], true) << method;
  }
  // The anchor asks for 50 Pa. Our pattern is computed for it; LSCM and ARAP are isometric
  // (no stretch, no pressure), the 10% shrink gives a uniform 11% strain and misses too.
  const double ours = cmp["ours"]["E_P_pa"].get<double>();
  EXPECT_LT(ours, 0.5);
  for (const char* method : {"lscm", "arap", "shrink"}) EXPECT_GT(cmp[method]["E_P_pa"].get<double>(), 10 * ours + 5) << method;
  EXPECT_LE(report["pieces"]["front"]["flatten"]["E_L"].get<double>(), 1e-6);
  // Laplace's law on the sewn cylinder: the map is the anchor's 50 Pa wherever the body is
  // under the garment, on both pieces (measured: 50 Pa to 2.5e-8).
  for (const char* piece : {"front", "back"}) {
    const auto& map = report["pieces"][piece]["pattern"]["pressure_map"];
    EXPECT_GT(map["vertices"].get<int>(), 200) << piece;
    EXPECT_NEAR(map["min_pa"].get<double>(), 50.0, 0.5) << piece;
    EXPECT_NEAR(map["max_pa"].get<double>(), 50.0, 0.5) << piece;
    EXPECT_NEAR(map["mean_mmhg"].get<double>(), 50.0 / 133.322, 0.5 / 133.322) << piece;
  }
}

TEST(ExportCli, two_runs_write_bit_identical_pattern_files) {
  TempDir dir;
  write_scene(dir);
  ASSERT_EQ(run_tool({"run", "-q", (dir / "scene.json").string(), "-o", (dir / "a").string()}).exit_code, 0);
  ASSERT_EQ(run_tool({"run", "-q", (dir / "scene.json").string(), "-o", (dir / "b").string()}).exit_code, 0);
  for (const char* file : {"front/pattern.obj", "front/edges.csv", "front/pattern.svg", "back/mesh.obj", "pattern.dxf",
                           "baselines/lscm/back/pattern.obj", "baselines/arap/back/pattern.obj", "front/overlay.svg",
                           "front/pressure.ply", "back/strain.ply", "pressure_map.svg", "strain_map.svg", "friction_map.svg"}) {
    const std::string a = read_file(dir / "a" / file), b = read_file(dir / "b" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs between two runs";
  }
}

}  // namespace
}  // namespace pattern

namespace pattern {
namespace {

TEST(ExportCli, skipping_the_solver_gives_a_geometric_pattern_said_so_in_the_report) {
  TempDir dir;
  write_scene(dir);
  const auto run = run_tool({"run", "-q", (dir / "scene.json").string(), "--skip", "solve.relax"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(read_file(dir / "out/report.json"));
  EXPECT_EQ(report["pieces"]["front"]["flatten"]["geometric"], true);
  EXPECT_EQ(report["pieces"]["front"]["export"]["geometric"], true);
  // A geometric pattern of a developable piece is an isometry: E_L against the 3D lengths ~ 0.
  EXPECT_LE(report["pieces"]["front"]["flatten"]["E_L"].get<double>(), 1e-9);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/front/pattern.obj"));
  EXPECT_NE(read_file(dir / "out/front/pattern.svg").find("geometric pattern"), std::string::npos);
}

}  // namespace
}  // namespace pattern
