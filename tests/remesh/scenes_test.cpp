// The scenes in meshes/scenes/ that cut and remesh bodies from ../shared/meshes, run stage by
// stage through the built-in stages (the same stages `pattern run` plans), and checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "pattern/error.h"
#include "pattern/io/output_dir.h"
#include "pattern/io/scene.h"
#include "pattern/pipeline/registry.h"
#include "pattern/stage.h"
#include "support/run_tool.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

namespace fs = std::filesystem;

struct Chain {
  Garment garment;
  RunReport report;
};

// Runs `stages` in order on the scene, as the pipeline would. The cut section's nested keys
Chain run_chain(const fs::path& scene_file, const std::vector<std::string>& stages, const fs::path& output,
                std::function<void(Scene&)> edit = {}) {
  Scene scene = load_scene(scene_file);
  if (edit) edit(scene);
  scene.output = output;
  OutputDir out(output);
  Chain chain;
  for (const auto& name : stages) {
    const Stage* stage = builtin_registry().find(name);
    if (!stage) throw Error(ErrorCode::internal, "no stage " + name);
    const StageInfo& info = stage->info();
    nlohmann::json section;
    if (!info.section.empty() && scene.sections.contains(info.section)) section = scene.sections[info.section];
    const Options options = Options::parse(info.options, section, info.section.empty() ? info.name : info.section);
    StageRecord record;
    record.name = name;
    StageContext ctx{scene, options, chain.garment, out, chain.report, record, {}};
    try {
      stage->run(ctx);
    } catch (const Error& e) {
      throw e.with_context(name);
    }
    record.status = ctx.skipped_because ? StageStatus::skipped : StageStatus::ran;
    if (ctx.skipped_because) record.reason = *ctx.skipped_because;
    chain.report.stages.push_back(record);
  }
  return chain;
}

fs::path scene_path(const std::string& name) { return testing::source_dir() / "meshes" / "scenes" / (name + ".json"); }

const std::vector<std::string> to_tags = {"io.import", "mesh.validate", "seams.cut", "mesh.remesh", "seams.tag"};

int count_kind(const Piece& piece, EdgeKind kind) {
  return static_cast<int>(std::count(piece.edge_kind.begin(), piece.edge_kind.end(), kind));
}

const StageRecord& record_of(const Chain& chain, const std::string& name) {
  for (const auto& r : chain.report.stages)
    if (r.name == name) return r;
  throw Error(ErrorCode::internal, "stage did not run: " + name);
}


// Largest relative difference, over all seams, between the flat lengths of the two sides.
double worst_sewn_length_difference(const Garment& g) {
  double worst = 0.0;
  for (const auto& seam : g.seams) {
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
    worst = std::max(worst, std::abs(la - lb) / std::max(la, lb));
  }
  return worst;
}

const std::vector<std::string> to_flat = {"io.import", "mesh.validate", "seams.cut", "mesh.remesh", "seams.tag",
                                          "anchors.place", "solve.relax", "flatten.lengths"};

void expect_remesh_quality(const Chain& chain) {
  for (const auto& piece : chain.garment.pieces) {
    SCOPED_TRACE(piece.name);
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

TEST(scenes, tights_scene_cuts_four_disks_sewn_on_nine_seams_with_quality) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "makehuman-assets/tightshelper.obj");
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("tights"), to_tags, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 4u);
  for (const char* name : {"front", "back", "left_leg", "right_leg"}) {
    const int p = chain.garment.piece_index(name);
    ASSERT_GE(p, 0) << name;
    EXPECT_EQ(chain.garment.pieces[p].topology.boundary_loops.size(), 1u) << name;
  }
  // front+back on 4 (sides, shoulders), each of front and back with each leg (waist halves),
  // and the legs with each other along the centre seam, one run from front to back waist.
  EXPECT_EQ(chain.garment.seams.size(), 9u);
  expect_remesh_quality(chain);
}

// The whole chain on the tights takes minutes on two cores (the solve), so it runs only when
// PATTERN_SLOW_TESTS is set.
TEST(scenes, tights_scene_runs_cut_remesh_tag_solve_flatten_with_equal_sewn_lengths) {
  PATTERN_SHARED_MESH_OR_SKIP(mesh, "makehuman-assets/tightshelper.obj");
  if (!std::getenv("PATTERN_SLOW_TESTS")) GTEST_SKIP() << "slow (solves ~30k faces): set PATTERN_SLOW_TESTS=1";
  testing::TempDir dir;
  const Chain chain = run_chain(scene_path("tights"), to_flat, dir / "out");
  ASSERT_EQ(chain.garment.pieces.size(), 4u);
  expect_remesh_quality(chain);
  ASSERT_EQ(chain.garment.seams.size(), 9u);
  EXPECT_LT(worst_sewn_length_difference(chain.garment), 1e-6);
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
