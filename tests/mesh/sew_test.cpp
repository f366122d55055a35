#include "pattern/mesh/sew.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pattern/mesh/generate.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

using testing::count_kind;

TEST(sew, half_shells_get_two_seams_and_free_rims) {
  const CylinderSpec spec{.radius = 54.75, .height = 100, .edge_length = 8};
  auto shells = make_cylinder_half_shells(spec);
  Garment garment;
  garment.pieces.push_back(make_piece("front", shells[0]));
  garment.pieces.push_back(make_piece("back", shells[1]));
  const auto result = sew_coincident_boundaries(garment, {});
  const int rows = static_cast<int>(std::lround(100.0 / 8.0));
  ASSERT_EQ(result.seams, 2);
  EXPECT_EQ(garment.seams[0].name, "front+back/1");
  EXPECT_EQ(garment.seams[1].name, "front+back/2");
  for (const auto& seam : garment.seams) {
    EXPECT_EQ(seam.side_a.edges.size(), static_cast<size_t>(rows));
    ASSERT_EQ(seam.side_a.vertices.size(), seam.side_b.vertices.size());
    for (size_t i = 0; i < seam.side_a.vertices.size(); ++i)
      EXPECT_EQ(garment.pieces[seam.side_a.piece].mesh.positions[seam.side_a.vertices[i]],
                garment.pieces[seam.side_b.piece].mesh.positions[seam.side_b.vertices[i]]);
  }
  EXPECT_EQ(result.sewn_nodes, 2 * (rows + 1));
  for (const auto& piece : garment.pieces) {
    EXPECT_EQ(count_kind(piece, EdgeKind::sewn), 2 * rows);
    const int segments_half = static_cast<int>(piece.mesh.vertex_count() / (rows + 1)) - 1;
    EXPECT_EQ(count_kind(piece, EdgeKind::free), 2 * segments_half);  // top and bottom rims
  }
}

TEST(sew, tube_cut_open_sews_to_itself_along_one_seam) {
  Garment garment;
  garment.pieces.push_back(make_piece("sleeve", make_cylinder_cut_open({.radius = 40, .height = 60, .edge_length = 5})));
  const auto result = sew_coincident_boundaries(garment, {});
  ASSERT_EQ(result.seams, 1);
  EXPECT_EQ(garment.seams[0].name, "sleeve+sleeve");
  EXPECT_EQ(garment.seams[0].side_a.piece, garment.seams[0].side_b.piece);
  EXPECT_EQ(result.sewn_nodes, 13);  // 60 / 5 + 1 rows of vertex pairs
  for (const auto& node : garment.sewn_nodes) EXPECT_EQ(node.size(), 2u);
}

TEST(sew, pieces_apart_or_pairs_not_listed_are_not_sewn) {
  auto shells = make_cylinder_half_shells({.radius = 50, .height = 40, .edge_length = 8});
  for (auto& p : shells[1].positions) p.z() += 1e-3;
  Garment garment;
  garment.pieces.push_back(make_piece("a", shells[0]));
  garment.pieces.push_back(make_piece("b", shells[1]));
  EXPECT_EQ(sew_coincident_boundaries(garment, {}).seams, 0);
  EXPECT_EQ(sew_coincident_boundaries(garment, {.tolerance = 2e-3}).seams, 2);
  EXPECT_EQ(sew_coincident_boundaries(garment, {.tolerance = 2e-3, .pairs = {{0, 0, "self"}}}).seams, 0);
  EXPECT_EQ(count_kind(garment.pieces[0], EdgeKind::sewn), 0);
}

}  // namespace
}  // namespace pattern
