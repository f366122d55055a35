// Free openings sewn to elastic bands (sew_openings_to_bands in pattern/mesh/cut.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pattern/error.h"
#include "pattern/garment.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

constexpr double pi = std::numbers::pi;
const CylinderSpec spec{.radius = 40, .height = 200, .edge_length = 10};

// The tube as two half-shells sewn on two seams: each cuff is an opening split between the
// pieces, joined only through the seams' sewn end nodes.
Garment tube_halves() {
  Garment garment = testing::sewn_half_shells(spec);
  EXPECT_EQ(garment.seams.size(), 2u);
  return garment;
}

struct Counts {
  int free_low = 0, free_high = 0, band_low = 0, band_high = 0, seam = 0;
};

Counts count(const Garment& garment) {
  Counts c;
  for (const auto& piece : garment.pieces)
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      if (piece.edge_kind[e] == EdgeKind::interior) continue;
      const auto& edge = piece.topology.edges[e];
      const double z0 = piece.mesh.positions[edge[0]].z(), z1 = piece.mesh.positions[edge[1]].z();
      auto at = [](double z, double level) { return std::abs(z - level) < 1e-9; };
      const bool low = at(z0, 0) && at(z1, 0), high = at(z0, spec.height) && at(z1, spec.height);
      if (piece.edge_kind[e] == EdgeKind::free) (low ? c.free_low : c.free_high) += 1;
      else if (piece.edge_seam[e] < 0) (low ? c.band_low : c.band_high) += 1;
      else c.seam += 1;
      EXPECT_TRUE(low || high || piece.edge_kind[e] == EdgeKind::sewn);
    }
  return c;
}

TEST(cut_band, a_band_sews_the_whole_opening_across_both_pieces_and_nothing_else) {
  Garment garment = tube_halves();
  const Counts before = count(garment);
  ASSERT_GT(before.free_high, 0);
  // The point is the middle of the top cuff, not on it: a designer's "this opening".
  const auto runs = sew_openings_to_bands(garment, {{"cuff", Vec3(0, 0, spec.height)}});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].name, "cuff");
  EXPECT_EQ(runs[0].pieces, (std::vector<int>{0, 1}));
  EXPECT_NEAR(runs[0].distance, spec.radius * std::cos(pi / (before.free_high)), 1e-9);
  const Counts after = count(garment);
  EXPECT_EQ(after.free_high, 0);
  EXPECT_EQ(after.band_high, before.free_high);
  EXPECT_EQ(static_cast<int>(runs[0].edges.size()), before.free_high);
  EXPECT_EQ(after.free_low, before.free_low);  // the other cuff stays free
  EXPECT_EQ(after.band_low, 0);
  EXPECT_EQ(after.seam, before.seam);
  // The cuff is a regular polygon around the circle: its perimeter.
  EXPECT_NEAR(runs[0].length, 2 * before.free_high * spec.radius * std::sin(pi / before.free_high), 1e-9);
}

TEST(cut_band, an_opening_of_one_piece_is_found_without_seams) {
  Garment garment;
  garment.pieces.push_back(make_piece("tube", make_cylinder_tube(spec)));
  const auto runs = sew_openings_to_bands(garment, {{"low", Vec3(41, 0, -1)}, {"high", Vec3(0, 0, 210)}});
  ASSERT_EQ(runs.size(), 2u);
  const Counts c = count(garment);
  EXPECT_EQ(c.free_low + c.free_high, 0);
  EXPECT_EQ(static_cast<int>(runs[0].edges.size()), c.band_low);
  EXPECT_EQ(static_cast<int>(runs[1].edges.size()), c.band_high);
}

TEST(cut_band, two_bands_on_one_opening_are_a_scene_error_naming_both) {
  Garment garment = tube_halves();
  try {
    sew_openings_to_bands(garment, {{"cuff", Vec3(0, 0, spec.height)}, {"again", Vec3(40, 0, spec.height)}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("'cuff' and 'again' name the same opening"), std::string::npos) << e.message();
  }
}

TEST(cut_band, a_band_with_no_free_edge_left_is_a_scene_error) {
  Garment garment;
  garment.pieces.push_back(make_piece("tube", make_cylinder_tube(spec)));
  sew_openings_to_bands(garment, {{"low", Vec3(0, 0, 0)}, {"high", Vec3(0, 0, spec.height)}});
  try {
    sew_openings_to_bands(garment, {{"third", Vec3(0, 0, 100)}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("band 'third'"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("no free opening"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace pattern
