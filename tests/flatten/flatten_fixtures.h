// What the flattening tests share: a mesh with its topology, CGAL's two baselines run the same
// way on it, and the validity check every pattern must pass before it is cut.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pattern/flatten/arap.h"
#include "pattern/flatten/lscm.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern::testing {

struct MeshWithTopology {
  TriangleMesh mesh;
  Topology topo;
};

inline MeshWithTopology with_topology(TriangleMesh mesh) {
  MeshWithTopology p{std::move(mesh), {}};
  p.topo = build_topology(p.mesh);
  return p;
}

// Connected component `c` (numbered as build_topology numbers them) as a mesh of its own: CGAL's
// parameterisers take one disk, and a file such as a pair of socks holds several.
inline MeshWithTopology component(const TriangleMesh& whole, int c) {
  const Topology topo = build_topology(whole);
  std::vector<int> faces;
  for (int f = 0; f < whole.face_count(); ++f)
    if (topo.face_component[f] == c) faces.push_back(f);
  return with_topology(extract_faces(whole, faces).mesh);
}

// CGAL's LSCM and ARAP with their default options, in that order; `what` names the piece in
// their errors.
inline std::vector<BaselineResult> cgal_baselines(const MeshWithTopology& p, const std::string& what = "piece") {
  std::vector<BaselineResult> results;
  results.push_back(lscm_layout(p.mesh, p.topo, {}, what));
  results.push_back(arap_layout(p.mesh, p.topo, {}, what));
  return results;
}

// No flipped triangle, no self-overlap of the boundary, no NaN: what a cutter needs.
inline void expect_valid_pattern(const MeshWithTopology& p, const std::vector<Vec2>& flat, const std::string& what) {
  const PatternValidity v = check_pattern(p.mesh, p.topo, flat);
  EXPECT_EQ(v.flipped_triangles, 0) << what;
  EXPECT_EQ(v.boundary_crossings, 0) << what;
  EXPECT_EQ(v.non_finite_positions, 0) << what;
}

}  // namespace pattern::testing
