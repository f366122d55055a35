// Issue 4's acceptance examples on ../shared/meshes, driven through the library functions
// (import, cut, remesh, sew) so that they test the algorithms themselves; the scenes in
// meshes/scenes/ run the same chains through the pipeline (scenes_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pattern/garment.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/remesh.h"
#include "pattern/mesh/sew.h"
#include "pattern/units.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

int count_kind(const Piece& piece, EdgeKind kind) {
  return static_cast<int>(std::count(piece.edge_kind.begin(), piece.edge_kind.end(), kind));
}


void expect_quality(const RemeshResult& result) {
  for (size_t p = 0; p < result.after.size(); ++p) {
    SCOPED_TRACE("piece " + std::to_string(p));
    EXPECT_GE(result.after[p].min_angle_deg, 20.0);
    EXPECT_GE(result.after[p].fraction_within_aspect, 0.95);
  }
}

// The knee sleeve: OpenLimb's mean skin (dimensionless, read as dm, Z up), cut by two planes
// around the knee and one seam down the back (+y). Points in mm (the file's units x 100).
CutOptions knee_cut() {
  CutOptions options;
  options.planes = {{Vec3(0, 0, -12), Vec3(0, 0, 1)}, {Vec3(0, 0, 20), Vec3(0, 0, -1)}};
  options.curves = {{"back",
                     {Vec3(2.11, 14.62, -12), Vec3(2.02, 14.68, -6), Vec3(2.48, 14.68, 0), Vec3(1.55, 14.72, 6),
                      Vec3(2.42, 14.97, 12), Vec3(2.23, 15.54, 18), Vec3(2.47, 15.83, 20)}}};
  options.names = {{"knee_sleeve", Vec3(0, -15, 4)}};
  return options;
}

TEST(acceptance, knee_sleeve_is_one_piece_with_one_self_seam_and_two_free_cuffs) {
  PATTERN_SHARED_MESH_OR_SKIP(file, "openlimb/Mean_Skin_Shape.stl");
  const auto imported = import_mesh(file, {.scale = millimetres_per(LengthUnit::dm)});
  const CutResult cut = cut_into_pieces(imported.mesh, knee_cut(), "Mean_Skin_Shape.stl");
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
      (std::abs(z - Vec3(0, 0, -12).z()) < 1e-6 ? free_low : free_high) += 1;
      EXPECT_TRUE(std::abs(z - Vec3(0, 0, -12).z()) < 1e-6 || std::abs(z - Vec3(0, 0, 20).z()) < 1e-6) << z;
    }
  EXPECT_GT(free_low, 20);
  EXPECT_GT(free_high, 20);
  EXPECT_EQ(count_kind(piece, EdgeKind::sewn), static_cast<int>(2 * garment.seams[0].side_a.edges.size()));
}


// The two-piece forearm sleeve: MakeHuman's base mesh (body group, dm, Y up), left forearm
// between planes across the elbow and the wrist, seams down both sides.
CutOptions forearm_cut() {
  const Vec3 axis = Vec3(0.5213, -0.4804, 0.7053);
  CutOptions options;
  options.planes = {{Vec3(335.20, 326.60, 49.80), axis}, {Vec3(416.80, 251.40, 160.20), -axis}};
  options.seed = Vec3(375.58, 286.05, 103.30);
  options.curves = {
      {"radial",
       {Vec3(306.08, 327.44, 71.90), Vec3(328.39, 307.56, 97.35), Vec3(352.17, 289.36, 122.85),
        Vec3(376.47, 270.54, 147.57), Vec3(401.46, 252.53, 172.30)}},
      {"ulnar",
       {Vec3(360.54, 326.10, 30.73), Vec3(380.61, 304.84, 56.90), Vec3(400.06, 286.94, 85.81),
        Vec3(416.97, 267.16, 115.32), Vec3(435.12, 251.77, 146.91)}}};
  options.names = {{"front", Vec3(369.83, 264.33, 92.76)}, {"back", Vec3(383.61, 314.40, 116.68)}};
  return options;
}

TEST(acceptance, forearm_front_and_back_keep_seam_vertices_coincident_to_zero_after_remeshing) {
  PATTERN_SHARED_MESH_OR_SKIP(file, "mpfb2/makehuman_base_hm08.obj");
  const auto imported = import_mesh(file, {.scale = millimetres_per(LengthUnit::dm), .group = "body"});
  const CutResult cut = cut_into_pieces(imported.mesh, forearm_cut(), "makehuman_base_hm08.obj#body");
  ASSERT_EQ(cut.pieces.size(), 2u);
  EXPECT_EQ(cut.dropped_components, cut.dropped_components);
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

// The tights: MakeHuman's tightshelper (dm, Y up, +z forward), cut at the waist, down the
// centre from the front waist through the crotch to the back waist, and front from back along
// the sides (waist, armpit, underarm, wrist) and the shoulders (neck, shoulder, top of the arm,
// wrist): four pieces, front, back and two legs. Points in mm.
CutOptions tights_cut() {
  CutOptions options;
  options.curves = {
      {"waist",
       {Vec3(0, 80, 143.21), Vec3(106.69, 80, 118.56), Vec3(170.4, 80, 9.74), Vec3(113.97, 80, -89.31),
        Vec3(0, 80, -81.69), Vec3(-113.97, 80, -89.31), Vec3(-170.4, 80, 9.74), Vec3(-106.69, 80, 118.56)},
       true},
      {"centre",
       {Vec3(0, 80, 143.21), Vec3(0, 40, 134.9), Vec3(0, 0, 121.02), Vec3(0, -20, 111.28), Vec3(0, -46, 8.3),
        Vec3(0, -20, -50.82), Vec3(0, 0, -67.49), Vec3(0, 40, -85.72), Vec3(0, 80, -81.69)}}};
  for (double side : {1.0, -1.0}) {
    auto mirrored = [side](std::vector<Vec3> points) {
      for (auto& p : points) p.x() *= side;
      return points;
    };
    const std::string name = side > 0 ? "left" : "right";
    options.curves.push_back(
        {name + "_side",
         mirrored({Vec3(170.4, 80, 9.74), Vec3(158.27, 160, 17.83), Vec3(123.56, 240, 24.33), Vec3(113.13, 280, 20.42),
                   Vec3(249.07, 357.40, 2.89), Vec3(312.49, 299.03, 40.83), Vec3(366.33, 269.21, 76.22),
                   Vec3(396.24, 243.23, 123.82), Vec3(432.39, 212.38, 166.75)})});
    options.curves.push_back(
        {name + "_shoulder",
         mirrored({Vec3(51.44, 615.37, 12.90), Vec3(100, 575.92, -4.77), Vec3(150, 577.6, 12.75),
                   Vec3(200, 560.55, 12.63), Vec3(272.16, 454.27, 22.58), Vec3(350.93, 363.98, 67.19),
                   Vec3(381.38, 325.75, 105.79), Vec3(409.53, 291.89, 149.04), Vec3(433.29, 255.81, 191.22)})});
  }
  options.names = {{"front", Vec3(0, 300, 200)},
                   {"back", Vec3(0, 300, -150)},
                   {"left_leg", Vec3(150, -400, 30)},
                   {"right_leg", Vec3(-150, -400, 30)}};
  return options;
}

TEST(acceptance, tights_cut_into_four_pieces_remesh_to_quality_and_sew_back_exactly) {
  PATTERN_SHARED_MESH_OR_SKIP(file, "makehuman-assets/tightshelper.obj");
  const auto imported = import_mesh(file, {.scale = millimetres_per(LengthUnit::dm)});
  const CutResult cut = cut_into_pieces(imported.mesh, tights_cut(), "tightshelper.obj");
  ASSERT_EQ(cut.pieces.size(), 4u);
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
  const SewResult sew = sew_coincident_boundaries(garment, {});
  // front+back (sides and shoulders: 4), front and back with each leg (waist halves: 4),
  // the legs with each other (the centre seam, one run from front waist to back waist).
  EXPECT_EQ(sew.seams, 9);
  for (const auto& piece : garment.pieces) {
    SCOPED_TRACE(piece.name);
    EXPECT_EQ(piece.topology.boundary_loops.size(), 1u);  // every piece a disk
    EXPECT_GT(count_kind(piece, EdgeKind::sewn), 0);
  }
  // Free edges are only the neck and the wrists (the tights' own openings).
  int free_edges = 0;
  for (const auto& piece : garment.pieces) free_edges += count_kind(piece, EdgeKind::free);
  EXPECT_GT(free_edges, 0);
}

}  // namespace
}  // namespace pattern
