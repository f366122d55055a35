// Splitting a solved piece in two along an edge path, with a new seam (split_piece.h).
#include "pattern/mesh/split_piece.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "pattern/error.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/sew.h"
#include "mesh/seam_checks.h"

namespace pattern {
namespace {
using testing::boundary_vertex_near;
using testing::by_place;
using testing::expect_consistent_seams;
using testing::half_shells_with_bars_that_say_where_they_are;

TEST(split_piece, a_hoop_path_across_a_half_shell_gives_two_pieces_sewn_by_a_seam_whose_sides_match) {
  Garment garment = half_shells_with_bars_that_say_where_they_are();
  // From one seam to the other at 24 mm of 80: it divides both seams, 3 rows below it, 7 above.
  const int from = boundary_vertex_near(garment.pieces[0], {50, 0, 24}),
            to = boundary_vertex_near(garment.pieces[0], {-50, 0, 24});
  const std::vector<int> path = shortest_edge_path(garment.pieces[0].mesh, garment.pieces[0].topology, from, to);
  ASSERT_GE(path.size(), 3u);
  garment.pieces[0].anchors.push_back({.vertex = path[1]});  // on the path
  garment.pieces[0].anchors.push_back({.value = 7, .vertex = -1});  // on no vertex
  const Piece before = garment.pieces[0];
  const size_t seams_before = garment.seams.size(), nodes_before = garment.sewn_nodes.size();

  const PieceSplit split = split_piece_along_path(garment, 0, path, "front", "front_2", "front+front_2");
  ASSERT_EQ(garment.pieces.size(), 3u);
  EXPECT_EQ(split.second, 2);
  EXPECT_EQ(garment.pieces[0].name, "front");
  EXPECT_EQ(garment.pieces[2].name, "front_2");
  EXPECT_EQ(garment.pieces[0].mesh.face_count() + garment.pieces[2].mesh.face_count(), before.mesh.face_count());
  EXPECT_GT(garment.pieces[0].mesh.face_count(), 2 * garment.pieces[2].mesh.face_count()) << "the larger part first";
  for (int v = 0; v < garment.pieces[0].mesh.vertex_count(); ++v)
    EXPECT_GE(garment.pieces[0].mesh.positions[v].z(), 24.0 - 1e-9) << "the part above the path";

  // Every bar keeps its rest length and strain: they still say where it is.
  for (const int p : {0, 2}) {
    const Piece& part = garment.pieces[p];
    EXPECT_TRUE(part.topology.is_disk()) << part.name;
    ASSERT_EQ(part.rest_lengths.size(), part.topology.edges.size());
    for (int e = 0; e < part.topology.edge_count(); ++e) {
      EXPECT_DOUBLE_EQ(part.rest_lengths[e], by_place(part, e)) << part.name << " edge " << e;
      EXPECT_DOUBLE_EQ(part.strains[e], 2.0 * by_place(part, e)) << part.name << " edge " << e;
    }
    EXPECT_TRUE(part.flat_positions.empty());
  }
  // The new seam runs along the path on both parts, with equal rest lengths bar for bar.
  ASSERT_EQ(garment.seams.size(), seams_before + 2 + 1);
  ASSERT_EQ(split.seam, static_cast<int>(seams_before + 2));
  const Seam& seam = garment.seams[split.seam];
  EXPECT_EQ(seam.name, "front+front_2");
  EXPECT_EQ(seam.side_a.piece, 0);
  EXPECT_EQ(seam.side_b.piece, 2);
  ASSERT_EQ(seam.side_a.edges.size(), path.size() - 1);
  for (size_t k = 0; k < path.size(); ++k)
    EXPECT_EQ(garment.pieces[0].mesh.positions[seam.side_a.vertices[k]], before.mesh.positions[path[k]]);
  for (size_t i = 0; i < seam.side_a.edges.size(); ++i)
    EXPECT_EQ(garment.pieces[0].rest_lengths[seam.side_a.edges[i]], garment.pieces[2].rest_lengths[seam.side_b.edges[i]]);
  // Both seams are divided where the path ends; each run is named by the pieces it joins.
  ASSERT_EQ(split.divided_seams.size(), 2u);
  const int rows = static_cast<int>(std::lround(80.0 / 8.0));
  for (const DividedSeam& d : split.divided_seams) {
    ASSERT_EQ(d.runs.size(), 2u) << d.name;
    EXPECT_EQ(garment.seams[d.runs[0]].side_a.edges.size() + garment.seams[d.runs[1]].side_a.edges.size(),
              static_cast<size_t>(rows))
        << d.name;
  }
  EXPECT_EQ(split.divided_seams[0].name, "front+back/1");
  EXPECT_EQ(split.divided_seams[1].name, "front+back/2");
  std::set<std::string> names;
  for (const Seam& s : garment.seams) names.insert(s.name);
  EXPECT_EQ(names, (std::set<std::string>{"front+back", "front+back/2", "back+front_2", "back+front_2/2", "front+front_2"}));
  expect_consistent_seams(garment);
  // Sewn nodes: one more per inner path vertex; the path's ends join the nodes they were in.
  EXPECT_EQ(garment.sewn_nodes.size(), nodes_before + path.size() - 2);
  for (const int end : {path.front(), path.back()}) {
    const Vec3 at = before.mesh.positions[end];
    int found = 0;
    for (const auto& node : garment.sewn_nodes)
      if (garment.pieces[node[0].piece].mesh.positions[node[0].vertex] == at) {
        ++found;
        ASSERT_EQ(node.size(), 3u);
        EXPECT_EQ(node[0].piece, 0);
        EXPECT_EQ(node[1].piece, 1);
        EXPECT_EQ(node[2].piece, 2);
      }
    EXPECT_EQ(found, 1);
  }
  // Anchors go with the part that has their vertex, once, at the same place; one on the path
  // with the larger part.
  ASSERT_EQ(garment.pieces[0].anchors.size(), 2u);
  EXPECT_EQ(garment.pieces[0].mesh.positions[garment.pieces[0].anchors[0].vertex], before.mesh.positions[path[1]]);
  EXPECT_EQ(garment.pieces[0].anchors[1].vertex, -1);
  EXPECT_EQ(garment.pieces[0].anchors[1].value, 7);
  ASSERT_EQ(garment.pieces[2].anchors.size(), 1u);
  EXPECT_EQ(garment.pieces[2].mesh.positions[garment.pieces[2].anchors[0].vertex], before.mesh.positions[0]);
}

// A path that cuts a tongue out of the front half-shell, both its ends on the seam at angle 0.
std::vector<int> tongue_path(const Piece& front) {
  const auto mid = [&](double angle, double z) {
    return testing::nearest_vertex(front.mesh, {50 * std::cos(angle), 50 * std::sin(angle), z});
  };
  const std::vector<int> waypoints{boundary_vertex_near(front, {50, 0, 16}), mid(1.2, 16), mid(1.2, 56),
                                   boundary_vertex_near(front, {50, 0, 56})};
  std::vector<int> path{waypoints[0]};
  for (size_t k = 0; k + 1 < waypoints.size(); ++k) {
    const std::vector<int> leg = shortest_edge_path(front.mesh, front.topology, waypoints[k], waypoints[k + 1]);
    EXPECT_GE(leg.size(), 2u);
    if (leg.size() < 2) return {};
    path.insert(path.end(), leg.begin() + 1, leg.end());
  }
  return path;
}

// A path that leaves a seam and comes back to it (a U into the half-shell) divides that seam in
// three: above, along and below the tongue it cuts out; the two runs that join the same pieces
// get distinct names, and the other seam, which the path does not meet, keeps its own.
TEST(split_piece, a_seam_both_ends_of_the_path_lie_on_is_divided_in_three_with_distinct_names) {
  Garment garment = half_shells_with_bars_that_say_where_they_are();
  const std::vector<int> path = tongue_path(garment.pieces[0]);
  ASSERT_FALSE(path.empty());
  const PieceSplit split = split_piece_along_path(garment, 0, path, "front", "tongue", "front+tongue");
  ASSERT_EQ(split.divided_seams.size(), 1u);
  ASSERT_EQ(split.divided_seams[0].runs.size(), 3u);
  EXPECT_EQ(split.divided_seams[0].name, "front+back/2");  // the seam at angle 0
  std::vector<std::string> runs;
  for (const int r : split.divided_seams[0].runs) runs.push_back(garment.seams[r].name);
  // The third run joins front and back again: not "front+back", which the first took.
  EXPECT_EQ(runs, (std::vector<std::string>{"front+back", "back+tongue", "front+back/2"}));
  EXPECT_EQ(garment.seams[0].name, "front+back/1") << "the seam the path does not meet keeps its name";
  expect_consistent_seams(garment);
}

// Where the larger part takes a new name, a seam it keeps whole is named from it, as seams.tag
// names seams, so that no seam names a piece the garment no longer has; a name the scene gave
// stays.
TEST(split_piece, a_seam_on_one_part_is_named_from_the_part_unless_the_scene_named_it) {
  for (const bool scene_named : {false, true}) {
    SCOPED_TRACE(scene_named);
    Garment garment = half_shells_with_bars_that_say_where_they_are();
    ASSERT_EQ(garment.seams[0].name, "front+back/1");
    if (scene_named) garment.seams[0].name = "centre back";
    const std::vector<int> path = tongue_path(garment.pieces[0]);
    ASSERT_FALSE(path.empty());
    const PieceSplit split = split_piece_along_path(garment, 0, path, "front_1", "front_2", "front_1+front_2");
    // Named as a run is: the pair's first name is plain, the runs of the divided seam take
    // "/2" and on.
    EXPECT_EQ(garment.seams[0].name, scene_named ? "centre back" : "front_1+back");
    ASSERT_EQ(split.renamed_seams.size(), scene_named ? 0u : 1u);
    if (!scene_named) {
      EXPECT_EQ(split.renamed_seams[0].name, "front+back/1");
      EXPECT_EQ(split.renamed_seams[0].seam, 0);
    }
    for (const Seam& seam : garment.seams) EXPECT_EQ(seam.name.find("front+"), std::string::npos) << seam.name;
    expect_consistent_seams(garment);
  }
}

// A cut-open tube sewn to itself along the cut, split by a path around it from one side of
// the cut at 16 mm to the other side at 32 mm: the self-seam is divided where each side meets
// the path, into a self-seam on each part and, between 16 and 32 mm, a run that sews the two
// parts to each other (named apart from the new seam, which joins the same two).
TEST(split_piece, a_self_seam_is_divided_where_each_of_its_sides_meets_the_path) {
  Garment garment;
  garment.pieces.push_back(make_piece("tube", make_cylinder_cut_open({.radius = 30, .height = 48, .edge_length = 8})));
  sew_coincident_boundaries(garment, {});
  ASSERT_EQ(garment.seams.size(), 1u);
  const Seam& self = garment.seams[0];
  ASSERT_EQ(self.side_a.piece, self.side_b.piece);
  const Piece& tube = garment.pieces[0];
  const auto on_side = [&](const Seam::Side& side, double z) {
    for (const int v : side.vertices)
      if ((tube.mesh.positions[v] - Vec3(30, 0, z)).norm() < 1e-9) return v;
    return -1;
  };
  const int from = on_side(self.side_a, 16), to = on_side(self.side_b, 32);
  ASSERT_GE(from, 0);
  ASSERT_GE(to, 0);
  const std::vector<int> path = shortest_edge_path(tube.mesh, tube.topology, from, to);
  ASSERT_GT(path.size(), 10u);
  const size_t edges_before = self.side_a.edges.size();
  const PieceSplit split = split_piece_along_path(garment, 0, path, "tube_1", "tube_2", "tube_1+tube_2");
  ASSERT_EQ(split.divided_seams.size(), 1u);
  ASSERT_EQ(split.divided_seams[0].runs.size(), 3u);
  size_t edges_after = 0;
  std::set<std::string> names;
  for (const int r : split.divided_seams[0].runs) {
    const Seam& run = garment.seams[r];
    edges_after += run.side_a.edges.size();
    names.insert(run.name);
  }
  EXPECT_EQ(names, (std::set<std::string>{"tube_1+tube_1", "tube_2+tube_2", "tube_1+tube_2/2"}));
  EXPECT_EQ(edges_after, edges_before);
  expect_consistent_seams(garment);
}

// A disk whose whole rim is sewn to a ring (one closed seam), split by a chord: the closed seam
// is opened and divided into two runs, one per part.
TEST(split_piece, a_closed_seam_is_opened_and_divided_where_the_path_ends) {
  const TriangleMesh disk = make_flat_disk({.radius = 60, .edge_length = 8});
  std::vector<int> inner, outer;
  for (int f = 0; f < disk.face_count(); ++f) {
    Vec3 c = Vec3::Zero();
    for (const int v : disk.triangles[f]) c += disk.positions[v] / 3.0;
    (c.norm() < 35 ? inner : outer).push_back(f);
  }
  Garment garment;
  garment.pieces.push_back(make_piece("centre", extract_faces(disk, inner).mesh));
  garment.pieces.push_back(make_piece("ring", extract_faces(disk, outer).mesh));
  ASSERT_TRUE(garment.pieces[0].topology.is_disk());
  sew_coincident_boundaries(garment, {});
  ASSERT_EQ(garment.seams.size(), 1u);
  const Seam& ring_seam = garment.seams[0];
  ASSERT_EQ(ring_seam.side_a.vertices.size(), ring_seam.side_a.edges.size()) << "a closed seam";
  const size_t edges_before = ring_seam.side_a.edges.size();
  const Piece& centre = garment.pieces[0];
  const std::vector<int> path = shortest_edge_path(centre.mesh, centre.topology, boundary_vertex_near(centre, {-40, 1, 0}),
                                                   boundary_vertex_near(centre, {40, -1, 0}));
  ASSERT_GE(path.size(), 4u);
  const PieceSplit split = split_piece_along_path(garment, 0, path, "centre_1", "centre_2", "centre_1+centre_2");
  ASSERT_EQ(split.divided_seams.size(), 1u);
  ASSERT_EQ(split.divided_seams[0].runs.size(), 2u);
  size_t edges_after = 0;
  for (const int r : split.divided_seams[0].runs) {
    const Seam& run = garment.seams[r];
    EXPECT_EQ(run.side_a.vertices.size(), run.side_a.edges.size() + 1) << run.name << ": open";
    edges_after += run.side_a.edges.size();
  }
  EXPECT_EQ(edges_after, edges_before);
  EXPECT_EQ((std::set<std::string>{garment.seams[split.divided_seams[0].runs[0]].name,
                                   garment.seams[split.divided_seams[0].runs[1]].name}),
            (std::set<std::string>{"centre_1+ring", "ring+centre_2"}));
  expect_consistent_seams(garment);
}

TEST(split_piece, a_path_that_does_not_part_the_piece_is_refused_with_the_piece_named) {
  // A tube: a path from one rim to the other opens it but leaves it one piece.
  Garment garment;
  garment.pieces.push_back(make_piece("tube", make_cylinder_tube({.radius = 30, .height = 40, .edge_length = 8})));
  const Piece& tube = garment.pieces[0];
  const std::vector<int> path = shortest_edge_path(tube.mesh, tube.topology, boundary_vertex_near(tube, {30, 0, 0}),
                                                   boundary_vertex_near(tube, {30, 0, 40}));
  ASSERT_GE(path.size(), 3u);
  try {
    split_piece_along_path(garment, 0, path, "tube_1", "tube_2", "seam");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_usage);
    EXPECT_NE(std::string(e.what()).find("tube"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 connected parts"), std::string::npos) << e.what();
  }
  EXPECT_EQ(garment.pieces.size(), 1u) << "nothing changed";
}

TEST(split_piece, paths_that_are_not_boundary_to_boundary_along_interior_edges_are_refused) {
  Garment garment = half_shells_with_bars_that_say_where_they_are();
  const Piece& front = garment.pieces[0];
  const int from = boundary_vertex_near(front, {50, 0, 40}), to = boundary_vertex_near(front, {-50, 0, 40});
  const std::vector<int> path = shortest_edge_path(front.mesh, front.topology, from, to);
  ASSERT_GE(path.size(), 4u);
  const std::vector<int> short_of_the_boundary(path.begin(), path.end() - 1);
  const std::vector<int> with_a_gap{path[0], path[2], path[3]};
  std::vector<int> back_through = path;
  back_through.insert(back_through.begin() + 2, path[1]);
  const auto refused = [&](const std::vector<int>& p, const std::string& first, const std::string& second,
                           const std::string& seam, const std::string& what) {
    try {
      split_piece_along_path(garment, 0, p, first, second, seam);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_usage) << what;
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
    EXPECT_EQ(garment.pieces.size(), 2u);
  };
  refused(short_of_the_boundary, "front", "front_2", "s", "an end but not on the boundary");
  refused(with_a_gap, "front", "front_2", "s", "not joined by an interior edge");
  refused(back_through, "front", "front_2", "s", "twice");
  refused({from}, "front", "front_2", "s", "fewer than two vertices");
  refused(path, "front", "back", "s", "another piece's");
  refused(path, "front_2", "front_2", "s", "must differ");
  refused(path, "", "front_2", "s", "neither be empty");
  refused(path, "front", "front_2", garment.seams[0].name, "seam's name");
}

}  // namespace
}  // namespace pattern
