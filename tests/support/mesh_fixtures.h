// Small meshes built by hand for tests.
#pragma once

#include <cmath>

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

}  // namespace pattern::testing
