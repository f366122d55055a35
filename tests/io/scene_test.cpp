#include "pattern/io/scene.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "pattern/error.h"
#include "pattern/pipeline/pipeline.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::source_dir;

fs::path scenes_dir() { return source_dir() / "meshes" / "scenes"; }

json minimal() {
  return json::parse(R"({"units": "mm", "pieces": [{"name": "front", "mesh": "../generated/cylinder_r54.75_front.obj"}]})");
}

// The scene error raised for `j`, or an empty string if it parses.
std::string scene_error(const json& j) {
  try {
    const Scene scene = parse_scene(j, scenes_dir());
    plan_run(builtin_registry(), scene, {});
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene) << e.message();
    return e.message() + " | " + e.hint();
  }
  return "";
}

TEST(scene, minimal_scene_parses_with_defaults_and_converts_units) {
  json j = minimal();
  j["units"] = "dm";
  j["anchors"] = json::parse(R"([{"point": [1, 2, 3], "pressure": 1, "unit": "mmHg"}, {"point": [0, 0, 0], "strain": 0.2}])");
  const Scene scene = parse_scene(j, scenes_dir());
  EXPECT_EQ(scene.units, LengthUnit::dm);
  ASSERT_EQ(scene.anchors.size(), 2u);
  EXPECT_EQ(scene.anchors[0].point, Vec3(100, 200, 300));
  EXPECT_DOUBLE_EQ(scene.anchors[0].value, 133.322);
  EXPECT_EQ(scene.anchors[1].target, AnchorTarget::strain);
  EXPECT_EQ(scene.seam_mode, SeamMode::none);
  EXPECT_EQ(scene.material.pressure_model, PressureModel::membrane);
  EXPECT_EQ(scene.output, (scenes_dir() / "out").lexically_normal());
  EXPECT_TRUE(fs::is_regular_file(scene.pieces[0].mesh));
}

// The fabric's friction on skin: frictionless unless the scene gives it.
TEST(scene, material_friction_is_read_and_defaults_to_frictionless) {
  EXPECT_EQ(parse_scene(minimal(), scenes_dir()).material.friction, 0.0);
  json j = minimal();
  j["material"] = json::parse(R"({"friction": 0.4})");
  EXPECT_EQ(parse_scene(j, scenes_dir()).material.friction, 0.4);
}

// Up on the body, in the mesh's axes: +z unless the scene says otherwise, an axis or a direction.
TEST(scene, up_is_plus_z_by_default_and_takes_an_axis_or_a_direction) {
  EXPECT_EQ(parse_scene(minimal(), scenes_dir()).up, Vec3::UnitZ());
  const std::pair<const char*, Vec3> cases[] = {{R"("+y")", Vec3::UnitY()},
                                                {R"("y")", Vec3::UnitY()},
                                                {R"("-x")", -Vec3::UnitX()},
                                                {R"("-z")", -Vec3::UnitZ()},
                                                {"[0, 3, 4]", Vec3(0, 0.6, 0.8)},
                                                {"[1e200, 0, 0]", Vec3::UnitX()},
                                                {"[1e300, 1e300, 0]", Vec3(1, 1, 0).normalized()},
                                                {"[0, 0, -1e-13]", -Vec3::UnitZ()}};
  for (const auto& [given, expected] : cases) {
    json j = minimal();
    j["up"] = json::parse(given);
    EXPECT_NEAR((parse_scene(j, scenes_dir()).up - expected).norm(), 0.0, 1e-15) << given;
  }
}

// Pressure regions in the scene's units and pressure unit, a band's up the scene's.
TEST(scene, pressure_regions_are_read_in_the_scenes_units_with_its_up) {
  json j = minimal();
  j["units"] = "dm";
  j["up"] = "+y";
  j["pressure_regions"] = json::parse(R"([
    {"name": "calf", "heights": [-5.6, -4.8], "pressure": 20, "unit": "mmHg", "evenness": 1},
    {"name": "scar", "point": [1, 2, 3], "radius": 0.5, "pressure": 3000}])");
  const Scene scene = parse_scene(j, scenes_dir());
  ASSERT_EQ(scene.pressure_regions.size(), 2u);
  const PressureRegion& band = scene.pressure_regions[0];
  EXPECT_EQ(band.name, "calf");
  EXPECT_EQ(band.shape, RegionShape::band);
  EXPECT_EQ(band.up, Vec3::UnitY());
  EXPECT_DOUBLE_EQ(band.from, -560.0);
  EXPECT_DOUBLE_EQ(band.to, -480.0);
  EXPECT_DOUBLE_EQ(band.value, 20 * 133.322);
  EXPECT_EQ(band.evenness, 1.0);
  EXPECT_TRUE(band.contains(Vec3(7, -560, 7)));   // from is in
  EXPECT_FALSE(band.contains(Vec3(7, -480, 7)));  // to is out: bands end to end share nothing
  const PressureRegion& ball = scene.pressure_regions[1];
  EXPECT_EQ(ball.shape, RegionShape::ball);
  EXPECT_EQ(ball.center, Vec3(100, 200, 300));
  EXPECT_DOUBLE_EQ(ball.radius, 50.0);
  EXPECT_EQ(ball.evenness, 0.0);
  EXPECT_TRUE(ball.contains(Vec3(100, 249, 300)));
  EXPECT_FALSE(ball.contains(Vec3(100, 251, 300)));
}

TEST(scene, every_bad_scene_names_the_key_that_is_wrong) {
  struct Case {
    const char* patch;  // JSON merge patch applied to the minimal scene
    const char* expected;
  };
  const Case cases[] = {
      {R"({"units": null})", "units: is missing"},
      {R"({"units": "inch"})", "units: is \"inch\""},
      {R"({"pieces": null})", "pieces: is missing"},
      {R"({"pieces": []})", "pieces: must be a non-empty list"},
      {R"({"colour": "red"})", "colour: unknown key"},
      {R"({"pieces": [{"name": "a", "mesh": "nope.obj"}]})", "pieces[0].mesh: file"},
      {R"({"pieces": [{"name": "a b", "mesh": "../generated/cylinder_r54.75_front.obj"}]})", "pieces[0].name"},
      {R"({"pieces": [{"name": "a", "mesh": "../generated/cylinder_r54.75_front.obj", "colour": 1}]})", "pieces[0].colour: unknown key"},
      {R"({"pieces": [{"name": "a", "mesh": "../generated/cylinder_r54.75_front.obj", "repair": ["magic"]}]})", "not a known repair"},
      {R"({"seams": "sometimes"})", "seams: is \"sometimes\""},
      {R"({"seams": [{"name": "s", "pieces": ["front", "ghost"]}]})", "seams[0].pieces[1]: names piece \"ghost\""},
      {R"({"anchors": [{"point": [0, 0], "pressure": 5}]})", "anchors[0].point: must be a list of 3 numbers"},
      {R"({"anchors": [{"point": [0, 0, 0]}]})", "anchors[0]: gives neither pressure nor strain"},
      {R"({"anchors": [{"point": [0, 0, 0], "pressure": 5, "strain": 0.1}]})", "gives both pressure and strain"},
      {R"({"anchors": [{"point": [0, 0, 0], "pressure": -5}]})", "anchors[0].pressure: is -5"},
      {R"({"anchors": [{"point": [0, 0, 0], "pressure": 5, "unit": "psi"}]})", "anchors[0].unit"},
      {R"({"material": {"stiffness": -1}})", "material.stiffness"},
      {R"({"material": {"stiffness": 0}})", "material.stiffness: must be positive"},
      {R"({"material": {"pressure_model": "magic"}})", "material.pressure_model"},
      {R"({"material": {"young": 3}})", "material.young: unknown key"},
      {R"({"material": {"friction": -0.2}})", "material.friction: is -0.2, outside 0 to 5"},
      {R"({"material": {"friction": "high"}})", "material.friction: is string, not a number"},
      {R"({"material": {"pressure_model": "paper", "friction": 0.4}})", "material.friction: needs the membrane pressure model"},
      {R"({"baselines": ["bff"]})", "\"bff\" is not a baseline"},
      {R"({"version": 2})", "version"},
      {R"({"sewing": {"tolerance": -1}})", "sewing.tolerance: is -1, below the minimum"},
      {R"({"sewing": {"tol": 1}})", "sewing: unknown key \"tol\""},
      {R"({"sewing": 3})", "sewing: is number, not an object"},
      {R"({"up": "sideways"})", "up: is \"sideways\", not one of +x, -x, +y, -y, +z, -z"},
      {R"({"up": [0, 0, 0]})", "up: is [0,0,0], a direction of length 0"},
      {R"({"up": [0, "1", 0]})", "up[1]: is \"1\", not a finite number"},
      {R"({"up": 1})", "up: is 1, not an axis or a direction"},
  };
  for (const auto& c : cases) {
    json j = minimal();
    j.merge_patch(json::parse(c.patch));
    const std::string error = scene_error(j);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.patch << "\n  gave: " << error;
  }
}

TEST(scene, malformed_json_reports_file_line_and_column) {
  testing::TempDir dir;
  const fs::path file = dir / "broken.json";
  std::ofstream(file) << "{\n  \"units\": \"mm\",\n  \"pieces\": [ oops ]\n}\n";
  try {
    load_scene(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("broken.json:3:"), std::string::npos) << e.message();
  }
}

TEST(scene, every_json_example_in_the_docs_parses_and_plans) {
  int examples = 0;
  for (const char* doc : {"docs/scene.md"}) {
    const std::string text = testing::read_file(source_dir() / doc);
    ASSERT_FALSE(text.empty()) << doc;
    static const std::regex block("```json\\n([\\s\\S]*?)```");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), block); it != std::sregex_iterator(); ++it) {
      const json j = json::parse((*it)[1].str(), nullptr, true, true);
      const Scene scene = parse_scene(j, scenes_dir());
      try {
        plan_run(builtin_registry(), scene, {});
      } catch (const Error& e) {
        ADD_FAILURE() << e.message() << " | " << e.hint() << "\n" << (*it)[1].str();
      }
      ++examples;
    }
  }
  EXPECT_GE(examples, 3);
}

TEST(scene, every_scene_in_meshes_scenes_parses) {
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(scenes_dir())) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    try {
      load_scene(entry.path());
    } catch (const Error& e) {
      // Scenes that read ../shared/meshes are checked only where it exists.
      if (e.message().find("shared/meshes") == std::string::npos) ADD_FAILURE() << e.message();
    }
  }
  EXPECT_GE(scenes, 1);
}

}  // namespace
}  // namespace pattern
