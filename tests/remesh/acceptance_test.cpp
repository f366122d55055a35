// Issue 4's acceptance examples on ../shared/meshes, driven through the library functions
// (import, cut, remesh, sew) so that they test the algorithms themselves; the cuts are the
// scenes' own (meshes/scenes/, read by scene_cut.h), which scenes_test.cpp runs through the
// pipeline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pattern/garment.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/remesh.h"
#include "pattern/mesh/sew.h"
#include "remesh/scene_cut.h"
#include "support/shared_meshes.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

using testing::count_kind;


void expect_quality(const RemeshResult& result) {
  for (size_t p = 0; p < result.after.size(); ++p) {
    SCOPED_TRACE("piece " + std::to_string(p));
    EXPECT_GE(result.after[p].min_angle_deg, 20.0);
    EXPECT_GE(result.after[p].fraction_within_aspect, 0.95);
  }
}

using testing::load_scene_cut;

// The knee sleeve: OpenLimb's mean skin (dimensionless, read as dm, Z up), cut by two planes
// around the knee (z = -12 and 20 mm) and one seam down the back (+y).
TEST(acceptance, knee_sleeve_is_one_piece_with_one_self_seam_and_two_free_cuffs) {
  PATTERN_SHARED_MESH_OR_SKIP(file, "openlimb/Mean_Skin_Shape.stl");
  const auto knee = load_scene_cut("knee_sleeve");
  ASSERT_EQ(knee.options.planes.size(), 2u);
  const double z_low = knee.options.planes[0].point.z(), z_high = knee.options.planes[1].point.z();
  const CutResult cut = cut_into_pieces(knee.mesh, knee.options, knee.what);
  ASSERT_EQ(cut.pieces.size(), 1u);
  EXPECT_TRUE(cut.warnings.empty()) << cut.warnings.front();
  RemeshOptions remesh;  // target derived from the area
  const RemeshResult remeshed = remesh_assembly({cut.pieces[0].mesh}, remesh, {"knee_sleeve"});
  ASSERT_FALSE(remeshed.skipped);
  expect_quality(remeshed);

  Garment garment;
  garment.pieces.push_back(make_piece("knee_sleeve", remeshed.meshes[0]));
  const SewResult sew = sew_coincident_boundaries(garment, {});
  ASSERT_EQ(sew.seams, 1);
  EXPECT_EQ(garment.seams[0].side_a.piece, garment.seams[0].side_b.piece);
  // Two free cuffs: the free edges form two runs, one at each plane.
  const Piece& piece = garment.pieces[0];
  int free_low = 0, free_high = 0;
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.edge_kind[e] == EdgeKind::free) {
      const double z = piece.mesh.positions[piece.topology.edges[e][0]].z();
      (std::abs(z - z_low) < 1e-6 ? free_low : free_high) += 1;
      EXPECT_TRUE(std::abs(z - z_low) < 1e-6 || std::abs(z - z_high) < 1e-6) << z;
    }
  EXPECT_GT(free_low, 20);
  EXPECT_GT(free_high, 20);
  EXPECT_EQ(count_kind(piece, EdgeKind::sewn), static_cast<int>(2 * garment.seams[0].side_a.edges.size()));
}


// The two-piece forearm sleeve: MakeHuman's base mesh (body group, dm, Y up), left forearm
// between planes across the elbow and the wrist, seams down both sides.
TEST(acceptance, forearm_front_and_back_keep_seam_vertices_coincident_to_zero_after_remeshing) {
  PATTERN_SHARED_MESH_OR_SKIP(file, "mpfb2/makehuman_base_hm08.obj");
  const auto forearm = load_scene_cut("forearm_two_piece");
  const CutResult cut = cut_into_pieces(forearm.mesh, forearm.options, forearm.what);
  ASSERT_EQ(cut.pieces.size(), 2u);
  EXPECT_GT(cut.dropped_components, 0);  // the seed leaves the other arm and the torso out
  for (const auto& w : cut.warnings) ADD_FAILURE() << w;
  std::vector<TriangleMesh> meshes;
  std::vector<std::string> names;
  for (const auto& piece : cut.pieces) {
    meshes.push_back(piece.mesh);
    names.push_back(piece.name);
  }
  EXPECT_TRUE(std::is_permutation(names.begin(), names.end(), std::vector<std::string>{"front", "back"}.begin()));
  RemeshOptions remesh;
  remesh.target_edge_length = 4.0;
  const RemeshResult remeshed = remesh_assembly(meshes, remesh, names);
  ASSERT_FALSE(remeshed.skipped);
  expect_quality(remeshed);

  Garment garment;
  for (size_t p = 0; p < 2; ++p) garment.pieces.push_back(make_piece(names[p], remeshed.meshes[p]));
  const SewResult sew = sew_coincident_boundaries(garment, {});  // tolerance 0: bit-identical
  ASSERT_EQ(sew.seams, 2);
  double worst = 0.0;
  for (const auto& seam : garment.seams) {
    EXPECT_NE(seam.side_a.piece, seam.side_b.piece);
    for (size_t i = 0; i < seam.side_a.vertices.size(); ++i)
      worst = std::max(worst, (garment.pieces[seam.side_a.piece].mesh.positions[seam.side_a.vertices[i]] -
                               garment.pieces[seam.side_b.piece].mesh.positions[seam.side_b.vertices[i]])
                                  .norm());
  }
  EXPECT_EQ(worst, 0.0);
  // Each piece: one disk; its boundary is two seams and two free cuff arcs.
  for (const auto& piece : garment.pieces) {
    EXPECT_EQ(piece.topology.boundary_loops.size(), 1u);
    EXPECT_GT(count_kind(piece, EdgeKind::free), 10);
  }
}

// The tights: MakeHuman's helper-tights (dm, Y up, +z forward), a full-body suit open at the
// neck and wrists, cut into 16 pieces: torso front and back in left and right halves, sleeves
// and legs front and back, feet outer and inner (meshes/scenes/tights.json says where each seam
// runs, and why the torso is halved).
TEST(acceptance, tights_cut_into_sixteen_disks_remesh_to_quality_and_sew_back_exactly) {
  PATTERN_SHARED_MESH_OR_SKIP(file, "mpfb2/makehuman_base_hm08.obj");
  const auto tights = load_scene_cut("tights");
  const CutResult cut = cut_into_pieces(tights.mesh, tights.options, tights.what);
  ASSERT_EQ(cut.pieces.size(), 16u);
  for (const auto& w : cut.warnings) ADD_FAILURE() << w;
  std::vector<TriangleMesh> meshes;
  std::vector<std::string> names;
  for (const auto& piece : cut.pieces) {
    meshes.push_back(piece.mesh);
    names.push_back(piece.name);
  }
  RemeshOptions remesh;
  remesh.target_edge_length = 12.0;
  const RemeshResult remeshed = remesh_assembly(meshes, remesh, names);
  ASSERT_FALSE(remeshed.skipped);
  expect_quality(remeshed);
  Garment garment;
  for (size_t p = 0; p < meshes.size(); ++p) garment.pieces.push_back(make_piece(names[p], remeshed.meshes[p]));
  const SewResult sew = sew_coincident_boundaries(garment, {});  // tolerance 0: bit-identical
  // Per side: leg front+back (outseam, inseam), the ankle loop in four (legs front and back with
  // feet outer and inner), the foot seam, sleeve front+back (underarm, top), the waist and the
  // armhole (front with front, back with back): 13. Torso front+back: 4 (sides, shoulders).
  // Across the centre: the leg fronts, the leg backs (the crotch seam), the torso fronts
  // (centre front), the torso backs (centre back): 4. 2 x 13 + 4 + 4 = 34.
  EXPECT_EQ(sew.seams, 34);
  for (const auto& seam : garment.seams) EXPECT_NE(seam.side_a.piece, seam.side_b.piece) << seam.name;
  double free_length = 0.0;
  for (const auto& piece : garment.pieces) {
    SCOPED_TRACE(piece.name);
    EXPECT_EQ(piece.topology.boundary_loops.size(), 1u);  // every piece a disk
    EXPECT_GT(count_kind(piece, EdgeKind::sewn), 0);
    // Free edges are only the suit's own openings: the neck (torso) and the wrists (sleeves).
    const bool torso = piece.name == "left_front" || piece.name == "right_front" || piece.name == "left_back" ||
                       piece.name == "right_back";
    const bool has_opening = torso || piece.name.find("sleeve") != std::string::npos;
    EXPECT_EQ(count_kind(piece, EdgeKind::free) > 0, has_opening);
    for (int e = 0; e < piece.topology.edge_count(); ++e)
      if (piece.edge_kind[e] == EdgeKind::free)
        free_length += (piece.mesh.positions[piece.topology.edges[e][0]] - piece.mesh.positions[piece.topology.edges[e][1]]).norm();
  }
  // ... all of them: the free edges add up to the suit's openings (remeshing may shorten a
  // boundary polyline a little by collapsing, never lengthen it).
  const Topology region = build_topology(cut.region);
  double openings = 0.0;
  for (int e = 0; e < region.edge_count(); ++e)
    if (region.is_boundary_edge(e))
      openings += (cut.region.positions[region.edges[e][0]] - cut.region.positions[region.edges[e][1]]).norm();
  EXPECT_EQ(region.boundary_loops.size(), 3u);  // neck, two wrists
  EXPECT_LE(free_length, openings * (1 + 1e-12));
  EXPECT_GE(free_length, 0.97 * openings);
}

}  // namespace
}  // namespace pattern
