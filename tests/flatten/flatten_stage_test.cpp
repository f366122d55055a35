// flatten.lengths as a stage: what it refuses (a closed piece, an invalid pattern) and what it
// reports.
#include <gtest/gtest.h>

#include <cmath>

#include "pattern/error.h"
#include "pattern/io/output_dir.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/pipeline/registry.h"
#include "support/mesh_fixtures.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

Piece piece_of(const TriangleMesh& mesh, bool rest_lengths) {
  Piece p = make_piece("p", mesh);
  if (rest_lengths) p.rest_lengths = edge_lengths(p.mesh, p.topology);
  return p;
}

// Runs flatten.lengths with `section`; returns the report of piece "p".
nlohmann::json run_flatten(Garment& garment, const nlohmann::json& section = nlohmann::json::object()) {
  testing::TempDir dir;
  OutputDir output(dir / "out");
  const Stage* stage = builtin_registry().find("flatten.lengths");
  const Options options = Options::parse(stage->info().options, section, "flatten");
  Scene scene;
  RunReport report;
  StageRecord record;
  StageContext ctx{scene, options, garment, output, report, record, {}};
  stage->run(ctx);
  return report.pieces["p"]["flatten"];
}

TEST(FlattenStage, a_closed_piece_is_refused_as_a_bad_mesh_with_a_cut_hint) {
  // A tetrahedron: closed, every edge has two faces.
  TriangleMesh tetra;
  tetra.positions = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0), Vec3(0, 0, 10)};
  tetra.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  Garment g;
  g.pieces.push_back(piece_of(tetra, true));
  try {
    run_flatten(g);
    FAIL() << "a closed piece was flattened";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
    EXPECT_NE(e.message().find("closed"), std::string::npos) << e.message();
    EXPECT_NE(e.hint().find("seams.cut"), std::string::npos) << e.hint();
  }
}

// A closed part beside an open one (an octahedron in the same piece as a disk) cannot be laid
// flat either: refused before the solve and when the stage runs, with the part named.
TEST(FlattenStage, a_closed_part_of_a_piece_with_several_parts_is_refused_with_the_part_named) {
  // The octahedron first, so that the closed part is part 1 (and a check of part 1 alone, or
  // of the last part alone, misses nothing).
  TriangleMesh mesh = testing::octahedron();
  for (Vec3& p : mesh.positions) p = 10 * p + Vec3(100, 0, 0);
  const TriangleMesh disk = make_flat_disk({.radius = 30, .edge_length = 8});
  const int offset = mesh.vertex_count();
  for (const Vec3& p : disk.positions) mesh.positions.push_back(p);
  for (const auto& t : disk.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  Garment g;
  g.pieces.push_back(piece_of(mesh, true));
  ASSERT_EQ(g.pieces[0].topology.component_count, 2);
  ASSERT_EQ(g.pieces[0].topology.boundary_loops.size(), 1u);
  const Stage* stage = builtin_registry().find("flatten.lengths");
  const std::string expected = "part 1 of its 2 connected parts (8 faces, from face 0) is closed";
  for (const bool early : {true, false}) {
    try {
      if (early)
        stage->refuse_early(g, Options::parse(stage->info().options, {{"require_valid", false}}, "flatten"));
      else
        run_flatten(g, {{"require_valid", false}});
      FAIL() << "a piece with a closed part passed (early: " << early << ")";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
      EXPECT_NE(e.message().find(expected), std::string::npos) << e.message();
    }
  }
}

// A piece with a handle is not a plane region: no lengths lay it out without overlap. The
// stage says so before the solve (refuse_early) with the same error as when it runs.
TEST(FlattenStage, a_piece_with_a_handle_is_refused_before_the_solve_unless_an_invalid_pattern_is_allowed) {
  Garment g;
  g.pieces.push_back(piece_of(testing::torus_with_a_hole(12), true));
  ASSERT_EQ(g.pieces[0].topology.boundary_loops.size(), 1u);
  const Stage* stage = builtin_registry().find("flatten.lengths");
  const Options strict = Options::parse(stage->info().options, nlohmann::json::object(), "flatten");
  std::string early;
  try {
    stage->refuse_early(g, strict);
    FAIL() << "a piece with a handle passed";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
    EXPECT_NE(e.message().find("genus 1"), std::string::npos) << e.message();
    EXPECT_NE(e.hint().find("seams.cut"), std::string::npos) << e.hint();
    early = e.message();
  }
  try {
    run_flatten(g);
    FAIL() << "a piece with a handle was flattened";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), early);
  }
  const Options lenient = Options::parse(stage->info().options, {{"require_valid", false}}, "flatten");
  EXPECT_NO_THROW(stage->refuse_early(g, lenient));
  const auto figures = run_flatten(g, {{"require_valid", false}});
  EXPECT_EQ(figures["validity"]["valid"], false) << "a valid layout of a handle would be a bug in the check";
  // A disk and a tube have no handle: not refused early (the tube is refused only once laid out).
  Garment disk_and_tube;
  disk_and_tube.pieces.push_back(piece_of(make_cylinder_cut_open({}), true));
  disk_and_tube.pieces.push_back(piece_of(make_cylinder_tube({}), true));
  EXPECT_NO_THROW(stage->refuse_early(disk_and_tube, strict));
}

TEST(FlattenStage, a_tube_cannot_be_laid_flat_validly_and_fails_unless_allowed) {
  Garment g;
  g.pieces.push_back(piece_of(make_cylinder_tube({}), true));
  EXPECT_THROW(run_flatten(g), Error);
  const auto figures = run_flatten(g, {{"require_valid", false}});
  EXPECT_EQ(figures["validity"]["valid"], false);
  EXPECT_EQ(g.pieces[0].flat_positions.size(), g.pieces[0].mesh.positions.size());
}

TEST(FlattenStage, without_rest_lengths_the_pattern_is_geometric_and_said_so) {
  Garment g;
  g.pieces.push_back(piece_of(make_cylinder_cut_open({}), false));
  const auto figures = run_flatten(g);
  EXPECT_EQ(figures["geometric"], true);
  EXPECT_LE(figures["E_L"].get<double>(), 1e-9);
  EXPECT_EQ(figures["validity"]["valid"], true);
  EXPECT_LE(figures["refine"]["E_L_after"].get<double>(), figures["refine"]["E_L_before"].get<double>());
}

}  // namespace
}  // namespace pattern
