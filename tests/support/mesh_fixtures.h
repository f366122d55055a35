// Small meshes built by hand for tests.
#pragma once

#include "pattern/mesh/triangle_mesh.h"

namespace pattern::testing {

// The regular octahedron with vertices at +-1 on each axis, outward oriented, closed.
inline TriangleMesh octahedron() {
  TriangleMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

}  // namespace pattern::testing
