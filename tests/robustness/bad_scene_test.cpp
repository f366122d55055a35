// Bad scenes: missing keys, unknown keys, wrong units, anchors off the surface, files that do
// not exist, negative stiffness, malformed JSON. Each goes through the `pattern` tool as a user
// would run it, with `validate` or `run`.
#include <gtest/gtest.h>

#include "robustness/bad_input.h"

namespace pattern::robustness {
namespace {

struct SceneCase {
  const char* name;
  // The scene file's text; `%MESH%` stands for a good mesh, `%DIR%` for the case's folder.
  const char* scene;
  const char* command;  // "validate" or "run"
  const char* expected;
  std::vector<int> exit_codes = {2};
  std::vector<std::string> flags = {};
};

std::string substitute(std::string text, const std::string& key, const std::string& value) {
  for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
    text.replace(at, key.size(), value);
  return text;
}

#define MESH_PIECE R"("pieces": [{"name": "p", "mesh": %MESH%}])"

const SceneCase scene_cases[] = {
    // Malformed files.
    {"empty_file", "", "validate", "invalid JSON"},
    {"truncated_json", R"({"units": "mm", "pieces": [{"name": "p", )", "validate", "invalid JSON"},
    {"trailing_garbage", R"({"units": "mm", )" MESH_PIECE R"(} xyz)", "validate", "invalid JSON"},
    {"top_level_array", R"([1, 2, 3])", "validate", "not a JSON object"},
    {"binary_bytes", "\x01\x02\xff\xfe\x80", "validate", "invalid JSON"},
    {"number_overflow", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 1e999, 0], "pressure": 5}]})",
     "validate", "number overflow parsing '1e999'"},
    // Missing keys.
    {"missing_units", "{" MESH_PIECE "}", "validate", "units: is missing"},
    {"missing_pieces", R"({"units": "mm"})", "validate", "pieces: is missing"},
    {"empty_pieces", R"({"units": "mm", "pieces": []})", "validate", "pieces: must be a non-empty list"},
    {"pieces_not_a_list", R"({"units": "mm", "pieces": "leg.obj"})", "validate", "pieces: must be a non-empty list"},
    {"piece_without_mesh", R"({"units": "mm", "pieces": [{"name": "p"}]})", "validate", "pieces[0].mesh: is missing"},
    {"piece_without_name", R"({"units": "mm", "pieces": [{"mesh": %MESH%}]})", "validate", "pieces[0].name: is missing"},
    {"anchor_without_point", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"pressure": 5}]})", "validate",
     "anchors[0].point: is missing"},
    {"anchor_without_target", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46]}]})", "validate",
     "gives neither pressure nor strain"},
    {"seam_without_pieces", R"({"units": "mm", )" MESH_PIECE R"(, "seams": [{"name": "s"}]})", "validate",
     "seams[0].pieces: is missing"},
    // Unknown keys.
    {"unknown_top_level_key", R"({"units": "mm", )" MESH_PIECE R"(, "colour": "red"})", "validate", "colour: unknown key"},
    {"unknown_piece_key", R"({"units": "mm", "pieces": [{"name": "p", "mesh": %MESH%, "colour": 1}]})", "validate",
     "pieces[0].colour: unknown key"},
    {"unknown_anchor_key", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "force": 5}]})",
     "validate", "anchors[0].force: unknown key"},
    {"unknown_material_key", R"({"units": "mm", )" MESH_PIECE R"(, "material": {"young": 3}})", "validate",
     "material.young: unknown key"},
    {"unknown_solver_option", R"({"units": "mm", )" MESH_PIECE R"(, "solver": {"speed": "fast"}})", "validate", "speed"},
    {"unknown_repair", R"({"units": "mm", "pieces": [{"name": "p", "mesh": %MESH%, "repair": ["magic"]}]})", "validate",
     "not a known repair"},
    {"unknown_baseline", R"({"units": "mm", )" MESH_PIECE R"(, "baselines": ["bff"]})", "validate", "\"bff\" is not a baseline"},
    {"unknown_seam_mode", R"({"units": "mm", )" MESH_PIECE R"(, "seams": "sometimes"})", "validate", "seams: is \"sometimes\""},
    {"seam_names_unknown_piece", R"({"units": "mm", )" MESH_PIECE R"(, "seams": [{"name": "s", "pieces": ["p", "ghost"]}]})",
     "validate", "names piece \"ghost\""},
    {"anchor_names_unknown_piece", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "strain": 0.1, "piece": "ghost"}]})",
     "validate", "names piece \"ghost\""},
    {"unknown_stage_in_only", R"({"units": "mm", )" MESH_PIECE R"(})", "validate", "no such stage", {2}, {"--only", "solve.magic"}},
    // Wrong units and wrong types.
    {"unknown_length_unit", R"({"units": "inch", )" MESH_PIECE R"(})", "validate", "units: is \"inch\""},
    {"units_as_number", R"({"units": 10, )" MESH_PIECE R"(})", "validate", "units: is number"},
    {"unknown_pressure_unit", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "pressure": 5, "unit": "psi"}]})",
     "validate", "anchors[0].unit"},
    {"strain_with_a_unit", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "strain": 0.1, "unit": "Pa"}]})",
     "validate", "a strain has no unit"},
    {"pressure_as_string", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "pressure": "50 Pa"}]})",
     "validate", "anchors[0].pressure: is string"},
    {"point_with_two_coordinates", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75], "pressure": 5}]})",
     "validate", "anchors[0].point: must be a list of 3 numbers"},
    {"point_with_a_string", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, "y", 46], "pressure": 5}]})",
     "validate", "anchors[0].point[1]"},
    {"solver_section_not_an_object", R"({"units": "mm", )" MESH_PIECE R"(, "solver": 3})", "validate", "solver"},
    {"version_two", R"({"version": 2, "units": "mm", )" MESH_PIECE R"(})", "validate", "version"},
    // Values out of range.
    {"negative_stiffness", R"({"units": "mm", )" MESH_PIECE R"(, "material": {"stiffness": -10}})", "validate",
     "material.stiffness"},
    {"zero_stiffness", R"({"units": "mm", )" MESH_PIECE R"(, "material": {"stiffness": 0}})", "validate",
     "material.stiffness: must be positive"},
    {"negative_paper_coefficient", R"({"units": "mm", )" MESH_PIECE R"(, "material": {"s": -1}})", "validate", "material.s"},
    {"negative_friction", R"({"units": "mm", )" MESH_PIECE R"(, "material": {"friction": -0.4}})", "validate",
     "material.friction: is -0.4, outside 0 to 5"},
    {"friction_under_eq_5", R"({"units": "mm", )" MESH_PIECE R"(, "material": {"pressure_model": "paper", "friction": 0.4}})",
     "validate", "material.friction: needs the membrane pressure model"},
    {"negative_pressure", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "pressure": -5}]})",
     "validate", "anchors[0].pressure: is -5"},
    {"negative_strain", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "strain": -0.1}]})",
     "validate", "anchors[0].strain"},
    {"negative_solver_tolerance", R"({"units": "mm", )" MESH_PIECE R"(, "solver": {"tolerance": -1}})", "validate", "tolerance"},
    {"unknown_solver_mode", R"({"units": "mm", )" MESH_PIECE R"(, "solver": {"mode": "fast"}})", "validate", "mode"},
    {"small_part_over_a_half", R"({"units": "mm", )" MESH_PIECE R"(, "flatten": {"small_part": 0.7}})", "validate",
     "small_part"},
    {"up_of_length_zero", R"({"units": "mm", "up": [0, 0, 0], )" MESH_PIECE R"(})", "validate", "up"},
    {"region_with_heights_and_a_point",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "heights": [0, 10], "point": [0, 0, 0], "pressure": 5}]})",
     "validate", "pressure_regions[0]: gives both heights and a point or radius"},
    {"region_without_a_shape", R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "pressure": 5}]})",
     "validate", "gives neither heights nor a point and radius"},
    {"region_without_pressure", R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "heights": [0, 10]}]})",
     "validate", "pressure_regions[0].pressure: is missing"},
    {"region_heights_upside_down",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "heights": [60, 20], "pressure": 5}]})", "validate",
     "from must be below to"},
    {"region_without_radius",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "point": [0, 54.75, 46], "pressure": 5}]})",
     "validate", "pressure_regions[0].radius: is missing"},
    {"region_names_twice",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "heights": [0, 10], "pressure": 5}, {"name": "r", "heights": [10, 20], "pressure": 5}]})",
     "validate", "is used by two pressure regions"},
    {"region_in_mmhg_as_text",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "r", "heights": [0, 10], "pressure": 5, "unit": "bar"}]})",
     "validate", "pressure_regions[0].unit"},
    // Names.
    {"piece_name_with_a_slash", R"({"units": "mm", "pieces": [{"name": "../p", "mesh": %MESH%}]})", "validate",
     "is not a valid piece name"},
    {"duplicate_piece_names", R"({"units": "mm", "pieces": [{"name": "p", "mesh": %MESH%}, {"name": "p", "mesh": %MESH%}]})",
     "validate", "is used by two pieces"},
    // Files.
    {"mesh_file_does_not_exist", R"({"units": "mm", "pieces": [{"name": "p", "mesh": "no_such_leg.obj"}]})", "validate",
     "does not exist"},
    {"mesh_is_a_folder", R"({"units": "mm", "pieces": [{"name": "p", "mesh": "."}]})", "validate", "does not exist"},
    // Errors found while running: the output folder must not appear.
    {"anchor_off_the_surface", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 500, 46], "pressure": 5}]})",
     "run", "off the surface"},
    {"anchor_in_the_wrong_units", R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 5.475, 4.6], "pressure": 5}]})",
     "run", "anchors[0]: point"},
    {"contradictory_anchors_at_one_vertex",
     R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "pressure": 5}, {"point": [0, 54.75, 46.01], "pressure": 500}]})",
     "run", "which another anchor already prescribes"},
    {"start_from_not_a_folder",
     R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "pressure": 5}], "solver": {"start_from": "no_such_run"}})",
     "run", "/no_such_run is not a folder"},
    {"start_from_empty",
     R"({"units": "mm", )" MESH_PIECE R"(, "anchors": [{"point": [0, 54.75, 46], "pressure": 5}], "solver": {"start_from": ""}})",
     "run", "solver.start_from is empty"},
    {"band_off_the_garment",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "calf", "heights": [500, 600], "pressure": 5}]})", "run",
     "pressure_regions[0] ('calf'): no vertex of the garment off its openings lies between heights"},
    {"ball_off_the_garment",
     R"({"units": "mm", )" MESH_PIECE R"(, "pressure_regions": [{"name": "scar", "point": [0, 0, 50], "radius": 10, "pressure": 5}]})",
     "run", "pressure_regions[0] ('scar'): no vertex of the garment off its openings lies within"},
    {"group_that_does_not_exist", R"({"units": "mm", "pieces": [{"name": "p", "mesh": %MESH%, "group": "helper-tights"}]})",
     "run", "helper-tights", {2}},
};

void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

class bad_scene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(bad_scene, is_refused_with_a_message_naming_the_problem_and_no_output) {
  const SceneCase& c = GetParam();
  pattern::testing::TempDir dir;
  std::string text = substitute(c.scene, "%MESH%", quoted(good_mesh()));
  text = substitute(text, "%DIR%", dir.path().string());
  const fs::path scene = dir / "scene.json";
  write_bytes(scene, text);
  BadInput input{c.name, {c.command}, c.expected, c.exit_codes};
  for (const auto& f : c.flags) input.command.push_back(f);
  expect_refused(input, scene, dir.path());
}

INSTANTIATE_TEST_SUITE_P(corpus, bad_scene, ::testing::ValuesIn(scene_cases),
                         [](const ::testing::TestParamInfo<SceneCase>& info) { return std::string(info.param.name); });

TEST(bad_scene_file, that_does_not_exist_is_refused_naming_the_file) {
  pattern::testing::TempDir dir;
  expect_refused({"scene_file_missing", {"run"}, "no_such_scene.json", {2}}, dir / "no_such_scene.json", dir.path());
}

TEST(bad_scene_file, that_is_a_folder_is_refused) {
  pattern::testing::TempDir dir;
  fs::create_directories(dir / "scene.json");
  expect_refused({"scene_is_a_folder", {"validate"}, "scene.json", {2}}, dir / "scene.json", dir.path());
}

TEST(bad_scene_corpus, holds_at_least_forty_scenes) {
  EXPECT_GE(std::size(scene_cases), 40u);
}

}  // namespace
}  // namespace pattern::robustness
