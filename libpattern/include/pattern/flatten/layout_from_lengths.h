// The first flat layout of a piece from its relaxed lengths (paper, section 4.2): corner angles
// from the lengths, then the angle-based least-squares reconstruction of ABF++ (Sheffer et al.
// 2005, section 5) with the two vertices of the longest edge fixed. Unlike growing triangles
// one by one from a seed, the least squares spread the angle defects over the whole piece
// instead of accumulating them at the front.
#pragma once

#include <array>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct LayoutOptions {
  // Gap between the bounding boxes of separate components, laid side by side along x, mm.
  double component_gap = 10.0;
};

struct LayoutResult {
  std::vector<Vec2> positions;  // #V, mm; vertices in no face stay at (0, 0)
  // Per component (numbered as topo.face_component): the two fixed vertices, the longest
  // edge's ends, at (0, 0) and (rest length, 0) before the component is shifted along x.
  std::vector<std::array<int, 2>> fixed_vertices;
  double length_error = 0.0;  // E_L of the layout (paper eq. 25)
  int flipped_triangles = 0;  // faces whose flat signed area is <= 0
};

// `rest_lengths` is #E, indexed as topo.edges, every entry > 0 and finite. Throws
// Error(bad_mesh) for lengths that are not, Error(solver_failed) when the system is singular.
LayoutResult layout_from_lengths(const TriangleMesh& mesh, const Topology& topo,
                                 const std::vector<double>& rest_lengths, const LayoutOptions& options = {});

// A layout that cannot flip: Tutte's embedding (uniform weights) of each disk component, its
// boundary loop on a circle whose circumference is the loop's rest length, with the vertices
// spaced by their rest lengths. Used to start the refinement where the least-squares layout of
// strongly non-developable lengths (a deep cup, a closed sock) folds over. Components that are
// not disks keep their positions. Returns the components it laid out.
int tutte_layout(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                 std::vector<Vec2>& positions);

// Signed area of flat face f (positive when its corners run counter-clockwise).
double flat_signed_area(const std::vector<Vec2>& flat, const std::array<int, 3>& triangle);

}  // namespace pattern
