// Joining two pieces along the seams between them (merge_pieces.h).
#include "pattern/mesh/merge_pieces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>

#include "mesh/seam_checks.h"
#include "pattern/error.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/sew.h"
#include "pattern/mesh/split_piece.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {
using testing::boundary_vertex_near;
using testing::by_place;
using testing::expect_consistent_seams;
using testing::half_shells_with_bars_that_say_where_they_are;

// The path with fewest edges from boundary vertex `from` to boundary vertex `to` through
// interior vertices only, as a split asks.
std::vector<int> interior_path(const Piece& piece, int from, int to) {
  const Topology& t = piece.topology;
  std::vector<int> previous(piece.mesh.vertex_count(), -2);
  std::deque<int> queue{from};
  previous[from] = -1;
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    if (v == to) break;
    if (v != from && t.is_boundary_vertex[v]) continue;
    for (const int* e = t.vertex_edges.begin(v); e != t.vertex_edges.end(v); ++e) {
      const int w = t.other_vertex(*e, v);
      if (previous[w] != -2 || t.is_boundary_edge(*e)) continue;
      if (t.is_boundary_vertex[w] && w != to) continue;
      previous[w] = v;
      queue.push_back(w);
    }
  }
  std::vector<int> path;
  for (int v = to; v >= 0; v = previous[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

using testing::count_kind;

bool named_from(const std::string& name, const std::string& base) { return name == base || name.rfind(base + "/", 0) == 0; }

// Splitting the front of two sewn half-shells across and joining its parts again gives back
// the front: its faces, edges and edge kinds, every bar's rest length and strain (they say
// where the bar is), and two seams with the back, as many sewn nodes as before.
TEST(merge_pieces, joining_the_parts_of_a_split_gives_back_the_piece_with_its_bars_and_seams) {
  Garment garment = half_shells_with_bars_that_say_where_they_are();
  const Garment before = garment;
  const Piece& front = garment.pieces[0];
  const std::vector<int> path = interior_path(front, boundary_vertex_near(front, {50, 0, 24}), boundary_vertex_near(front, {-50, 0, 24}));
  ASSERT_GE(path.size(), 3u);
  split_piece_along_path(garment, 0, path, "front", "front_2", "front+front_2");
  ASSERT_EQ(garment.seams.size(), 5u) << "both seams divided, and the new one";

  const PieceMerge merge = merge_pieces(garment, 0, 2);
  ASSERT_TRUE(merge.merged) << merge.refused;
  EXPECT_EQ(merge.piece, 0);
  EXPECT_EQ(merge.welded_vertices, static_cast<int>(path.size()));
  EXPECT_EQ(merge.joined_seams, std::vector<std::string>{"front+front_2"});
  EXPECT_EQ(merge.concatenated_seams.size(), 2u) << "each divided seam whole again";
  ASSERT_EQ(garment.pieces.size(), 2u);
  const Piece& joined = garment.pieces[0];
  EXPECT_EQ(joined.name, "front");
  EXPECT_EQ(joined.mesh.face_count(), before.pieces[0].mesh.face_count());
  EXPECT_EQ(joined.mesh.vertex_count(), before.pieces[0].mesh.vertex_count());
  EXPECT_EQ(joined.topology.edge_count(), before.pieces[0].topology.edge_count());
  EXPECT_TRUE(joined.topology.is_disk());
  for (const EdgeKind kind : {EdgeKind::interior, EdgeKind::free, EdgeKind::sewn})
    EXPECT_EQ(count_kind(joined, kind), count_kind(before.pieces[0], kind)) << to_string(kind);
  ASSERT_EQ(joined.rest_lengths.size(), joined.topology.edges.size());
  ASSERT_EQ(joined.strains.size(), joined.topology.edges.size());
  for (int e = 0; e < joined.topology.edge_count(); ++e) {
    EXPECT_DOUBLE_EQ(joined.rest_lengths[e], by_place(joined, e)) << e;
    EXPECT_DOUBLE_EQ(joined.strains[e], 2.0 * by_place(joined, e)) << e;
  }
  EXPECT_EQ(joined.anchors.size(), before.pieces[0].anchors.size());
  EXPECT_EQ(joined.mesh.positions[joined.anchors[0].vertex], before.pieces[0].mesh.positions[before.pieces[0].anchors[0].vertex]);
  EXPECT_NEAR(total_area(joined.mesh), total_area(before.pieces[0].mesh), 1e-9 * total_area(before.pieces[0].mesh));

  ASSERT_EQ(garment.seams.size(), 2u);
  for (const Seam& seam : garment.seams) {
    EXPECT_TRUE(named_from(seam.name, "front+back")) << seam.name;
    EXPECT_EQ(seam.side_a.edges.size(), before.seams[0].side_a.edges.size()) << seam.name;
  }
  EXPECT_EQ(garment.sewn_nodes.size(), before.sewn_nodes.size());
  expect_consistent_seams(garment);
}

// A corner cut off the front, where the front is sewn to the back, joins the back: the seam
// between them there goes, the cut becomes a seam of the front with the back and runs on into
// the rest of the seam it divided, and the corner's bars and anchor go with it.
TEST(merge_pieces, a_corner_cut_off_one_piece_joins_the_piece_it_is_sewn_to_and_the_seams_move) {
  Garment garment = half_shells_with_bars_that_say_where_they_are();
  const Piece& front = garment.pieces[0];
  const std::vector<int> path = interior_path(front, boundary_vertex_near(front, {50 * std::cos(0.35), 50 * std::sin(0.35), 0}),
                                              boundary_vertex_near(front, {50, 0, 16}));
  ASSERT_GE(path.size(), 3u);
  ASSERT_NEAR(front.mesh.positions[path.back()].z(), 16.0, 1e-9) << "on a seam, two rows up";
  split_piece_along_path(garment, 0, path, "front_1", "front_2", "front_1+front_2");
  ASSERT_EQ(garment.pieces.size(), 3u);
  const Piece flap = garment.pieces[2];
  ASSERT_LT(flap.mesh.face_count(), 12) << "a small corner";
  garment.pieces[2].anchors.push_back({.value = 3, .vertex = 0});
  const Vec3 anchored = flap.mesh.positions[0];
  const Piece back = garment.pieces[1];
  const size_t seams_before = garment.seams.size();

  const PieceMerge merge = merge_pieces(garment, 1, 2);
  ASSERT_TRUE(merge.merged) << merge.refused;
  ASSERT_EQ(garment.pieces.size(), 2u);
  EXPECT_EQ(merge.piece, 1);
  const Piece& joined = garment.pieces[1];
  EXPECT_EQ(joined.name, "back");
  EXPECT_TRUE(joined.topology.is_disk());
  EXPECT_EQ(joined.mesh.face_count(), back.mesh.face_count() + flap.mesh.face_count());
  EXPECT_NEAR(total_area(joined.mesh), total_area(back.mesh) + total_area(flap.mesh), 1e-9 * total_area(joined.mesh));
  for (int e = 0; e < joined.topology.edge_count(); ++e) {
    EXPECT_DOUBLE_EQ(joined.rest_lengths[e], by_place(joined, e)) << e;
    EXPECT_DOUBLE_EQ(joined.strains[e], 2.0 * by_place(joined, e)) << e;
  }
  ASSERT_EQ(joined.anchors.size(), back.anchors.size() + flap.anchors.size() + 1) << "the fixture's anchor is on the corner too";
  EXPECT_EQ(joined.anchors.back().value, 3.0);
  EXPECT_EQ(joined.mesh.positions[joined.anchors.back().vertex], anchored);
  EXPECT_TRUE(joined.flat_positions.empty());

  // One seam run went (the flap's with the back); the cut continues the divided seam's run.
  ASSERT_EQ(merge.joined_seams.size(), 1u);
  ASSERT_EQ(merge.concatenated_seams.size(), 1u);
  EXPECT_EQ(garment.seams.size(), seams_before - 2);
  for (const Seam& seam : garment.seams) {
    EXPECT_NE(seam.side_a.piece, seam.side_b.piece);
    EXPECT_TRUE(named_from(seam.name, "front_1+back")) << seam.name;
  }
  expect_consistent_seams(garment);
  // Every sewn edge of the front is sewn to the back, and the back's sewn edges add up to the front's.
  EXPECT_EQ(count_kind(garment.pieces[0], EdgeKind::sewn), count_kind(joined, EdgeKind::sewn));
}

// A flat grid of 5 mm squares over x in [x0, x0 + 20], y in [0, 20], at height dz.
TriangleMesh flat_grid(double x0, double dz) {
  TriangleMesh mesh;
  const int n = 4;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.positions.emplace_back(x0 + 5.0 * i, 5.0 * j, dz);
  const auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

// Three grids in a row, the first 1e-4 mm off the others, sewn within 1e-3 mm as seams.tag
// sews: the first joins the second, which comes after it, at the second's place; the third,
// after both, moves down one and keeps its seam, now named from the joined piece.
TEST(merge_pieces, a_piece_sewn_within_a_tolerance_joins_a_later_piece_at_its_place) {
  Garment garment;
  garment.pieces.push_back(make_piece("a", flat_grid(0.0, 1e-4)));
  garment.pieces.push_back(make_piece("b", flat_grid(20.0, 0.0)));
  garment.pieces.push_back(make_piece("c", flat_grid(40.0, 0.0)));
  sew_coincident_boundaries(garment, {.tolerance = 1e-3});
  ASSERT_EQ(garment.seams.size(), 2u);
  garment.pieces[0].anchors.push_back({.value = 5, .vertex = 0});
  const PieceMerge merge = merge_pieces(garment, 1, 0);
  ASSERT_TRUE(merge.merged) << merge.refused;
  EXPECT_EQ(merge.piece, 0);
  EXPECT_EQ(merge.welded_vertices, 5);
  ASSERT_EQ(garment.pieces.size(), 2u);
  const Piece& joined = garment.pieces[0];
  EXPECT_EQ(joined.name, "b");
  EXPECT_EQ(garment.pieces[1].name, "c");
  EXPECT_TRUE(joined.topology.is_disk());
  EXPECT_EQ(joined.mesh.face_count(), 64);
  EXPECT_EQ(joined.mesh.vertex_count(), 45);
  // The welded column is the second's, at height 0; the rest of the first keeps its height.
  for (const Vec3& p : joined.mesh.positions)
    EXPECT_EQ(p.z(), p.x() >= 20.0 ? 0.0 : 1e-4) << p.transpose();
  ASSERT_EQ(joined.anchors.size(), 1u);
  EXPECT_EQ(joined.mesh.positions[joined.anchors[0].vertex], Vec3(0.0, 0.0, 1e-4));
  ASSERT_EQ(garment.seams.size(), 1u);
  EXPECT_EQ(garment.seams[0].side_a.piece + garment.seams[0].side_b.piece, 1) << "between the joined piece and c";
  EXPECT_EQ(count_kind(joined, EdgeKind::sewn), 4);
  expect_consistent_seams(garment);

  // Apart by more than 1 % of the edge (0.2 mm of 5), sewn within 0.5 mm: refused.
  Garment far;
  far.pieces.push_back(make_piece("a", flat_grid(0.0, 0.2)));
  far.pieces.push_back(make_piece("b", flat_grid(20.0, 0.0)));
  sew_coincident_boundaries(far, {.tolerance = 0.5});
  ASSERT_EQ(far.seams.size(), 1u);
  const PieceMerge refused = merge_pieces(far, 1, 0);
  EXPECT_FALSE(refused.merged);
  EXPECT_NE(refused.refused.find("over 1 % of its shortest edge"), std::string::npos) << refused.refused;
  EXPECT_EQ(far.pieces.size(), 2u);
}

TEST(merge_pieces, a_merge_that_would_make_a_hole_or_has_no_seam_is_refused_and_changes_nothing) {
  Garment garment = testing::sewn_half_shells({.radius = 50, .height = 80, .edge_length = 8});
  const size_t seams = garment.seams.size(), nodes = garment.sewn_nodes.size();
  const PieceMerge tube = merge_pieces(garment, 0, 1);
  EXPECT_FALSE(tube.merged);
  EXPECT_NE(tube.refused.find("hole"), std::string::npos) << tube.refused;
  EXPECT_EQ(garment.pieces.size(), 2u);
  EXPECT_EQ(garment.seams.size(), seams);
  EXPECT_EQ(garment.sewn_nodes.size(), nodes);
  EXPECT_EQ(garment.pieces[0].mesh.face_count(), garment.pieces[1].mesh.face_count());

  Garment apart = testing::make_garment(
      {testing::sewn_half_shells({.radius = 50, .height = 80, .edge_length = 8}).pieces[0].mesh,
       testing::sewn_half_shells({.radius = 60, .height = 80, .edge_length = 8}).pieces[0].mesh});
  const PieceMerge none = merge_pieces(apart, 0, 1);
  EXPECT_FALSE(none.merged);
  EXPECT_NE(none.refused.find("no seam"), std::string::npos) << none.refused;
  EXPECT_EQ(apart.pieces.size(), 2u);

  EXPECT_THROW(merge_pieces(garment, 0, 0), Error);
  EXPECT_THROW(merge_pieces(garment, 0, 2), Error);
}

}  // namespace
}  // namespace pattern
