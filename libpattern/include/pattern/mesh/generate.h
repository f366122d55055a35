// Meshes with known answers, for tests, benchmarks and demos (`pattern generate`).
// All lengths in mm. Every mesh is consistently oriented, normals pointing outward (away from
// the axis, or up for flat and saddle patches).
#pragma once

#include <array>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct CylinderSpec {
  double radius = 50.0;
  double height = 100.0;
  double edge_length = 8.0;  // target; the grid adjusts it to fit the circumference and height
  bool alternate_diagonals = true;  // split quads with alternating diagonals, else all alike
  int segments = 0;  // around the circumference; 0 = derive from edge_length (always made even)
};

// A tube open at both ends: two boundary loops, not yet cut (annulus topology).
TriangleMesh make_cylinder_tube(const CylinderSpec& spec);

// A tube cut open along the generator at angle 0: the cut's vertices are duplicated, so the
// piece is a disk whose two cut sides coincide in 3D (a self-seam).
TriangleMesh make_cylinder_cut_open(const CylinderSpec& spec);

// Two half-shells, angles [0, pi] and [pi, 2 pi], whose straight sides coincide vertex for
// vertex: two pieces that meet on two seams.
std::array<TriangleMesh, 2> make_cylinder_half_shells(const CylinderSpec& spec);

struct ConeSpec {
  double bottom_radius = 50.0;  // at z = 0
  double top_radius = 35.0;     // at z = height
  double height = 120.0;
  double edge_length = 8.0;
  bool cut_open = false;  // duplicate the vertices on the generator at angle 0
};
// A truncated cone (a sleeve); open at both ends. Rings are stitched by angle, so triangles are
// near-regular where the radius changes.
TriangleMesh make_truncated_cone(const ConeSpec& spec);

struct CapSpec {
  double radius = 50.0;
  double edge_length = 8.0;
};
// The upper hemisphere z >= 0, rim on z = 0: a disk.
TriangleMesh make_hemisphere_cap(const CapSpec& spec);

// A flat disk of the given radius in z = 0.
TriangleMesh make_flat_disk(const CapSpec& spec);

struct SaddleSpec {
  double size = 100.0;       // side of the square footprint
  double curvature = 0.01;   // z = curvature * (x^2 - y^2) / 2, 1/mm
  double edge_length = 8.0;
};
// A saddle patch over a square, centred at the origin: negative Gaussian curvature.
TriangleMesh make_saddle(const SaddleSpec& spec);

}  // namespace pattern
