#include "pattern/mesh/cut.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pattern/error.h"
#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/remesh.h"
#include "pattern/mesh/sew.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

constexpr double pi = std::numbers::pi;


using testing::count_kind;

// A straight seam along the tube at angle `angle`, from z0 to z1.
SeamCurve generator(std::string name, double r, double angle, double z0, double z1) {
  return {std::move(name), {Vec3(r * std::cos(angle), r * std::sin(angle), z0), Vec3(r * std::cos(angle), r * std::sin(angle), z1)}};
}

const CylinderSpec tube_spec{.radius = 40, .height = 200, .edge_length = 5};

TEST(cut, clip_by_plane_puts_the_new_boundary_on_the_plane_and_keeps_the_area_of_the_slab) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  const double z = 63.3;  // not on a grid row
  const TriangleMesh clipped = clip_by_plane(tube, {Vec3(0, 0, z), Vec3(0, 0, 1)}, 0.0);
  const Topology topo = build_topology(clipped);
  ASSERT_EQ(topo.boundary_loops.size(), 2u);
  double zmin = 1e9;
  for (const auto& p : clipped.positions) zmin = std::min(zmin, p.z());
  EXPECT_NEAR(zmin, z, 1e-9);
  // Area is proportional to height on a prism.
  EXPECT_NEAR(total_area(clipped) / total_area(tube), (200 - z) / 200, 1e-9);
}

TEST(cut, split_along_edges_separates_a_pinched_vertex) {
  TriangleMesh bowtie;
  bowtie.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_THROW(build_topology(bowtie), Error);
  const SplitMesh split = split_along_edges(bowtie, {});
  EXPECT_EQ(split.mesh.vertex_count(), 6);
  EXPECT_EQ(build_topology(split.mesh).component_count, 2);
}

TEST(cut, sleeve_between_two_planes_with_one_seam_is_one_disk_that_sews_to_itself) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.planes = {{Vec3(0, 0, 40.5), Vec3(0, 0, 1)}, {Vec3(0, 0, 160.5), Vec3(0, 0, -1)}};
  options.curves = {generator("back", 40, 0.0, 40, 161)};  // angle 0 is a grid column
  options.names = {{"sleeve", Vec3(0, -40, 100)}};
  const CutResult result = cut_into_pieces(tube, options, "tube");
  ASSERT_EQ(result.pieces.size(), 1u);
  EXPECT_EQ(result.pieces[0].name, "sleeve");
  const Topology topo = build_topology(result.pieces[0].mesh);
  EXPECT_EQ(topo.boundary_loops.size(), 1u);
  EXPECT_EQ(topo.euler_characteristic(result.pieces[0].mesh.vertex_count()), 1);
  ASSERT_EQ(result.curves.size(), 1u);
  EXPECT_NEAR(result.curves[0].length, 120.0, 1e-9);  // a straight generator from cuff to cuff
  EXPECT_EQ(result.pieces[0].cut_boundary_edges, 2 * result.curves[0].cut_edges);
  EXPECT_TRUE(result.warnings.empty());

  Garment garment;
  garment.pieces.push_back(make_piece("sleeve", result.pieces[0].mesh));
  const auto sew = sew_coincident_boundaries(garment, {});
  EXPECT_EQ(sew.seams, 1);
  EXPECT_EQ(garment.seams[0].side_a.piece, garment.seams[0].side_b.piece);
  EXPECT_EQ(count_kind(garment.pieces[0], EdgeKind::sewn), 2 * result.curves[0].cut_edges);
  // The two cuffs stay free: everything on the boundary that is not the seam.
  EXPECT_EQ(count_kind(garment.pieces[0], EdgeKind::free) + 2 * result.curves[0].cut_edges,
            static_cast<int>(topo.boundary_loops[0].size()));
}

TEST(cut, two_seams_split_a_sleeve_into_named_front_and_back_that_coincide) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.planes = {{Vec3(0, 0, 20), Vec3(0, 0, 1)}, {Vec3(0, 0, 180), Vec3(0, 0, -1)}};
  options.curves = {generator("left", 40, 0.05, 20, 180), generator("right", 40, pi + 0.05, 20, 180)};
  options.names = {{"back", Vec3(0, -45, 100)}, {"front", Vec3(0, 45, 100)}};
  const CutResult result = cut_into_pieces(tube, options, "tube");
  ASSERT_EQ(result.pieces.size(), 2u);
  // Piece order is by smallest face; the names follow the points.
  for (const auto& piece : result.pieces) {
    double y = 0;
    for (const auto& p : piece.mesh.positions) y += p.y();
    EXPECT_EQ(piece.name, y > 0 ? "front" : "back");
  }
  Garment garment;
  for (const auto& piece : result.pieces) garment.pieces.push_back(make_piece(piece.name, piece.mesh));
  const auto sew = sew_coincident_boundaries(garment, {});
  EXPECT_EQ(sew.seams, 2);
  EXPECT_EQ(sew.sewn_edges, 2 * (result.curves[0].cut_edges + result.curves[1].cut_edges));
}

TEST(cut, cut_then_remesh_keeps_seams_coincident_and_meets_quality) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.planes = {{Vec3(0, 0, 20), Vec3(0, 0, 1)}, {Vec3(0, 0, 180), Vec3(0, 0, -1)}};
  options.curves = {generator("left", 40, 0.05, 20, 180), generator("right", 40, pi + 0.05, 20, 180)};
  const CutResult cut = cut_into_pieces(tube, options, "tube");
  ASSERT_EQ(cut.pieces.size(), 2u);
  RemeshOptions remesh_options;
  remesh_options.target_edge_length = 9.0;  // the 5 mm grid already meets the quality target
  const RemeshResult remeshed = remesh_assembly({cut.pieces[0].mesh, cut.pieces[1].mesh}, remesh_options);
  ASSERT_FALSE(remeshed.skipped);
  for (const auto& q : remeshed.after) {
    EXPECT_GE(q.min_angle_deg, 20.0);
    EXPECT_GE(q.fraction_within_aspect, 0.95);
  }
  Garment garment;
  garment.pieces.push_back(make_piece("a", remeshed.meshes[0]));
  garment.pieces.push_back(make_piece("b", remeshed.meshes[1]));
  const auto sew = sew_coincident_boundaries(garment, {});
  EXPECT_EQ(sew.seams, 2);
  // Every boundary vertex of one piece that lies on a seam has a twin at distance 0.
  for (const auto& seam : garment.seams)
    for (size_t i = 0; i < seam.side_a.vertices.size(); ++i)
      EXPECT_EQ((garment.pieces[seam.side_a.piece].mesh.positions[seam.side_a.vertices[i]] -
                 garment.pieces[seam.side_b.piece].mesh.positions[seam.side_b.vertices[i]])
                    .norm(),
                0.0);
  // Both seams run the full length, cuff to cuff: 160 mm each.
  for (const auto& seam : garment.seams) {
    double length = 0;
    const auto& pos = garment.pieces[seam.side_a.piece].mesh.positions;
    for (size_t i = 0; i + 1 < seam.side_a.vertices.size(); ++i)
      length += (pos[seam.side_a.vertices[i + 1]] - pos[seam.side_a.vertices[i]]).norm();
    EXPECT_NEAR(length, 160.0, 1e-6);
  }
}

TEST(cut, a_curve_off_the_surface_is_a_scene_error_naming_the_point) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.curves = {{"seam", {Vec3(40, 0, 0), Vec3(80, 0, 100), Vec3(40, 0, 200)}}};
  try {
    cut_into_pieces(tube, options, "tube");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("curve 'seam' point 2"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("off the surface"), std::string::npos) << e.message();
  }
}

TEST(cut, a_seam_that_stops_short_of_a_boundary_is_a_scene_error) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.curves = {generator("seam", 40, 0, 0, 120)};
  try {
    cut_into_pieces(tube, options, "tube");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("does not reach a boundary"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("last point"), std::string::npos) << e.message();
  }
}

TEST(cut, planes_that_keep_nothing_are_an_empty_region_error) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.planes = {{Vec3(0, 0, 100), Vec3(0, 0, 1)}, {Vec3(0, 0, 90), Vec3(0, 0, -1)}};
  try {
    cut_into_pieces(tube, options, "tube");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("region is empty"), std::string::npos) << e.message();
  }
}

TEST(cut, two_names_on_one_piece_are_an_error) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  options.curves = {generator("only", 40, 0, 0, 200)};
  options.names = {{"front", Vec3(0, 45, 100)}, {"back", Vec3(0, -45, 100)}};
  EXPECT_THROW(cut_into_pieces(tube, options, "tube"), Error);
}

TEST(cut, a_closed_loop_and_a_seam_ending_on_it_cut_a_tube_into_a_ring_and_an_open_sleeve) {
  const TriangleMesh tube = make_cylinder_tube(tube_spec);
  CutOptions options;
  // A loop around the tube at z = 100 (a grid row), and a seam from the bottom cuff up to it.
  std::vector<Vec3> loop;
  for (int k = 0; k < 8; ++k) loop.push_back(Vec3(40 * std::cos(k * pi / 4), 40 * std::sin(k * pi / 4), 100));
  options.curves = {{"loop", loop, true}, generator("seam", 40, 0.0, 0, 100)};
  options.names = {{"upper", Vec3(0, 0, 190)}, {"lower", Vec3(0, 0, 10)}};
  const CutResult a = cut_into_pieces(tube, options, "tube");
  ASSERT_EQ(a.pieces.size(), 2u);
  for (const auto& piece : a.pieces) {
    const Topology topo = build_topology(piece.mesh);
    // upper: an annulus (2 loops); lower: cut open by the seam, a disk (1 loop).
    EXPECT_EQ(topo.boundary_loops.size(), piece.name == "upper" ? 2u : 1u) << piece.name;
  }
  // And the cut is deterministic.
  const CutResult b = cut_into_pieces(tube, options, "tube");
  for (size_t p = 0; p < a.pieces.size(); ++p) {
    EXPECT_EQ(a.pieces[p].mesh.positions, b.pieces[p].mesh.positions);
    EXPECT_EQ(a.pieces[p].mesh.triangles, b.pieces[p].mesh.triangles);
  }
}

}  // namespace
}  // namespace pattern
