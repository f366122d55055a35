// Helpers for the tests of the operations that change a garment's pieces (split_piece.h,
// merge_pieces.h): a garment whose bars say where they are, and the seams' invariants.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "pattern/garment.h"
#include "support/garment_fixtures.h"

namespace pattern::testing {

// A value that depends only on where an edge is, so that a datum carried to the wrong edge shows.
inline double by_place(const Piece& piece, int e) {
  const Vec3 m = 0.5 * (piece.mesh.positions[piece.topology.edges[e][0]] + piece.mesh.positions[piece.topology.edges[e][1]]);
  return 1.0 + 0.01 * m.x() + 0.001 * m.y() + 0.0001 * m.z();
}

// Two half-shells sewn on two seams, with rest lengths and strains that say where each bar is.
inline Garment half_shells_with_bars_that_say_where_they_are() {
  Garment garment = sewn_half_shells({.radius = 50, .height = 80, .edge_length = 8});
  for (Piece& piece : garment.pieces)
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      piece.rest_lengths.push_back(by_place(piece, e));
      piece.strains.push_back(2.0 * by_place(piece, e));
    }
  garment.pieces[0].anchors.push_back({.vertex = 0});  // on the bottom rim
  return garment;
}

// The vertex of the piece's boundary nearest to p.
inline int boundary_vertex_near(const Piece& piece, const Vec3& p) {
  int best = -1;
  for (int v = 0; v < piece.mesh.vertex_count(); ++v)
    if (piece.topology.is_boundary_vertex[v] &&
        (best < 0 || (piece.mesh.positions[v] - p).squaredNorm() < (piece.mesh.positions[best] - p).squaredNorm()))
      best = v;
  return best;
}

// Every seam's sides are boundary runs of their pieces that coincide vertex for vertex, marked
// sewn to that seam; every sewn node's members coincide; names are unique; nodes are sorted.
inline void expect_consistent_seams(const Garment& garment) {
  std::set<std::string> names;
  for (size_t s = 0; s < garment.seams.size(); ++s) {
    const Seam& seam = garment.seams[s];
    EXPECT_TRUE(names.insert(seam.name).second) << "two seams named " << seam.name;
    ASSERT_EQ(seam.side_a.vertices.size(), seam.side_b.vertices.size()) << seam.name;
    ASSERT_EQ(seam.side_a.edges.size(), seam.side_b.edges.size()) << seam.name;
    for (const Seam::Side* side : {&seam.side_a, &seam.side_b}) {
      const Piece& piece = garment.pieces[side->piece];
      const size_t nv = side->vertices.size();
      ASSERT_TRUE(nv == side->edges.size() || nv == side->edges.size() + 1) << seam.name;
      for (size_t i = 0; i < side->edges.size(); ++i) {
        const int e = side->edges[i];
        EXPECT_TRUE(piece.topology.is_boundary_edge(e)) << seam.name << " edge " << i;
        EXPECT_EQ(piece.edge_kind[e], EdgeKind::sewn) << seam.name;
        EXPECT_EQ(piece.edge_seam[e], static_cast<int>(s)) << seam.name;
        EXPECT_EQ(piece.topology.edge_between(side->vertices[i], side->vertices[(i + 1) % nv]), e) << seam.name << " " << i;
      }
    }
    for (size_t i = 0; i < seam.side_a.vertices.size(); ++i)
      EXPECT_EQ(garment.pieces[seam.side_a.piece].mesh.positions[seam.side_a.vertices[i]],
                garment.pieces[seam.side_b.piece].mesh.positions[seam.side_b.vertices[i]])
          << seam.name << " " << i;
  }
  // Every sewn edge belongs to the seam it names.
  for (size_t p = 0; p < garment.pieces.size(); ++p)
    for (int e = 0; e < garment.pieces[p].topology.edge_count(); ++e)
      if (garment.pieces[p].edge_kind[e] == EdgeKind::sewn) {
        const int s = garment.pieces[p].edge_seam[e];
        ASSERT_GE(s, 0);
        const Seam& seam = garment.seams[s];
        const bool listed = (seam.side_a.piece == static_cast<int>(p) &&
                             std::count(seam.side_a.edges.begin(), seam.side_a.edges.end(), e)) ||
                            (seam.side_b.piece == static_cast<int>(p) &&
                             std::count(seam.side_b.edges.begin(), seam.side_b.edges.end(), e));
        EXPECT_TRUE(listed) << garment.pieces[p].name << " edge " << e << " names seam " << seam.name;
      }
  EXPECT_TRUE(std::is_sorted(garment.sewn_nodes.begin(), garment.sewn_nodes.end()));
  std::set<VertexRef> members;
  for (const auto& node : garment.sewn_nodes) {
    ASSERT_GE(node.size(), 2u);
    EXPECT_TRUE(std::is_sorted(node.begin(), node.end()));
    for (const VertexRef& ref : node) {
      EXPECT_TRUE(members.insert(ref).second) << "a vertex in two sewn nodes";
      EXPECT_EQ(garment.pieces[ref.piece].mesh.positions[ref.vertex],
                garment.pieces[node[0].piece].mesh.positions[node[0].vertex]);
    }
  }
}

}  // namespace pattern::testing
