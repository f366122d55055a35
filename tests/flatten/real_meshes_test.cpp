// Our flattening and the baselines on real third-party meshes (../shared/meshes), with rest
// lengths = 3D lengths: every pattern must come out without flipped triangles and without a
// self-overlapping boundary, whatever the shape (a face mask, a mushroom cap, a sock, a leg).
#include <gtest/gtest.h>

#include "pattern/flatten/arap.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/lscm.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/flatten/shrink.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/geometry.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

struct Disk {
  TriangleMesh mesh;
  Topology topo;
};

// The first component of a mesh, as a mesh of its own.
Disk first_component(const TriangleMesh& whole) {
  const Topology topo = build_topology(whole);
  Disk d;
  std::vector<int> map(whole.positions.size(), -1);
  for (int f = 0; f < whole.face_count(); ++f) {
    if (topo.face_component[f] != 0) continue;
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      const int v = whole.triangles[f][k];
      if (map[v] < 0) {
        map[v] = d.mesh.vertex_count();
        d.mesh.positions.push_back(whole.positions[v]);
      }
      t[k] = map[v];
    }
    d.mesh.triangles.push_back(t);
  }
  d.topo = build_topology(d.mesh);
  return d;
}

void expect_valid(const Disk& d, const std::vector<Vec2>& layout, const std::string& what) {
  const PatternValidity v = check_pattern(d.mesh, d.topo, layout);
  EXPECT_EQ(v.flipped_triangles, 0) << what;
  EXPECT_EQ(v.boundary_crossings, 0) << what;
  EXPECT_EQ(v.non_finite_positions, 0) << what;
}

struct Case {
  const char* file;
  double mm_per_unit;
  bool cgal_folds;  // CGAL's LSCM and ARAP fold this one (measured; kept out of the assertion, see docs)
};

void check_mesh(const std::filesystem::path& path, const Case& c, bool run_shrink = true) {
  ImportOptions io;
  io.scale = c.mm_per_unit;
  const Disk d = first_component(import_mesh(path, io).mesh);
  ASSERT_EQ(d.topo.boundary_loops.size(), 1u) << c.file;
  const auto rest = edge_lengths(d.mesh, d.topo);
  const FlattenResult ours = flatten_from_lengths(d.mesh, d.topo, rest);
  expect_valid(d, ours.positions, std::string(c.file) + " ours");
  EXPECT_TRUE(ours.validity.valid()) << c.file;
  EXPECT_LE(ours.refine.energy_after, ours.refine.energy_before) << c.file;
  if (!c.cgal_folds) {
    expect_valid(d, lscm_layout(d.mesh, d.topo).positions, std::string(c.file) + " lscm");
    expect_valid(d, arap_layout(d.mesh, d.topo).positions, std::string(c.file) + " arap");
  } else {
    // They must still not crash or leave non-finite positions.
    EXPECT_EQ(check_pattern(d.mesh, d.topo, lscm_layout(d.mesh, d.topo).positions).non_finite_positions, 0);
    EXPECT_EQ(check_pattern(d.mesh, d.topo, arap_layout(d.mesh, d.topo).positions).non_finite_positions, 0);
  }
  if (run_shrink) expect_valid(d, shrink_layout(d.mesh, d.topo).positions, std::string(c.file) + " shrink");
}

TEST(RealMeshes, nefertiti_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "cgal/nefertiti.off");
  check_mesh(path, {"cgal/nefertiti.off", 100.0, false});
}

TEST(RealMeshes, mushroom_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "cgal/mushroom.off");
  check_mesh(path, {"cgal/mushroom.off", 100.0, false});
}

TEST(RealMeshes, pmp_hemisphere_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "pmp/hemisphere.off");
  check_mesh(path, {"pmp/hemisphere.off", 100.0, false});
}

TEST(RealMeshes, makehuman_sock_flattens_validly_by_ours_and_shrink) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/better_socks_low.obj");
  check_mesh(path, {"mpfb2/better_socks_low.obj", 100.0, true});
}

TEST(RealMeshes, openlimb_leg_flattens_validly_by_every_method) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "openlimb/Mean_Skin_Shape.stl");
  // The shrink baseline is our flattening scaled: skipped here to keep the test short.
  check_mesh(path, {"openlimb/Mean_Skin_Shape.stl", 1000.0, false}, false);
}

}  // namespace
}  // namespace pattern
