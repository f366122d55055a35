// Small meshes built by hand for tests.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern::testing {

// The regular octahedron with vertices at +-1 on each axis, outward oriented, closed.
inline TriangleMesh octahedron() {
  TriangleMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

// A torus (radii 30 and 10) of n x n quads, each split in two, with one triangle taken out:
// one boundary loop, genus 1.
inline TriangleMesh torus_with_a_hole(int n) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / n;
      m.positions.emplace_back((30 + 10 * std::cos(v)) * std::cos(u), (30 + 10 * std::cos(v)) * std::sin(u), 10 * std::sin(v));
    }
  auto id = [n](int i, int j) { return (i % n) * n + (j % n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  m.triangles.pop_back();
  return m;
}

// A strip of 3 rings (radii 50, 60, 70 mm) and `columns` + 1 spokes 10 degrees apart, rising
// 8 mm per spoke so that it does not meet itself in 3D, with the lengths of the same strip laid
// flat: exactly flat lengths whose only layout turns `columns` x 10 degrees, over 360 of which
// it lies on itself.
struct Spiral {
  TriangleMesh mesh;
  Topology topo;
  std::vector<double> lengths;
};

inline Spiral flat_spiral_strip(int columns) {
  Spiral s;
  std::vector<Vec2> flat;
  for (int j = 0; j <= columns; ++j)
    for (int i = 0; i < 3; ++i) {
      const double r = 50.0 + 10.0 * i, phi = j * std::numbers::pi / 18;
      flat.emplace_back(r * std::cos(phi), r * std::sin(phi));
      s.mesh.positions.emplace_back(r * std::cos(phi), r * std::sin(phi), 8.0 * j);
    }
  const auto id = [](int i, int j) { return 3 * j + i; };
  for (int j = 0; j < columns; ++j)
    for (int i = 0; i < 2; ++i) {
      s.mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  s.topo = build_topology(s.mesh);
  for (const auto& e : s.topo.edges) s.lengths.push_back((flat[e[0]] - flat[e[1]]).norm());
  return s;
}

}  // namespace pattern::testing
